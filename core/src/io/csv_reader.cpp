// CSV reader for three layouts found in real data:
//  - Vicon Nexus export: "Trajectories", a rate line, a "Subject:Marker" row,
//    a "Frame,Sub Frame,X,Y,Z,..." row, a units row, data, then possibly other
//    sections (Devices, Model Outputs) which are kept verbatim, not read;
//    velocity and acceleration columns (X',Y',Z',X'',Y'',Z'') after a
//    marker's positions are kept verbatim too;
//  - a header with marker names: one row "Frame,Time,LASI_X,LASI_Y,LASI_Z,..."
//    or a names row "Frame,Time,LASI,,,RASI,,," over an X/Y/Z row;
//  - headerless numbers, x,y,z per marker (MoGapFill), markers named M1..Mn.
// Data runs from the first all-numeric row to the first blank line.
#include <algorithm>
#include <cmath>
#include <limits>

#include "csv_layout.h"
#include "gapless/io.h"
#include "reader_util.h"
#include "row_reader.h"
#include "text_util.h"

namespace gapless {

namespace {

using text::CellKind;

char detect_delimiter(const std::vector<std::string_view>& lines) {
  for (std::string_view line : lines) {
    if (text::trim(line).empty()) continue;
    const auto commas = std::count(line.begin(), line.end(), ',');
    const auto tabs = std::count(line.begin(), line.end(), '\t');
    const auto semicolons = std::count(line.begin(), line.end(), ';');
    // A lone section title ("Trajectories" in a tab-delimited Nexus export)
    // says nothing about the delimiter.
    if (commas == 0 && tabs == 0 && semicolons == 0) continue;
    if (commas == 0 && tabs > 0) return '\t';
    if (commas == 0 && semicolons > 0) return ';';
    return ',';
  }
  return ',';
}

}  // namespace

Result<Trial> read_csv(std::string_view bytes) {
  const std::string empty = reader::empty_message(bytes);
  if (!empty.empty()) return make_error(empty);
  text::Lines split = text::split_lines(bytes);
  // A byte-order mark (Excel's "CSV UTF-8") is not part of the first cell:
  // the layout, the rows and the stored lines go without it (SourceInfo::bom).
  const bool bom = !split.lines.empty() && split.lines[0].substr(0, 3) == "\xEF\xBB\xBF";
  if (bom) split.lines[0].remove_prefix(3);
  const std::vector<std::string_view>& lines = split.lines;
  const char delimiter = detect_delimiter(lines);

  Result<csv::Layout> found = csv::find_layout(lines, delimiter);
  if (!found) return make_error(found.error());
  csv::Layout& layout = *found;

  Trial trial;
  trial.warnings = std::move(layout.warnings);
  SourceInfo& source = trial.source;
  source.format = Format::Csv;
  source.bom = bom;
  source.delimiter = delimiter;
  source.line_ending = split.line_ending;
  source.final_newline = split.final_newline;

  // Data: from the first numeric row to the first blank line.
  std::size_t data_end = layout.data_begin;
  std::size_t widest = 0, widest_line = 0;
  while (data_end < lines.size() && !text::is_blank(lines[data_end], delimiter)) {
    const std::size_t n = text::used_cells(lines[data_end], delimiter);
    if (n > widest) {
      widest = n;
      widest_line = data_end + 1;
    }
    ++data_end;
  }
  const std::size_t frames = data_end - layout.data_begin;
  if (frames == 0)
    return make_error("line " + std::to_string(layout.data_begin + 1) + ": no data rows");
  if (layout.names.empty()) {
    layout.warnings.clear();  // the layout's own were moved to the trial above
    csv::headerless_labels(lines, delimiter, widest, layout);
    for (std::string& w : layout.warnings) trial.warnings.push_back(std::move(w));
  }
  const std::size_t first = static_cast<std::size_t>(layout.first_coord_column);
  if (layout.names.empty()) {
    // Headerless: the widest row decides how many markers there are.
    if (widest <= first)
      return make_error("line " + std::to_string(widest_line) + ": no coordinate columns");
    if ((widest - first) % 3 != 0)
      return make_error("line " + std::to_string(widest_line) + ": " +
                        std::to_string(widest - first) +
                        " coordinate columns is not a multiple of 3: a CSV without a header must "
                        "hold X, Y, Z triplets "
                        "(optionally after a frame and a time column)");
    layout.names.resize((widest - first) / 3);
    for (std::size_t m = 0; m < layout.names.size(); ++m)
      layout.names[m] = "M" + std::to_string(m + 1);
  } else if (widest > layout.width) {
    return make_error("line " + std::to_string(widest_line) + ": " + std::to_string(widest) +
                      " columns but the header describes " + std::to_string(layout.width) +
                      " (more coordinates than named markers)");
  }
  const std::size_t markers = layout.names.size();
  auto too_big = reader::check_size(frames, markers, bytes.size(), widest_line);
  if (!too_big.empty()) return make_error(too_big);
  reader::name_markers(layout.names, trial.warnings);
  trial.markers = std::move(layout.names);

  trial.xyz.assign(frames * markers * 3, std::numeric_limits<double>::quiet_NaN());
  trial.frame_numbers.resize(frames);
  if (layout.time_column >= 0) trial.times.resize(frames);
  source.rows.reserve(frames);
  text::DecimalStats stats;
  reader::MissingSpelling missing;
  const rows::RowLayout row_layout =
      rows::make_row_layout(layout.frame_column, layout.time_column, false, markers * 3,
                            layout.first_coord_column, layout.coord_columns);
  std::string error;
  for (std::size_t r = 0; r < frames; ++r) {
    const std::size_t i = layout.data_begin + r;
    double* time = layout.time_column >= 0 ? &trial.times[r] : nullptr;
    if (!rows::read_row(lines[i], i + 1, delimiter, row_layout, &trial.frame_numbers[r], time,
                        trial.xyz.data() + r * markers * 3, stats, missing, &error))
      return make_error(error);
    if (layout.frame_column < 0) trial.frame_numbers[r] = static_cast<double>(r + 1);
    source.rows.emplace_back(lines[i]);
  }

  std::size_t trailer_begin = data_end;
  std::size_t end = lines.size();
  // A final line ending does not count as a line of its own (split_lines).
  for (std::size_t i = 0; i < layout.data_begin; ++i) source.header_lines.emplace_back(lines[i]);
  for (std::size_t i = trailer_begin; i < end; ++i) source.trailer_lines.emplace_back(lines[i]);
  for (std::size_t i = trailer_begin; i < end; ++i) {
    if (!text::is_blank(lines[i], delimiter)) {
      trial.warnings.push_back("line " + std::to_string(i + 1) + ": " + std::to_string(end - i) +
                               " lines after the data (another section?) are kept verbatim "
                               "but not read");
      break;
    }
  }

  trial.units = layout.units;
  if (trial.units.empty()) {
    trial.units = "mm";
    trial.warnings.push_back("no units in the file; assuming mm");
  }
  trial.rate = layout.rate;
  if (trial.rate <= 0 && trial.times.size() >= 2) {
    // No rate line, but a time column: rate = frames per second spanned.
    const double span = trial.times.back() - trial.times.front();
    if (span > 0 && std::isfinite(span)) {
      trial.rate = static_cast<double>(frames - 1) / span;
      const double rounded = std::round(trial.rate);
      if (std::fabs(trial.rate - rounded) < 1e-6 * rounded) trial.rate = rounded;
      trial.warnings.push_back("rate " + text::format_shortest(trial.rate) +
                               " Hz derived from the time column");
    }
  }
  if (trial.rate <= 0) {
    trial.rate = 0;
    trial.warnings.push_back("no rate in the file; rate unknown (0)");
  }
  source.frame_column = layout.frame_column;
  source.time_column = layout.time_column;
  source.first_coord_column = layout.first_coord_column;
  source.coord_columns = std::move(layout.coord_columns);
  source.num_markers = markers;
  source.decimals = stats.decimals();
  source.exponent_notation = stats.exponent();
  source.exponent_char = stats.exponent_char();
  source.missing_text = missing.most_common();
  reader::finish_missing(trial);
  return trial;
}

}  // namespace gapless
