// TRC writer. A trial read from a TRC is written back with its header lines,
// delimiter, line endings and cell texts intact, so only filled samples change;
// anything else gets the standard tab-separated header OpenSim reads.
#include <cmath>

#include "gapless/io.h"
#include "row_writer.h"
#include "text_util.h"

namespace gapless {

namespace {

// The five header lines OpenSim's TRCFileAdapter expects, then a blank line.
void append_standard_header(std::string& out, const Trial& trial) {
  const std::string rate = trial.rate > 0 ? text::format_shortest(trial.rate) : "0";
  const std::string frames = std::to_string(trial.num_frames());
  const std::string first_frame =
      trial.frame_numbers.empty() ? "1" : text::format_shortest(trial.frame_numbers[0]);
  out += "PathFileType\t4\t(X/Y/Z)\tgapless.trc\n";
  out +=
      "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame"
      "\tOrigNumFrames\n";
  out += rate + "\t" + rate + "\t" + frames + "\t" + std::to_string(trial.num_markers()) + "\t" +
         trial.units + "\t" + rate + "\t" + first_frame + "\t" + frames + "\n";
  out += "Frame#\tTime";
  for (const std::string& name : trial.markers) out += "\t" + name + "\t\t";
  out += "\n\t";
  for (std::size_t m = 1; m <= trial.num_markers(); ++m) {
    const std::string n = std::to_string(m);
    out += "\tX" + n + "\tY" + n + "\tZ" + n;
  }
  out += "\n\n";
}

}  // namespace

Result<std::string> write_trc(const Trial& trial) {
  const std::size_t frames = trial.num_frames(), markers = trial.num_markers();
  if (markers == 0) return make_error("cannot write a TRC with no markers");
  if (trial.xyz.size() != frames * markers * 3 || trial.frame_numbers.size() != frames ||
      (!trial.times.empty() && trial.times.size() != frames))
    return make_error("inconsistent trial: xyz, frame numbers and times disagree in length");
  const SourceInfo& s = trial.source;
  const bool reproduce = s.format == Format::Trc && rows::source_texts_usable(trial);
  const rows::NumberFormat format(trial);
  std::vector<std::string_view> scratch;
  std::string out;
  out.reserve(reproduce ? rows::source_rows_capacity(s) : frames * markers * 30);
  if (reproduce) {
    const std::string_view eol = s.line_ending;
    rows::append_lines(out, s.header_lines, eol);
    for (std::size_t f = 0; f < frames; ++f) {
      // Unfilled cells keep their text; a value that became missing takes the
      // file's usual spelling of a gap ("" or "NaN"; OpenSim reads both).
      rows::append_source_row(out, trial, f, format, s.missing_text, scratch);
      out += eol;
    }
    rows::append_lines(out, s.trailer_lines, eol);
    if (!s.final_newline && out.size() >= eol.size()) out.resize(out.size() - eol.size());
    return out;
  }
  append_standard_header(out, trial);
  for (std::size_t f = 0; f < frames; ++f) {
    rows::append_fresh_row(out, trial, f, '\t', true, true, format, "", scratch);
    out += '\n';
  }
  return out;
}

}  // namespace gapless
