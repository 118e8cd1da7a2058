// Reading data rows, shared by the TRC and CSV readers: one pass over each
// line finds its cells and parses the numbers in them, with the common cell
// ("123.456", "-0.5", "") read inline (text::scan_plain_number) and every
// other one through text::parse_cell, so the values, the warnings and the
// messages are those of splitting the line and parsing each cell.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "reader_util.h"
#include "text_util.h"

namespace gapless::rows {

// What each cell of a data row holds, up to the last cell that is read.
struct RowLayout {
  static constexpr int kIgnored = -1, kFrame = -2, kTime = -3;
  std::vector<int> role;  // per cell: a coordinate index k >= 0, or one of the above
  int frame_column = -1;  // -1: the file has none
  int time_column = -1;
  bool time_required = false;  // a row without a time cell is an error (TRC), else missing
};

// Coordinate k sits in cell coord_columns[k], or first_coord_column + k when
// coord_columns is empty.
RowLayout make_row_layout(int frame_column, int time_column, bool time_required,
                          std::size_t coordinates, int first_coord_column,
                          const std::vector<int>& coord_columns);

// Reads one data row (`line_number` 1-based, for messages) into *frame,
// *time and xyz[k] (xyz set to NaN beforehand: cells past a short row's end
// stay missing), tallying number cells in `stats` and missing ones in
// `missing`. On a bad cell returns false with the message the readers give:
// the frame cell's first, then the time cell's, then the first bad
// coordinate's, naming its line and column.
bool read_row(std::string_view line, std::size_t line_number, char delimiter,
              const RowLayout& layout, double* frame, double* time, double* xyz,
              text::DecimalStats& stats, reader::MissingSpelling& missing, std::string* error);

}  // namespace gapless::rows
