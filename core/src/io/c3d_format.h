// C3D building blocks shared by the reader and writer, written from the C3D
// User Guide (c3d.org): the processor's byte order and float format, the
// parameter section's group/parameter records, and one 3D point sample.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "gapless/result.h"
#include "gapless/trial.h"

namespace gapless::c3d {

constexpr std::size_t kBlock = 512;

// Byte 4 of the parameter section. Intel and DEC are little-endian integers;
// DEC stores floats in VAX F format; SGI/MIPS is big-endian IEEE.
enum class Processor : int { Intel = 84, Dec = 85, Mips = 86 };

// Reads and writes the numbers of one processor type. Callers check bounds.
class Codec {
 public:
  explicit Codec(Processor processor) : processor_(processor) {}
  Processor processor() const { return processor_; }
  std::uint16_t u16(const char* p) const;
  std::int16_t i16(const char* p) const { return static_cast<std::int16_t>(u16(p)); }
  float f32(const char* p) const;
  void put_u16(char* p, std::uint16_t v) const;
  void put_i16(char* p, std::int16_t v) const { put_u16(p, static_cast<std::uint16_t>(v)); }
  // False when `v` has no representation (VAX F has no inf/NaN and a
  // narrower range than IEEE single); nothing is written then.
  bool put_f32(char* p, float v) const;

 private:
  Processor processor_;
};

// VAX F floating point as stored in a file: two little-endian 16-bit words,
// the one with sign and exponent first. Value = (1.m) * 2^(e - 129), so a
// VAX number is 4x the IEEE number with the same bits; e = 0 means zero.
float vax_to_float(const char* p);
bool float_to_vax(float v, char* p);

// One group or parameter record, located in the file.
struct Parameter {
  std::string group;  // upper case; "" when no group record has its id
  std::string name;   // upper case
  int type = 0;       // -1 char, 1 byte, 2 int16, 4 float
  std::vector<int> dims;
  std::size_t offset = 0;       // of the record's first byte
  std::size_t data_offset = 0;  // of the first data element
  std::uint64_t count() const;  // product of dims (1 for a scalar); 64-bit for wasm32
};

// Where one record (group or parameter) of the chain sits; the chain is in
// file order, since links only point forward. A record's bytes run up to the
// next record's offset (or, for the last, to its own content's end).
struct Record {
  std::size_t offset = 0;  // of the record's first byte (its name length)
  std::size_t link = 0;    // of its "offset to next record" word
  int id = 0;              // < 0 a group, > 0 a parameter of group |id|
  std::string name;        // upper case
};

struct Parameters {
  std::vector<Parameter> list;
  std::vector<Record> records;  // every group and parameter record, in order
  // What was read but looks wrong (a record pointing past the section's end,
  // so the list ends there): for the reader's warnings.
  std::vector<std::string> warnings;
  const Parameter* find(std::string_view group, std::string_view name) const;
};

// Parses the parameter section that starts at byte `start` (its 4-byte
// header included) and ends at `end`. Every record is bounds-checked; errors
// read "parameter section, byte N: ...".
Result<Parameters> parse_parameters(std::string_view bytes, std::size_t start, std::size_t end,
                                    const Codec& codec);

// Builds parameter records in one processor's format. Each record's link word
// counts the bytes from itself to the next record; the last record's is 0.
// Descriptions are at most 127 characters (longer ones are cut).
class ParameterWriter {
 public:
  explicit ParameterWriter(const Codec& codec) : codec_(codec) {}

  void group(int id, const std::string& name, const std::string& description = "");
  // `data` holds count x element-size bytes already in the file's order.
  // Returns where the data sits, counted from the first record's first byte.
  std::size_t parameter(int group_id, const std::string& name, int type,
                        const std::vector<int>& dims, const std::string& data,
                        const std::string& description = "");
  std::size_t int16(int group_id, const std::string& name, std::uint16_t v,
                    const std::string& description = "");
  // A 32-bit value as two unsigned words, least significant first (TRIAL:ACTUAL_START_FIELD).
  void int16_pair(int group_id, const std::string& name, std::uint64_t v);
  void real(int group_id, const std::string& name, float v);
  // A string list, continued in NAME2, NAME3, ... past what one record holds.
  void strings(int group_id, const std::string& name, const std::vector<std::string>& values,
               const std::string& description = "");
  // The records so far, and where the last one's link word sits in them
  // (npos when there is none): a caller may point it at records of its own.
  const std::string& records() const { return out_; }
  std::size_t last_link() const { return last_link_; }
  // The section: its 4-byte header, the records, NUL padding to whole
  // blocks. The header's block count is set when it fits its byte (<= 255).
  std::string finish(std::size_t* blocks);

 private:
  void begin(const std::string& name, int id);
  void describe(const std::string& description);

  Codec codec_;
  std::string out_;
  std::size_t last_link_ = std::string::npos;
};

// Element `i` of a numeric parameter as a double (int16 read unsigned when
// `unsigned_int`, as the guide says counts and pointers are).
double number(std::string_view bytes, const Parameter& p, std::size_t i, const Codec& codec,
              bool unsigned_int = false);

// A character parameter as strings of dims[0] characters each, trailing
// spaces and NULs removed (files pad with either).
std::vector<std::string> strings(std::string_view bytes, const Parameter& p);

// Where the 3D samples sit: point p of frame f starts at
// data_offset + f * frame_bytes + p * point_bytes().
// The fields are those a Trial keeps in its SourceInfo (C3dLayout).
struct Layout : C3dLayout {
  Codec codec{Processor::Intel};
  Layout() = default;
  explicit Layout(const C3dLayout& l)
      : C3dLayout(l), codec(static_cast<Processor>(l.processor)) {}
  std::size_t point_bytes() const { return floats ? 16 : 8; }
  std::size_t offset(std::size_t frame, std::size_t point) const {
    return data_offset + frame * frame_bytes + point * point_bytes();
  }
};

// Decodes one sample into xyz (file units). False when it is missing: a
// negative residual word, all three coordinates exactly 0 (many exporters
// write gaps that way, residual or not), or a non-finite float.
bool decode_point(const char* p, const Layout& layout, double xyz[3]);

// Encodes a filled sample with residual word 0 (camera mask 0, residual 0:
// the guide's mark for "valid, but interpolated, not measured"). Empty on
// success, else why it cannot be stored (int16 or VAX range).
std::string encode_point(char* p, const Layout& layout, const double xyz[3]);

// Encodes a missing sample: coordinates 0, residual word -1.
void encode_missing(char* p, const Layout& layout);

}  // namespace gapless::c3d
