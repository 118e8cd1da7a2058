#include "row_reader.h"

#include <algorithm>
#include <limits>

namespace gapless::rows {

RowLayout make_row_layout(int frame_column, int time_column, bool time_required,
                          std::size_t coordinates, int first_coord_column,
                          const std::vector<int>& coord_columns) {
  RowLayout layout;
  layout.frame_column = frame_column;
  layout.time_column = time_column;
  layout.time_required = time_required;
  auto column_of = [&](std::size_t k) {
    return coord_columns.empty() ? static_cast<std::size_t>(first_coord_column) + k
                                 : static_cast<std::size_t>(coord_columns[k]);
  };
  std::size_t width = 0;
  if (frame_column >= 0) width = std::max(width, static_cast<std::size_t>(frame_column) + 1);
  if (time_column >= 0) width = std::max(width, static_cast<std::size_t>(time_column) + 1);
  for (std::size_t k = 0; k < coordinates; ++k) width = std::max(width, column_of(k) + 1);
  layout.role.assign(width, RowLayout::kIgnored);
  for (std::size_t k = 0; k < coordinates; ++k) layout.role[column_of(k)] = static_cast<int>(k);
  if (frame_column >= 0) layout.role[static_cast<std::size_t>(frame_column)] = RowLayout::kFrame;
  if (time_column >= 0) layout.role[static_cast<std::size_t>(time_column)] = RowLayout::kTime;
  return layout;
}

namespace {

const char* cell_end(const char* p, const char* end, char delimiter) {
  while (p != end && *p != delimiter) ++p;
  return p;
}

}  // namespace

bool read_row(std::string_view line, std::size_t line_number, char delimiter,
              const RowLayout& layout, double* frame, double* time, double* xyz,
              text::DecimalStats& stats, reader::MissingSpelling& missing, std::string* error) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const char* p = line.data();
  const char* const end = p + line.size();
  std::string_view frame_cell, time_cell, bad_cell;
  bool have_time = false, bad = false;
  std::size_t bad_column = 0;
  const std::size_t columns = layout.role.size();
  for (std::size_t c = 0; c < columns; ++c) {
    const int role = layout.role[c];
    if (role >= 0) {
      double value = 0;
      int decimals = 0;
      char exponent_char = 0;
      const char* stop = text::scan_plain_number(p, end, &value, &decimals, &exponent_char);
      if (stop != nullptr && (stop == end || *stop == delimiter)) {
        xyz[role] = value;
        stats.add_plain(decimals, exponent_char);
        p = stop;
      } else if (p == end || *p == delimiter) {
        xyz[role] = kNaN;
        missing.add_empty();
      } else {
        const char* e = cell_end(p, end, delimiter);
        const std::string_view cell(p, static_cast<std::size_t>(e - p));
        const text::CellKind kind = text::parse_cell(cell, &xyz[role]);
        if (kind == text::CellKind::Invalid) {
          if (!bad) bad_cell = cell, bad_column = c;
          bad = true;
        } else if (kind == text::CellKind::Number) {
          stats.add(cell);
        } else {
          missing.add(cell);
        }
        p = e;
      }
    } else {
      const char* e = cell_end(p, end, delimiter);
      const std::string_view cell(p, static_cast<std::size_t>(e - p));
      if (role == RowLayout::kFrame) frame_cell = cell;
      if (role == RowLayout::kTime) time_cell = cell, have_time = true;
      p = e;
    }
    if (p == end) break;  // the row's last cell
    ++p;                  // the delimiter
  }
  if (layout.frame_column >= 0) {
    double value = 0;
    if (!text::parse_number(text::trim(frame_cell), &value)) {
      *error = text::cell_error(line_number, static_cast<std::size_t>(layout.frame_column) + 1,
                                frame_cell, "is not a frame number");
      return false;
    }
    *frame = value;
  }
  if (layout.time_column >= 0) {
    double value = 0;
    if ((!have_time && layout.time_required) ||
        text::parse_cell(time_cell, &value) == text::CellKind::Invalid) {
      *error = text::cell_error(line_number, static_cast<std::size_t>(layout.time_column) + 1,
                                time_cell, "is not a time");
      return false;
    }
    *time = value;
  }
  if (bad) {
    *error = text::coordinate_error(line_number, bad_column + 1, bad_cell);
    return false;
  }
  return true;
}

}  // namespace gapless::rows
