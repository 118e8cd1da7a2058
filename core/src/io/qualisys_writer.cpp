// Qualisys TSV writer. A trial read from a QTM TSV is written back with its
// header lines, columns, line endings and cell texts intact; a marker that was
// missing stays spelled as it was (empty cells or the zero triplet) and one
// that became missing gets the file's own spelling. Anything else gets a
// QTM-style header with a "Frame\tTime\tNAME X..." column row, positions in mm
// and missing markers as zero triplets (what every QTM version reads).
#include <cmath>

#include "gapless/io.h"
#include "row_writer.h"
#include "text_util.h"

namespace gapless {

namespace {

// A tab in a name would shift every column after it.
std::string tab_free(std::string name) {
  for (char& c : name)
    if (c == '\t' || c == '\r' || c == '\n') c = ' ';
  return name;
}

void append_standard_header(std::string& out, const Trial& trial) {
  const std::string rate = trial.rate > 0 ? text::format_shortest(trial.rate) : "0";
  out += "NO_OF_FRAMES\t" + std::to_string(trial.num_frames()) + "\n";
  out += "NO_OF_CAMERAS\t0\n";  // unknown: the trial does not carry it
  out += "NO_OF_MARKERS\t" + std::to_string(trial.num_markers()) + "\n";
  out += "FREQUENCY\t" + rate + "\n";
  out += "NO_OF_ANALOG\t0\nANALOG_FREQUENCY\t0\nDESCRIPTION\t--\nDATA_INCLUDED\t3D\n";
  out += "MARKER_NAMES";
  for (const std::string& name : trial.markers) out += "\t" + tab_free(name);
  out += "\nFrame\tTime";
  for (const std::string& name : trial.markers) {
    const std::string n = tab_free(name);
    out += "\t" + n + " X\t" + n + " Y\t" + n + " Z";
  }
  out += '\n';
}

}  // namespace

Result<std::string> write_qualisys(const Trial& trial) {
  const std::size_t frames = trial.num_frames(), markers = trial.num_markers();
  if (markers == 0) return make_error("cannot write a Qualisys TSV with no markers");
  if (trial.xyz.size() != frames * markers * 3 || trial.frame_numbers.size() != frames ||
      (!trial.times.empty() && trial.times.size() != frames))
    return make_error("inconsistent trial: xyz, frame numbers and times disagree in length");
  const SourceInfo& s = trial.source;
  std::vector<std::string_view> scratch;
  std::string out;
  if (s.format == Format::Qualisys && rows::source_texts_usable(trial)) {
    const rows::NumberFormat format(trial);
    const std::string_view eol = s.line_ending;
    out.reserve(rows::source_rows_capacity(s));
    rows::append_lines(out, s.header_lines, eol);
    for (std::size_t f = 0; f < frames; ++f) {
      rows::append_source_row(out, trial, f, format, s.missing_text, scratch);
      out += eol;
    }
    rows::append_lines(out, s.trailer_lines, eol);
    if (!s.final_newline && out.size() >= eol.size()) out.resize(out.size() - eol.size());
    return out;
  }
  // QTM TSV positions are always mm: convert, and let the copy forget the
  // source texts (they are in the other unit).
  const double scale = mm_per_unit(trial.units);
  Trial mm;
  const Trial* t = &trial;
  if (scale != 1.0 && trial.units != "mm") {
    mm.markers = trial.markers;
    mm.rate = trial.rate;
    mm.units = "mm";
    mm.frame_numbers = trial.frame_numbers;
    mm.times = trial.times;
    mm.xyz = rows::measured_xyz(trial);  // the copy has no source rows to keep them
    for (double& v : mm.xyz) v *= scale;
    mm.source.decimals = trial.source.decimals;
    t = &mm;
  }
  const rows::NumberFormat format(*t);
  const std::string missing = text::format_fixed(0.0, format.decimals());
  append_standard_header(out, *t);
  for (std::size_t f = 0; f < frames; ++f) {
    rows::append_fresh_row(out, *t, f, '\t', true, true, format, missing, scratch);
    out += '\n';
  }
  return out;
}

}  // namespace gapless
