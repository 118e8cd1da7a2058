// The trial model: frames x markers x 3 doubles, NaN = missing, plus what the
// source file's header carried so a writer can reproduce the file.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace gapless {

enum class Format { Trc, Csv, C3d, Qualisys, Motive };

// Where a C3D's point samples sit (c3d_format.h's Layout is this plus the
// number codec).
struct C3dLayout {
  int processor = 84;             // 84 Intel, 85 DEC (VAX floats), 86 SGI/MIPS
  bool floats = true;             // POINT:SCALE < 0: samples are 32-bit floats
  double scale = 1.0;             // |POINT:SCALE|: file units per int16 step
  std::size_t data_offset = 0;    // byte of frame 0, point 0
  std::size_t frame_bytes = 0;    // one frame's points and analog samples
  std::size_t frames = 0;
  std::size_t points = 0;         // POINT:USED (markers plus excluded outputs)
};

struct C3dSource {
  std::shared_ptr<const std::string> bytes;  // the whole file
  std::vector<std::size_t> marker_points;    // per marker: its index among the points
  C3dLayout layout;
};

// Everything a writer needs to reproduce the source file byte-for-byte apart
// from the filled samples. Filled by the reader of `format`; opaque to the
// fill code. Each data line is stored once, verbatim; writers re-split it
// (cheap) instead of keeping a string per cell, so a 120 000 x 60 trial costs
// about its file size here.
struct SourceInfo {
  Format format = Format::Trc;
  char delimiter = '\t';
  std::string line_ending = "\n";
  bool final_newline = true;
  // CSV: the file starts with a UTF-8 byte-order mark, which the stored lines
  // leave out (it is not part of the first cell) and the writer puts back.
  // Other formats keep it in their first header line.
  bool bom = false;
  // Verbatim lines before the first data row (without line endings), in order;
  // for TRC the five header lines plus any blank separator lines.
  std::vector<std::string> header_lines;
  // Verbatim lines after the last data row (blank lines, other CSV sections).
  std::vector<std::string> trailer_lines;
  // One verbatim data line per frame (without line ending). Empty when the
  // trial did not come from a file.
  std::vector<std::string> rows;
  // Where the rows keep their columns (0-based cell index, -1 = absent).
  // Coordinates are contiguous: marker m axis a is cell first_coord_column+3m+a.
  int frame_column = 0;
  int time_column = 1;
  int first_coord_column = 2;
  // When not empty, coordinate k (marker k / 3, axis k % 3) sits in cell
  // coord_columns[k] instead, ascending: Motive puts rigid-body and bone
  // columns between its markers.
  std::vector<int> coord_columns;
  // Markers the rows were read as; a writer uses `rows` only when the trial
  // still has this many markers and rows.size() frames.
  std::size_t num_markers = 0;
  // How filled values are written: the file's most common decimals (at least
  // a micrometre's worth, see the writers), or e-notation if the file used it.
  int decimals = 5;
  bool exponent_notation = false;
  char exponent_char = 'E';
  // Text written for a cell that became missing (a cell missing in the file
  // keeps its own text): the file's usual spelling, "NaN" in MATLAB exports
  // and some TRCs, "" in Vicon's; QTM's zero triplet; "" for Motive.
  std::string missing_text;
  // C3D (see c3d_reader.cpp): the whole file, shared by copies of the trial
  // and written back with only changed point samples re-encoded.
  C3dSource c3d;
  // What the source can store of a filled coordinate: when `storable_step`
  // is > 0, a value must round to at most `storable_steps` multiples of it
  // (an int16 C3D: POINT:SCALE and 32767); `storable_range` names that range
  // for messages. Set by the reader; the fill leaves a gap that would not fit.
  double storable_step = 0;
  double storable_steps = 0;
  std::string storable_range;
  bool storable(double value) const {
    return !(storable_step > 0) || std::fabs(std::round(value / storable_step)) <= storable_steps;
  }
};

// The per-sample accessors below are inlined everywhere. In the wasm build
// some files are compiled for size (-Oz) and the whole module is linked with
// link-time optimisation, which keeps one copy of each inline function: when
// that copy came from a size-optimised file it was called, not inlined, from
// the numerical code (about a tenth of auto's time in wasm).
#if defined(__GNUC__) || defined(__clang__)
#define GAPLESS_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define GAPLESS_ALWAYS_INLINE inline
#endif

struct Trial {
  std::vector<std::string> markers;
  double rate = 0.0;                  // Hz; 0 when the file does not say
  std::string units = "mm";           // "mm", "cm", "m" (or what the file says)
  std::vector<double> frame_numbers;  // one per frame, as in the file
  std::vector<double> times;          // one per frame; empty when absent
  std::vector<double> xyz;            // frames * markers * 3, NaN = missing
  SourceInfo source;
  std::vector<std::string> warnings;  // reader's notes (e.g. NumFrames mismatch)

  std::size_t num_markers() const { return markers.size(); }
  std::size_t num_frames() const {
    return markers.empty() ? frame_numbers.size() : xyz.size() / (3 * markers.size());
  }
  GAPLESS_ALWAYS_INLINE double& at(std::size_t frame, std::size_t marker, int axis) {
    return xyz[(frame * markers.size() + marker) * 3 + axis];
  }
  GAPLESS_ALWAYS_INLINE double at(std::size_t frame, std::size_t marker, int axis) const {
    return xyz[(frame * markers.size() + marker) * 3 + axis];
  }
  // A marker is missing in a frame when any of its coordinates is missing.
  GAPLESS_ALWAYS_INLINE bool missing(std::size_t frame, std::size_t marker) const {
    const double* p = &xyz[(frame * markers.size() + marker) * 3];
    return std::isnan(p[0]) || std::isnan(p[1]) || std::isnan(p[2]);
  }
};
#undef GAPLESS_ALWAYS_INLINE

// Millimetres per file unit ("mm" -> 1, "cm" -> 10, "m" -> 1000, "in" ->
// 25.4, and those spelt out: "metres", "meters", "inch"...; any case,
// padded); 1 when unknown. web/src/shared/geometry.js mmPerUnit is the same
// table.
double mm_per_unit(const std::string& units);
// Whether mm_per_unit knows `units` (an unknown unit is read as mm, with a
// warning from read_trial).
bool known_units(const std::string& units);

// Sets all three coordinates to NaN wherever any one is missing, so the
// model's "missing" is the same for every axis.
void normalize_missing(Trial& trial);

}  // namespace gapless
