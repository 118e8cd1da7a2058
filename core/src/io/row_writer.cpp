#include "row_writer.h"

#include <algorithm>
#include <cmath>

#include "gapless/progress.h"
#include "text_util.h"

namespace gapless::rows {

bool source_texts_usable(const Trial& trial) {
  const SourceInfo& s = trial.source;
  return !s.rows.empty() && s.rows.size() == trial.num_frames() &&
         s.num_markers == trial.num_markers() &&
         (s.coord_columns.empty() || s.coord_columns.size() == 3 * s.num_markers);
}

NumberFormat::NumberFormat(const Trial& trial)
    : decimals_(trial.source.decimals),
      exponent_(trial.source.exponent_notation),
      exponent_char_(trial.source.exponent_char) {
  // A filled value must be precise enough to be useful even when the file was
  // written coarsely: at least a micrometre, i.e. 3 decimals in mm, 4 in cm,
  // 5 in inches, 6 in m. In e-notation the mantissa gets at least 6 decimals (7 significant
  // digits), which is finer than a micrometre for any marker position.
  if (exponent_) {
    decimals_ = std::max(decimals_, 6);
  } else {
    const double per_unit = mm_per_unit(trial.units);
    const int minimum = per_unit >= 1000 ? 6 : per_unit > 10 ? 5 : per_unit >= 10 ? 4 : 3;
    decimals_ = std::max(decimals_, minimum);
  }
  decimals_ = std::min(decimals_, 17);
}

void NumberFormat::append(std::string& out, double value) const {
  if (exponent_) {
    text::append_exponent(out, value, decimals_, exponent_char_);
  } else {
    text::append_fixed(out, value, decimals_);
  }
}

std::size_t source_rows_capacity(const SourceInfo& source) {
  std::size_t bytes = 0, lines = 0;
  for (const std::vector<std::string>* part :
       {&source.header_lines, &source.rows, &source.trailer_lines}) {
    for (const std::string& line : *part) bytes += line.size();
    lines += part->size();
  }
  bytes += lines * source.line_ending.size();
  return bytes + bytes / 8 + 4096;
}

void append_lines(std::string& out, const std::vector<std::string>& lines, std::string_view eol) {
  for (const std::string& line : lines) {
    out += line;
    out += eol;
  }
}

namespace {

// Cell of coordinate k (marker k / 3, axis k % 3) in the source rows.
std::size_t coord_column(const SourceInfo& s, std::size_t k) {
  if (!s.coord_columns.empty()) return static_cast<std::size_t>(s.coord_columns[k]);
  return static_cast<std::size_t>(std::max(s.first_coord_column, 0)) + k;
}

// Frame numbers and times: original text if it still parses to the value.
void append_label(std::string& out, double value, std::string_view original, bool have_original,
                  bool trim_original) {
  if (have_original) {
    double parsed = 0;
    const std::string_view t = text::trim(original);
    const bool number = text::parse_number(t, &parsed);
    // A missing label keeps its own text too: empty, or a NaN spelling
    // ("NaN", "-1.#IND"), as the reader read it.
    if ((number && text::same_bits(parsed, value)) ||
        (!number && std::isnan(value) && (t.empty() || text::is_nan_text(t)))) {
      out += trim_original ? t : original;
      return;
    }
  }
  if (!std::isnan(value)) out += text::format_shortest(value);
}

// How the reader saw coordinate k's triplet in the source row.
struct Triplet {
  bool partial = false;  // a number beside a missing or absent cell
  bool zeros = false;    // exactly 0, 0, 0 (QTM's gap; a TRC read with zeros_missing)
};

Triplet source_triplet(const SourceInfo& s, const std::vector<std::string_view>& cells,
                       std::size_t k) {
  const std::size_t first = k - k % 3;
  int numbers = 0, zeros = 0;
  for (std::size_t a = 0; a < 3; ++a) {
    const std::size_t c = coord_column(s, first + a);
    double v = 0;
    if (c < cells.size() && text::parse_cell(cells[c], &v) == text::CellKind::Number) {
      ++numbers;
      zeros += v == 0 ? 1 : 0;
    }
  }
  Triplet t;
  t.partial = numbers > 0 && numbers < 3;
  t.zeros = zeros == 3;
  return t;
}

// Coordinate k of a row (`cells`: the source row, empty when unusable). The
// rules, in order:
//  - a cell whose value is unchanged keeps its text;
//  - a measured cell of a partial triplet keeps its text whatever the value:
//    the reader took the sample as missing, and a fill replaces only the
//    coordinates the file lacks (the measured ones are the file's truth);
//  - in the source row rewritten (`same_file`), a missing cell still missing
//    keeps its text ("NaN" stays "NaN": OpenSim counts the cells of a row,
//    and empty last cells change that count); in a fresh row it is `missing`;
//  - in the source row, a number the reader took as missing for being
//    0, 0, 0 (QTM's gap, a TRC read with zeros_missing) and no fill replaced
//    keeps its text; a fill of it is written (the triplet is not partial).
//    Not in a fresh row: in another format the zeros would read as a position;
//  - otherwise a NaN is `missing` (deleted on purpose) and a value is the
//    fill, formatted.
void append_coordinate(std::string& out, const double value, const SourceInfo& s,
                       const std::vector<std::string_view>& cells, std::size_t k, bool same_file,
                       const NumberFormat& format, std::string_view missing) {
  const std::size_t c = cells.empty() ? 0 : coord_column(s, k);
  if (c < cells.size()) {
    const std::string_view original = cells[c];
    const std::string_view kept = same_file ? original : text::trim(original);
    double parsed = 0;
    const text::CellKind kind = text::parse_cell(original, &parsed);
    if (kind == text::CellKind::Number && text::same_bits(parsed, value)) {
      out += kept;
      return;
    }
    if (kind == text::CellKind::Missing && std::isnan(value)) {
      out += same_file ? kept : missing;
      return;
    }
    if (kind == text::CellKind::Number) {
      const Triplet t = source_triplet(s, cells, k);
      if (t.partial || (same_file && t.zeros && std::isnan(value))) {
        out += kept;
        return;
      }
    }
  }
  if (std::isnan(value)) {
    out += missing;
  } else {
    format.append(out, value);
  }
}

}  // namespace

namespace {

// True when append_label would write `original` itself.
bool label_unchanged(double value, std::string_view original) {
  double parsed = 0;
  const std::string_view t = text::trim(original);
  const bool number = text::parse_number(t, &parsed);
  return (number && text::same_bits(parsed, value)) || (!number && std::isnan(value) && t.empty());
}

const char* cell_end(const char* p, const char* end, char delimiter) {
  while (p != end && *p != delimiter) ++p;
  return p;
}

}  // namespace

// The source line is copied in runs: only the cells whose text changes are
// rewritten, each by the rules above, and the cells in between (delimiters
// included) are copied as they are. The common cells are settled inline: a
// plain number (text::scan_plain_number) that reads as the value it had, and
// an empty cell still missing; any other coordinate cell takes
// append_coordinate, as every cell once did.
void append_source_row(std::string& out, const Trial& trial, std::size_t frame,
                       const NumberFormat& format, std::string_view missing,
                       std::vector<std::string_view>& cells) {
  if (frame % 4096 == 0) heartbeat();  // writing a long trial takes a while
  const SourceInfo& s = trial.source;
  const std::string& row = s.rows[frame];
  const char delimiter = s.delimiter;
  const char* const begin = row.data();
  const char* const end = begin + row.size();
  const std::size_t coords = trial.num_markers() * 3;
  const double* xyz = trial.xyz.data() + frame * coords;
  const bool with_time = !trial.times.empty();
  bool split = false;  // `cells` holds the row's cells (split only when a rule needs them)
  auto split_row = [&] {
    if (!split) text::split_cells(row, delimiter, cells);
    split = true;
  };
  const char* run = begin;  // start of the text not copied yet
  const char* p = begin;
  std::size_t k = 0;  // next coordinate; their columns ascend
  std::size_t c = 0;
  for (;; ++c) {
    while (k < coords && coord_column(s, k) < c) ++k;
    const char* e = nullptr;
    bool kept = true;
    if (static_cast<int>(c) == s.frame_column ||
        (static_cast<int>(c) == s.time_column && with_time)) {
      e = cell_end(p, end, delimiter);
      const double value =
          static_cast<int>(c) == s.frame_column ? trial.frame_numbers[frame] : trial.times[frame];
      const std::string_view original(p, static_cast<std::size_t>(e - p));
      if (!label_unchanged(value, original)) {
        out.append(run, static_cast<std::size_t>(p - run));
        append_label(out, value, original, true, false);
        run = e;
      }
    } else if (k < coords && coord_column(s, k) == c) {
      double parsed = 0;
      int decimals = 0;
      char exponent_char = 0;
      const char* stop = text::scan_plain_number(p, end, &parsed, &decimals, &exponent_char);
      if (stop != nullptr && (stop == end || *stop == delimiter)) {
        e = stop;
        kept = text::same_bits(parsed, xyz[k]);
      } else {
        e = cell_end(p, end, delimiter);
        kept = e == p && std::isnan(xyz[k]);  // empty and still missing
      }
      if (!kept) {
        split_row();
        out.append(run, static_cast<std::size_t>(p - run));
        append_coordinate(out, xyz[k], s, cells, k, true, format, missing);
        run = e;
      }
    } else {
      e = cell_end(p, end, delimiter);
    }
    if (e == end) break;
    p = e + 1;
  }
  out.append(run, static_cast<std::size_t>(end - run));
  // A short (ragged) row stays short unless a value was filled past its end.
  const std::size_t cell_count = c + 1;
  std::size_t width = cell_count;
  for (std::size_t j = coords; j-- > 0;) {
    if (coord_column(s, j) < width) break;
    if (!std::isnan(xyz[j])) {
      width = coord_column(s, j) + 1;
      break;
    }
  }
  if (width == cell_count) return;
  split_row();
  for (c = cell_count; c < width; ++c) {
    while (k < coords && coord_column(s, k) < c) ++k;
    out += delimiter;
    if (static_cast<int>(c) == s.frame_column) {
      append_label(out, trial.frame_numbers[frame], {}, false, false);
    } else if (static_cast<int>(c) == s.time_column && with_time) {
      append_label(out, trial.times[frame], {}, false, false);
    } else if (k < coords && coord_column(s, k) == c) {
      append_coordinate(out, xyz[k], s, cells, k, true, format, missing);
    }
  }
}

void append_fresh_row(std::string& out, const Trial& trial, std::size_t frame, char delimiter,
                      bool with_frame, bool with_time, const NumberFormat& format,
                      std::string_view missing, std::vector<std::string_view>& cells) {
  if (frame % 4096 == 0) heartbeat();  // writing a long trial takes a while
  const SourceInfo& s = trial.source;
  const bool originals = source_texts_usable(trial);
  if (originals) {
    text::split_cells(s.rows[frame], s.delimiter, cells);
  } else {
    cells.clear();
  }
  auto original = [&](std::ptrdiff_t column, std::string_view* text) {
    if (!originals || column < 0 || static_cast<std::size_t>(column) >= cells.size()) return false;
    *text = cells[static_cast<std::size_t>(column)];
    return true;
  };
  bool need_delimiter = false;
  std::string_view t;
  if (with_frame) {
    const bool have = original(s.frame_column, &t);
    append_label(out, trial.frame_numbers[frame], t, have, true);
    need_delimiter = true;
  }
  if (with_time) {
    if (need_delimiter) out += delimiter;
    if (!trial.times.empty()) {
      const bool have = original(s.time_column, &t);
      append_label(out, trial.times[frame], t, have, true);
    } else if (trial.rate > 0) {
      // A file without a time column (a C3D): the time of its frame number,
      // frame 1 (or 0, in files that count from 0) at 0 s, as the page shows it.
      double t0 = static_cast<double>(frame);
      if (trial.frame_numbers.size() == trial.num_frames() && !trial.frame_numbers.empty())
        t0 = trial.frame_numbers[frame] - (trial.frame_numbers[0] >= 1 ? 1.0 : 0.0);
      out += text::format_shortest(t0 / trial.rate);
    }
    need_delimiter = true;
  }
  const std::size_t markers = trial.num_markers();
  const double* xyz = trial.xyz.data() + frame * markers * 3;
  for (std::size_t k = 0; k < markers * 3; ++k) {
    if (need_delimiter) out += delimiter;
    need_delimiter = true;
    append_coordinate(out, xyz[k], s, cells, k, false, format, missing);
  }
}

std::vector<double> measured_xyz(const Trial& trial) {
  std::vector<double> xyz = trial.xyz;
  if (!source_texts_usable(trial)) return xyz;
  const SourceInfo& s = trial.source;
  const std::size_t coords = trial.num_markers() * 3;
  std::vector<std::string_view> cells;
  for (std::size_t f = 0; f < trial.num_frames(); ++f) {
    text::split_cells(s.rows[f], s.delimiter, cells);
    double* p = xyz.data() + f * coords;
    for (std::size_t k = 0; k < coords; k += 3) {
      if (std::isnan(p[k]) || std::isnan(p[k + 1]) || std::isnan(p[k + 2])) continue;  // unfilled
      if (!source_triplet(s, cells, k).partial) continue;
      for (std::size_t a = 0; a < 3; ++a) {
        const std::size_t c = coord_column(s, k + a);
        double v = 0;
        if (c < cells.size() && text::parse_cell(cells[c], &v) == text::CellKind::Number)
          p[k + a] = v;
      }
    }
  }
  return xyz;
}

}  // namespace gapless::rows
