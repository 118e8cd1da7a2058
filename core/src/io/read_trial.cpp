// Format detection by content (extensions lie: mogapfill's gait-raw.c3d is a
// CSV) and dispatch to the format readers and writers.
#include "gapless/io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "reader_util.h"
#include "text_util.h"

namespace gapless {

namespace {

// Text files we read never contain NUL or most other control bytes.
bool looks_binary(std::string_view bytes, std::size_t* offset) {
  const std::size_t n = bytes.size() < 65536 ? bytes.size() : 65536;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(bytes[i]);
    if (c == 0 || (c < 0x20 && c != '\t' && c != '\n' && c != '\r' && c != '\f' && c != '\v')) {
      *offset = i;
      return true;
    }
  }
  return false;
}

// UTF-16 (Notepad's "Unicode", Excel's "Unicode Text"): a byte-order mark,
// or ASCII text with a NUL beside every character. Without the check the
// file reads as "byte 2 is 0x00", which names the symptom, not the cause.
bool looks_utf16(std::string_view b) {
  if (b.substr(0, 2) == "\xFF\xFE" || b.substr(0, 2) == "\xFE\xFF") return true;
  const std::size_t n = (b.size() < 64 ? b.size() : 64) & ~std::size_t{1};
  if (n < 4) return false;
  for (std::size_t nul = 0; nul < 2; ++nul) {  // little-endian: the odd bytes are NUL
    bool all = true;
    for (std::size_t i = 0; i < n && all; ++i) {
      const unsigned char c = static_cast<unsigned char>(b[i]);
      all = (i % 2 == (nul == 0 ? 1 : 0))
                ? c == 0
                : (c >= 0x20 && c < 0x7F) || c == '\t' || c == '\n' || c == '\r';
    }
    if (all) return true;
  }
  return false;
}

std::string lower_prefix(std::string_view s, std::size_t n) {
  std::string out(s.substr(0, n));
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

// Binary files people drop by mistake, by their signature; "" if none.
std::string binary_kind(std::string_view b) {
  if (b.substr(0, 4) == "\x89PNG") return "a PNG image, not a marker file";
  if (b.substr(0, 3) == "\xFF\xD8\xFF") return "a JPEG image, not a marker file";
  if (b.substr(0, 4) == "GIF8") return "a GIF image, not a marker file";
  if (b.substr(0, 5) == "%PDF-") return "a PDF document, not a marker file";
  if (b.substr(0, 2) == "\x1F\x8B")
    return "a gzip-compressed file, not a marker file; decompress it and open the file inside";
  if (b.substr(0, 8) == "\xD0\xCF\x11\xE0\xA1\xB1\x1A\xE1")
    return "an old-style Office document (e.g. .xls), not a marker file; save a spreadsheet as "
           "CSV";
  if (b.substr(0, 6) == "MATLAB")
    return "a MATLAB .mat file, not a marker file; export the trial from MATLAB as TRC, C3D or "
           "CSV (e.g. writematrix) and open that";
  if (b.substr(0, 4) == "PK\x03\x04")
    return "a ZIP archive (or an Office document), not a marker file; unzip it, or save a "
           "spreadsheet as CSV";
  return "";
}

// Text files that are not marker files, by their first bytes or, for
// OpenSim's .mot/.sto, their header keys; "" if none. (Read as CSV, an
// OpenSim "Coordinates" title looked like a Vicon section without
// trajectories, and an SVG or JSON file like a CSV without a header.)
std::string text_kind(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r' ||
                             text[i] == '\n' || text[i] == '\f' || text[i] == '\v'))
    ++i;
  const std::string start = lower_prefix(text.substr(i), 2048);
  if (start[0] == '<') {
    if (start.find("<svg") != std::string::npos) return "an SVG image, not a marker file";
    if (start.rfind("<!doctype html", 0) == 0 || start.find("<html") != std::string::npos)
      return "an HTML page, not a marker file (a web page saved instead of the file it links "
             "to?)";
    return "an XML file, not a marker file";
  }
  if (start[0] == '{' || start[0] == '[') return "a JSON file, not a marker file";
  // OpenSim's header: a title, key=value lines, then "endheader".
  const text::Lines split = text::split_lines(text.substr(0, 8192));
  for (std::size_t k = 0; k < split.lines.size() && k < 50; ++k) {
    const std::string line = lower_prefix(text::trim(split.lines[k]), 64);
    if (line == "endheader" || line.rfind("nrows=", 0) == 0 || line.rfind("ncolumns=", 0) == 0 ||
        line.rfind("indegrees=", 0) == 0)
      return "an OpenSim motion/storage file (joint angles or forces), not marker trajectories; "
             "open the TRC or C3D of the trial";
  }
  return "";
}

}  // namespace

