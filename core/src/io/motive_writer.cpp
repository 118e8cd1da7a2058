// Motive CSV writer. A trial read from a Motive CSV is written back with its
// metadata and header rows, rigid-body/bone columns, line endings and cell
// texts intact; only filled marker cells change and occlusions stay blank.
// Anything else gets a Motive-shaped file holding only Marker columns.
#include "gapless/io.h"
#include "row_writer.h"
#include "text_util.h"

namespace gapless {

namespace {

const char* length_units(const std::string& units) {
  if (units == "m") return "Meters";
  if (units == "cm") return "Centimeters";
  if (units == "mm") return "Millimeters";
  return nullptr;
}

// A comma in a name would shift every column after it.
std::string comma_free(std::string name) {
  for (char& c : name)
    if (c == ',' || c == '\r' || c == '\n') c = ';';
  return name;
}

void append_standard_header(std::string& out, const Trial& trial, const char* units) {
  const std::string rate = trial.rate > 0 ? text::format_shortest(trial.rate) : "0";
  const std::string frames = std::to_string(trial.num_frames());
  out += "Format Version,1.23,Take Name,gapless,Capture Frame Rate," + rate +
         ",Export Frame Rate," + rate + ",Total Frames in Take," + frames +
         ",Total Exported Frames," + frames + ",Length Units," + units +
         ",Coordinate Space,Global\n\n";
  std::string type = ",Type", name = ",Name", id = ",ID", component = ",",
              axis = "Frame,Time (Seconds)";
  for (std::size_t m = 0; m < trial.num_markers(); ++m) {
    const std::string n = comma_free(trial.markers[m]);
    // Motive's own IDs are not known here; the 1-based marker number stands in.
    const std::string number = std::to_string(m + 1);
    for (const char* a : {"X", "Y", "Z"}) {
      type += ",Marker";
      name += "," + n;
      id += "," + number;
      component += ",Position";
      axis += std::string(",") + a;
    }
  }
  out += type + "\n" + name + "\n" + id + "\n" + component + "\n" + axis + "\n";
}

}  // namespace

Result<std::string> write_motive(const Trial& trial) {
  const std::size_t frames = trial.num_frames(), markers = trial.num_markers();
  if (markers == 0) return make_error("cannot write a Motive CSV with no markers");
  if (trial.xyz.size() != frames * markers * 3 || trial.frame_numbers.size() != frames ||
      (!trial.times.empty() && trial.times.size() != frames))
    return make_error("inconsistent trial: xyz, frame numbers and times disagree in length");
  const SourceInfo& s = trial.source;
  const rows::NumberFormat format(trial);
  std::vector<std::string_view> scratch;
  std::string out;
  if (s.format == Format::Motive && rows::source_texts_usable(trial)) {
    const std::string_view eol = s.line_ending;
    out.reserve(rows::source_rows_capacity(s));
    rows::append_lines(out, s.header_lines, eol);
    for (std::size_t f = 0; f < frames; ++f) {
      rows::append_source_row(out, trial, f, format, "", scratch);
      out += eol;
    }
    rows::append_lines(out, s.trailer_lines, eol);
    if (!s.final_newline && out.size() >= eol.size()) out.resize(out.size() - eol.size());
    return out;
  }
  const char* units = length_units(trial.units);
  if (units == nullptr)
    return make_error("cannot write a Motive CSV in units '" + trial.units +
                      "' (Motive knows Meters, Centimeters and Millimeters)");
  append_standard_header(out, trial, units);
  for (std::size_t f = 0; f < frames; ++f) {
    rows::append_fresh_row(out, trial, f, ',', true, true, format, "", scratch);
    out += '\n';
  }
  return out;
}

}  // namespace gapless
