// TRC reader. Real TRC files stray far from the spec (see ../shared/data):
// comma delimiters, space-padded header values, NumFrames/NumMarkers that do
// not match the data, ragged rows with unnamed extra triplets, missing
// values as empty fields or NaN in any case. The rows are the truth; header
// disagreements become warnings.
#include <algorithm>
#include <cmath>
#include <limits>

#include "gapless/io.h"
#include "reader_util.h"
#include "row_reader.h"
#include "text_util.h"

namespace gapless {

namespace {

using text::CellKind;

// The header's keys line and values line. OpenSim reads them by name with
// empty fields skipped, and some of its own example files put two tabs
// between values (or keys): when both lines hold the same number of
// non-empty fields, those are paired in order. Otherwise they pair by
// position, so an empty value under its key (no Units) stays empty.
struct HeaderValues {
  std::vector<std::string_view> keys, values;
  void pair_non_empty() {
    auto non_empty = [](const std::vector<std::string_view>& cells) {
      std::vector<std::string_view> out;
      for (std::string_view c : cells)
        if (!text::trim(c).empty()) out.push_back(c);
      return out;
    };
    std::vector<std::string_view> k = non_empty(keys), v = non_empty(values);
    if (k.size() != v.size()) return;
    keys = std::move(k);
    values = std::move(v);
  }
  // The value under `key` (trimmed), or empty when absent.
  std::string_view get(std::string_view key) const {
    for (std::size_t i = 0; i < keys.size() && i < values.size(); ++i)
      if (text::iequals(text::trim(keys[i]), key)) return text::trim(values[i]);
    return {};
  }
  bool has(std::string_view key) const {
    for (std::string_view k : keys)
      if (text::iequals(text::trim(k), key)) return true;
    return false;
  }
};

double read_rate(const HeaderValues& header, std::vector<std::string>& warnings) {
  double rate = 0;
  const std::string_view data_rate = header.get("DataRate");
  if (text::parse_number(data_rate, &rate) && rate > 0) return rate;
  const std::string_view camera_rate = header.get("CameraRate");
  if (text::parse_number(camera_rate, &rate) && rate > 0) {
    warnings.push_back("line 3: DataRate '" + text::quote(data_rate) +
                       "' is not a valid rate; using " + "CameraRate " + std::string(camera_rate) +
                       " Hz");
    return rate;
  }
  warnings.push_back("line 3: no valid DataRate or CameraRate (DataRate '" +
                     text::quote(data_rate) + "', CameraRate '" + text::quote(camera_rate) +
                     "'); rate unknown (0)");
  return 0;
}

// Markers the axis row covers: the largest n among its X<n>/Y<n>/Z<n>
// labels, but never more than the labels cover at three to a marker (a lone
// 'Y150680' is one column, not 150680 markers). 0 when there is none.
std::size_t axis_row_markers(const std::vector<std::string_view>& cells) {
  std::size_t most = 0, labels = 0;
  for (std::string_view c : cells) {
    c = text::trim(c);
    if (c.size() < 2 ||
        (c[0] != 'X' && c[0] != 'Y' && c[0] != 'Z' && c[0] != 'x' && c[0] != 'y' && c[0] != 'z'))
      continue;
    std::size_t n = 0;
    bool digits = true;
    for (std::size_t i = 1; i < c.size() && digits; ++i) {
      digits = c[i] >= '0' && c[i] <= '9';
      if (digits && n < 1000000) n = n * 10 + static_cast<std::size_t>(c[i] - '0');
    }
    if (digits) {
      most = std::max(most, n);
      ++labels;
    }
  }
  return std::min(most, (labels + 2) / 3);
}

// Marker names from the "Frame#\tTime\tname\t\t\tname2..." row. Names normally
// sit every third cell from cell 2; a gap there is an unnamed marker. Some
// writers misalign them (opensim-core std_walking2_markers.trc puts them two
// apart); then the names are taken in order with a warning.
std::vector<std::string> marker_names(const std::vector<std::string_view>& cells,
                                      std::vector<std::string>& warnings) {
  bool aligned = true;
  std::size_t last = 0;
  for (std::size_t c = 2; c < cells.size(); ++c) {
    if (text::trim(cells[c]).empty()) continue;
    if ((c - 2) % 3 != 0) aligned = false;
    last = c;
  }
  std::vector<std::string> names;
  if (aligned) {
    if (last >= 2) names.resize((last - 2) / 3 + 1);
    for (std::size_t m = 0; m < names.size(); ++m)
      names[m] = std::string(text::trim(cells[2 + 3 * m]));
  } else {
    warnings.push_back("line 4: marker names are not three columns apart; taking them in order");
    for (std::size_t c = 2; c < cells.size(); ++c)
      if (!text::trim(cells[c]).empty()) names.emplace_back(text::trim(cells[c]));
  }
  return names;
}

}  // namespace

Result<Trial> read_trc(std::string_view bytes, const ReadOptions& options) {
  const std::string empty = reader::empty_message(bytes);
  if (!empty.empty()) return make_error(empty);
  const text::Lines split = text::split_lines(bytes);
  const std::vector<std::string_view>& lines = split.lines;
  std::string_view first = lines[0];
  if (first.substr(0, 3) == "\xEF\xBB\xBF") first.remove_prefix(3);  // UTF-8 BOM
  if (first.substr(0, 12) != "PathFileType")
    return make_error("line 1: not a TRC file (expected it to start with 'PathFileType')");
  if (lines.size() < 4)
    return make_error("line " + std::to_string(lines.size() + 1) +
                      ": the header ends early; a TRC needs the PathFileType line, the header "
                      "keys and values, and the 'Frame#' marker-name row");

  Trial trial;
  SourceInfo& source = trial.source;
  source.format = Format::Trc;
  source.line_ending = split.line_ending;
  source.final_newline = split.final_newline;
  // pandas-exported TRCs use commas throughout; the key line tells which.
  const std::string_view key_line = lines[1];
  const auto tabs = std::count(key_line.begin(), key_line.end(), '\t');
  const auto commas = std::count(key_line.begin(), key_line.end(), ',');
  const char delimiter = tabs == 0 && commas > 0 ? ',' : '\t';
  source.delimiter = delimiter;

  HeaderValues header;
  text::split_cells(lines[1], delimiter, header.keys);
  text::split_cells(lines[2], delimiter, header.values);
  header.pair_non_empty();
  if (!header.has("DataRate") && !header.has("CameraRate") && !header.has("NumFrames")) {
    // Marker names may hold spaces, so spaces cannot stand for tabs.
    if (tabs == 0 && commas == 0 && key_line.find("DataRate ") != std::string_view::npos)
      return make_error(
          "line 2: the cells are separated by spaces; TRC cells are separated by tabs (or "
          "commas): export the file again, or replace the spaces between cells with tabs");
    return make_error(
        "line 2: expected the header keys (DataRate, CameraRate, NumFrames, "
        "NumMarkers, Units, ...)");
  }
  trial.rate = read_rate(header, trial.warnings);
  trial.units = std::string(header.get("Units"));
  if (trial.units.empty()) {
    trial.units = "mm";
    trial.warnings.push_back("line 3: no Units value; assuming mm");
  }

  std::vector<std::string_view> cells;
  text::split_cells(lines[3], delimiter, cells);
  if (!text::iequals(text::trim(cells[0]), "Frame#"))
    return make_error("line 4: expected the marker-name row starting with 'Frame#', found '" +
                      text::quote(text::trim(cells[0])) + "'");
  std::vector<std::string> names = marker_names(cells, trial.warnings);

  // After the names: an optional X1/Y1/Z1 row, then blank separator lines.
  std::size_t line = 4;
  std::size_t axis_markers = 0;
  if (line < lines.size()) {
    text::split_cells(lines[line], delimiter, cells);
    double ignored = 0;
    if (!text::parse_number(text::trim(cells[0]), &ignored)) {
      axis_markers = axis_row_markers(cells);
      ++line;
    }
  }
  while (line < lines.size() && text::is_blank(lines[line], delimiter)) ++line;
  const std::size_t data_begin = line;
  std::size_t data_end = lines.size();
  while (data_end > data_begin && text::is_blank(lines[data_end - 1], delimiter)) --data_end;
  if (data_begin == data_end)
    return make_error("line " + std::to_string(data_begin + 1) + ": no data rows after the header");

  // Pass 1: which lines are rows and how wide the widest is (ragged files).
  std::vector<std::size_t> row_lines;
  std::size_t widest = 0, widest_line = 0;
  for (std::size_t i = data_begin; i < data_end; ++i) {
    if (text::is_blank(lines[i], delimiter)) {
      trial.warnings.push_back("line " + std::to_string(i + 1) +
                               ": blank line inside the data skipped (it is not written back)");
      continue;
    }
    row_lines.push_back(i);
    const std::size_t n = text::used_cells(lines[i], delimiter);
    const std::size_t coordinates = n > 2 ? n - 2 : 0;
    if (coordinates > widest) {
      widest = coordinates;
      widest_line = i + 1;
    }
  }
  const std::size_t frames = row_lines.size();
  const std::size_t row_markers = (widest + 2) / 3;
  const std::size_t markers = std::max({names.size(), row_markers, axis_markers});
  if (markers == 0) return make_error("no markers: the file names none and its rows hold none");
  auto too_big = reader::check_size(frames, markers, bytes.size(), widest_line);
  if (!too_big.empty()) return make_error(too_big);
  if (row_markers > names.size() && !names.empty())
    trial.warnings.push_back("line " + std::to_string(widest_line) + ": rows hold up to " +
                             std::to_string(row_markers) + " markers but the header names " +
                             std::to_string(names.size()) +
                             "; the extra columns are read as unnamed markers");
  names.resize(markers);
  reader::name_markers(names, trial.warnings);
  trial.markers = std::move(names);

  // Pass 2: parse.
  trial.xyz.assign(frames * markers * 3, std::numeric_limits<double>::quiet_NaN());
  trial.frame_numbers.resize(frames);
  trial.times.resize(frames);
  source.rows.reserve(frames);
  text::DecimalStats stats;
  reader::MissingSpelling missing;
  const rows::RowLayout layout = rows::make_row_layout(0, 1, true, markers * 3, 2, {});
  std::string error;
  for (std::size_t r = 0; r < frames; ++r) {
    const std::size_t i = row_lines[r];
    if (!rows::read_row(lines[i], i + 1, delimiter, layout, &trial.frame_numbers[r],
                        &trial.times[r], trial.xyz.data() + r * markers * 3, stats, missing,
                        &error))
      return make_error(error);
    source.rows.emplace_back(lines[i]);
  }

  // Header counts are often stale (a trimmed trial keeps the original
  // NumFrames); they only earn a warning.
  double claimed = 0;
  const std::string_view num_frames = header.get("NumFrames");
  if (!text::parse_number(num_frames, &claimed) || claimed != static_cast<double>(frames))
    trial.warnings.push_back("line 3: NumFrames says '" + text::quote(num_frames) +
                             "' but the file has " + std::to_string(frames) +
                             " data rows; using the rows");
  const std::string_view num_markers = header.get("NumMarkers");
  if (!text::parse_number(num_markers, &claimed) || claimed != static_cast<double>(markers))
    trial.warnings.push_back("line 3: NumMarkers says '" + text::quote(num_markers) +
                             "' but the file has " + std::to_string(markers) + " markers");
  for (std::size_t i = 0; i < data_begin; ++i) source.header_lines.emplace_back(lines[i]);
  for (std::size_t i = data_end; i < lines.size(); ++i) source.trailer_lines.emplace_back(lines[i]);
  source.frame_column = 0;
  source.time_column = 1;
  source.first_coord_column = 2;
  source.num_markers = markers;
  source.decimals = stats.decimals();
  source.exponent_notation = stats.exponent();
  source.exponent_char = stats.exponent_char();
  source.missing_text = missing.most_common();
  reader::zero_triplets(trial, options.zeros_missing);
  reader::finish_missing(trial);
  return trial;
}

}  // namespace gapless