namespace {
Result<Trial> read_any(std::string_view bytes, const ReadOptions& options);
}  // namespace

namespace {

// Frame numbers that do not step as the file's rows usually do (rows left
// out of the export, repeated, or out of order): every fill takes the rows
// as evenly spaced frames, so one across such a break does not know the
// frames between. Said once, with the first break.
GAPLESS_COLD void say_frame_breaks(Trial& t, double usual, std::size_t first,
                                   std::size_t breaks) {
  const std::vector<double>& fn = t.frame_numbers;
  t.warnings.push_back(
      (usual > 0 ? "frame numbers break their step of " +
                       text::format_shortest(std::round(usual * 1e9) / 1e9)
                 : std::string("frame numbers do not increase")) +
      ": frame " + text::format_shortest(fn[first]) + " follows " +
      text::format_shortest(fn[first - 1]) +
      (breaks > 2 ? " (and " + std::to_string(breaks - 1) + " more breaks)"
       : breaks == 2 ? std::string(" (and 1 more break)")
                     : std::string()) +
      "; the rows are taken as evenly spaced frames, so a fill across a break does not know "
      "what happened between");
}

// The usual step is the majority vote over the steps (Boyer-Moore: one pass,
// no copy of a 120 000-frame column); with no majority any break is one.
void warn_frame_breaks(Trial& t) {
  const std::vector<double>& fn = t.frame_numbers;
  if (fn.size() < 3) return;
  // Steps equal to a part in 10^9 (frame numbers of 0.1 steps do not add up
  // exactly).
  auto same = [](double a, double b) {
    return std::fabs(a - b) <= 1e-9 * std::max(1.0, std::fabs(b));
  };
  double usual = 0;
  std::size_t votes = 0;
  for (std::size_t i = 1; i < fn.size(); ++i) {
    const double step = fn[i] - fn[i - 1];
    if (votes == 0) usual = step, votes = 1;
    else votes += same(step, usual) ? 1 : std::size_t(-1);
  }
  std::size_t breaks = 0, first = 0;
  for (std::size_t i = 1; i < fn.size(); ++i)
    if (!(same(fn[i] - fn[i - 1], usual) && usual > 0) && !breaks++) first = i;
  if (breaks) say_frame_breaks(t, usual, first, breaks);
}

GAPLESS_COLD void say_unknown_units(Trial& t) {
  t.warnings.push_back("units '" + text::quote(t.units) +
                       "' not recognised (mm, cm, m, in): read as mm, so expected errors "
                       "and --max-expected-error count its units as millimetres");
}

}  // namespace

// Every format: a unit mm_per_unit does not know is read as mm, which the
// expected errors, the ceiling and the body checks then assume: said once.
// And frame numbers that break their step (warn_frame_breaks).
Result<Trial> read_trial(std::string_view bytes, const ReadOptions& options) {
  Result<Trial> r = read_any(bytes, options);
  if (!r) return r;
  if (!known_units(r->units)) say_unknown_units(*r);
  warn_frame_breaks(*r);
  return r;
}

