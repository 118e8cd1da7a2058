// CSV writer. A trial read from a CSV is written back in its own layout
// (Vicon sections, header rows, delimiter, line endings, cell texts, missing
// spelling); anything else gets one header row "Frame,Time,M_X,M_Y,M_Z,...".
#include "gapless/io.h"
#include "row_writer.h"
#include "text_util.h"

namespace gapless {

Result<std::string> write_csv(const Trial& trial) {
  const std::size_t frames = trial.num_frames(), markers = trial.num_markers();
  if (markers == 0) return make_error("cannot write a CSV with no markers");
  if (trial.xyz.size() != frames * markers * 3 || trial.frame_numbers.size() != frames ||
      (!trial.times.empty() && trial.times.size() != frames))
    return make_error("inconsistent trial: xyz, frame numbers and times disagree in length");
  const SourceInfo& s = trial.source;
  const bool reproduce = s.format == Format::Csv && rows::source_texts_usable(trial);
  const rows::NumberFormat format(trial);
  std::vector<std::string_view> scratch;
  std::string out;
  if (reproduce) {
    const std::string_view eol = s.line_ending;
    out.reserve(rows::source_rows_capacity(s) + 3);
    if (s.bom) out += "\xEF\xBB\xBF";
    rows::append_lines(out, s.header_lines, eol);
    for (std::size_t f = 0; f < frames; ++f) {
      rows::append_source_row(out, trial, f, format, s.missing_text, scratch);
      out += eol;
    }
    rows::append_lines(out, s.trailer_lines, eol);
    if (!s.final_newline && out.size() >= eol.size()) out.resize(out.size() - eol.size());
    return out;
  }
  const bool with_time = !trial.times.empty() || trial.rate > 0;
  out += "Frame";
  if (with_time) out += ",Time";
  for (const std::string& name : trial.markers) {
    // A comma in a name would shift every column after it.
    std::string safe = name;
    for (char& c : safe)
      if (c == ',') c = ';';
    out += "," + safe + "_X," + safe + "_Y," + safe + "_Z";
  }
  out += '\n';
  for (std::size_t f = 0; f < frames; ++f) {
    rows::append_fresh_row(out, trial, f, ',', true, with_time, format, "", scratch);
    out += '\n';
  }
  return out;
}

}  // namespace gapless