namespace {

Result<Trial> read_any(std::string_view bytes, const ReadOptions& options) {
  const std::string empty = reader::empty_message(bytes);
  if (!empty.empty()) return make_error(empty);
  if (looks_utf16(bytes))
    return make_error(
        "byte 1: the file is UTF-16 text; save it as UTF-8 (e.g. in Notepad: Save As, Encoding "
        "UTF-8) and open that");
  // Before the C3D test: a PNG's second byte is 0x50 too.
  const std::string binary = binary_kind(bytes);
  if (!binary.empty()) return make_error("byte 1: " + binary);
  // A C3D file starts with the parameter-section pointer (a small block
  // number, not a printable character) and 0x50, the C3D key, at byte 2.
  const unsigned char b0 = static_cast<unsigned char>(bytes[0]);
  if (bytes.size() >= 2 && static_cast<unsigned char>(bytes[1]) == 0x50 &&
      (b0 < 0x20 || b0 > 0x7E) && b0 != '\t' && b0 != '\n' && b0 != '\r' && b0 != 0xEF)
    return read_c3d(bytes);
  std::string_view text = bytes;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  std::size_t offset = 0;
  if (looks_binary(bytes, &offset)) {
    char hex[8];
    // A C3D header whose key byte is damaged: byte 1 points at a block that
    // starts like a C3D parameter section (its own 0x50 key, a processor
    // type 84-86 at its byte 4).
    const std::size_t section = (std::size_t{b0} - 1) * 512;
    if (b0 >= 2 && section + 4 <= bytes.size() &&
        static_cast<unsigned char>(bytes[section + 1]) == 0x50 &&
        static_cast<unsigned char>(bytes[section + 3]) >= 84 &&
        static_cast<unsigned char>(bytes[section + 3]) <= 86) {
      // Its key intact, it is a C3D whose parameters start at block 9, 10
      // or 13 (a tab, LF or CR in byte 1, which the test above leaves to text).
      if (static_cast<unsigned char>(bytes[1]) == 0x50) return read_c3d(bytes);
      std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned char>(bytes[1]));
      return make_error("byte 2: " + std::string(hex) +
                        ", not the C3D key 0x50, though block " + std::to_string(b0) +
                        " starts like a C3D parameter section: the C3D header is damaged");
    }
    std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned char>(bytes[offset]));
    return make_error("not a text file: byte " + std::to_string(offset + 1) + " is " + hex +
                      " (expected a TRC, C3D, CSV or TSV file)");
  }
  if (text.substr(0, 12) == "PathFileType") return read_trc(bytes, options);
  // QTM 2.0.0+ puts FILE_VERSION before NO_OF_FRAMES.
  if (text.substr(0, 13) == "NO_OF_FRAMES\t" || text.substr(0, 13) == "FILE_VERSION\t")
    return read_qualisys(bytes);
  if (text.substr(0, 15) == "Format Version,") return read_motive(bytes);
  const std::string kind = text_kind(text);
  if (!kind.empty()) return make_error("byte 1: " + kind);
  return read_csv(bytes);
}

}  // namespace

Result<std::string> write_trial(const Trial& trial) {
  return write_trial_as(trial, trial.source.format);
}

Result<std::string> write_trial_as(const Trial& trial, Format format) {
  switch (format) {
    case Format::Trc:
      return write_trc(trial);
    case Format::Csv:
      return write_csv(trial);
    case Format::C3d:
      return write_c3d(trial);
    case Format::Qualisys:
      return write_qualisys(trial);
    case Format::Motive:
      return write_motive(trial);
  }
  return make_error("unknown format");
}

const char* format_name(Format format) {
  switch (format) {
    case Format::Trc:
      return "TRC";
    case Format::Csv:
      return "CSV";
    case Format::C3d:
      return "C3D";
    case Format::Qualisys:
      return "Qualisys TSV";
    case Format::Motive:
      return "Motive CSV";
  }
  return "?";
}

const char* format_extension(Format format) {
  switch (format) {
    case Format::Trc:
      return "trc";
    case Format::Csv:
      return "csv";
    case Format::C3d:
      return "c3d";
    case Format::Qualisys:
      return "tsv";
    case Format::Motive:
      return "csv";
  }
  return "txt";
}

}  // namespace gapless
