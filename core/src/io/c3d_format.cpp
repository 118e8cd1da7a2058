#include "c3d_format.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "text_util.h"

namespace gapless::c3d {

namespace {

std::uint16_t le16(const char* p) {
  return static_cast<std::uint16_t>(static_cast<unsigned char>(p[0]) |
                                    (static_cast<unsigned char>(p[1]) << 8));
}

void put_le16(char* p, std::uint16_t v) {
  p[0] = static_cast<char>(v & 0xFF);
  p[1] = static_cast<char>(v >> 8);
}

float ieee_from_bits(std::uint32_t bits) {
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

std::uint32_t bits_of(float f) {
  std::uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  return bits;
}

std::string upper(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  return out;
}

std::string at(std::size_t offset) {
  return "parameter section, byte " + std::to_string(offset + 1) + ": ";
}

}  // namespace

std::uint16_t Codec::u16(const char* p) const {
  if (processor_ != Processor::Mips) return le16(p);
  return static_cast<std::uint16_t>((static_cast<unsigned char>(p[0]) << 8) |
                                    static_cast<unsigned char>(p[1]));
}

void Codec::put_u16(char* p, std::uint16_t v) const {
  if (processor_ != Processor::Mips) return put_le16(p, v);
  p[0] = static_cast<char>(v >> 8);
  p[1] = static_cast<char>(v & 0xFF);
}

float Codec::f32(const char* p) const {
  if (processor_ == Processor::Dec) return vax_to_float(p);
  std::uint32_t bits = 0;
  for (int i = 0; i < 4; ++i) {
    const int byte = processor_ == Processor::Mips ? i : 3 - i;  // most significant first
    bits = (bits << 8) | static_cast<unsigned char>(p[byte]);
  }
  return ieee_from_bits(bits);
}

bool Codec::put_f32(char* p, float v) const {
  if (processor_ == Processor::Dec) return float_to_vax(v, p);
  const std::uint32_t bits = bits_of(v);
  for (int i = 0; i < 4; ++i) {
    const int byte = processor_ == Processor::Mips ? 3 - i : i;
    p[byte] = static_cast<char>((bits >> (8 * i)) & 0xFF);
  }
  return true;
}

float vax_to_float(const char* p) {
  const std::uint32_t v = (static_cast<std::uint32_t>(le16(p)) << 16) | le16(p + 2);
  const bool negative = (v >> 31) != 0;
  const int exponent = static_cast<int>((v >> 23) & 0xFF);
  const std::uint32_t mantissa = v & 0x7FFFFF;
  // Exponent 0 is zero; with the sign bit set it is the VAX "reserved
  // operand", which no real value maps to: NaN, read as missing.
  if (exponent == 0) return negative ? std::nanf("") : 0.0f;
  // Computed in double so the smallest VAX values round once into IEEE
  // subnormals instead of being flushed.
  const double magnitude = std::ldexp(1.0 + mantissa / 8388608.0, exponent - 129);
  return static_cast<float>(negative ? -magnitude : magnitude);
}

bool float_to_vax(float v, char* p) {
  if (!std::isfinite(v)) return false;
  std::uint32_t bits = 0;
  if (v != 0.0f) {
    int k = 0;
    const double fraction = std::frexp(static_cast<double>(std::fabs(v)), &k);  // [0.5, 1)
    const int exponent = k + 128;  // VAX value = 0.1m (binary) * 2^(e - 128)
    if (exponent > 255) return false;
    if (exponent >= 1) {
      const auto mantissa = static_cast<std::uint32_t>((fraction * 2.0 - 1.0) * 8388608.0);
      bits = (v < 0 ? 0x80000000u : 0u) | (static_cast<std::uint32_t>(exponent) << 23) | mantissa;
    }  // else below VAX's smallest (2^-128): stored as 0
  }
  put_le16(p, static_cast<std::uint16_t>(bits >> 16));
  put_le16(p + 2, static_cast<std::uint16_t>(bits & 0xFFFF));
  return true;
}

std::uint64_t Parameter::count() const {
  std::uint64_t n = 1;  // at most 255^7, which fits
  for (int d : dims) n *= static_cast<std::uint64_t>(d);
  return n;
}

const Parameter* Parameters::find(std::string_view group, std::string_view name) const {
  for (const Parameter& p : list)
    if (p.group == group && p.name == name) return &p;
  return nullptr;
}

namespace {
// The message of a record whose link points into its own link word or data.
GAPLESS_COLD std::string into_own_record(std::size_t link, const std::string& label, int next,
                                         std::size_t pos, std::size_t own_end) {
  return at(link) + label + " points into its own record for the next one (offset " +
         std::to_string(next) + ", to byte " + std::to_string(pos + 1) + "; the record ends at byte " +
         std::to_string(own_end) + ")";
}

GAPLESS_COLD void past_the_end(Parameters* out, std::size_t link, const std::string& label,
                               int next, std::size_t pos) {
  out->warnings.push_back(at(link) + label + " points past the section's end (offset " +
                          std::to_string(next) + ", to byte " + std::to_string(pos + 1) +
                          "); any parameters after it are not read");
}
}  // namespace

Result<Parameters> parse_parameters(std::string_view bytes, std::size_t start, std::size_t end,
                                    const Codec& codec) {
  std::string group_names[129];  // by |id|; a signed byte reaches 128
  std::vector<int> group_ids;    // one per parameter in `list`
  Parameters out;
  const char* b = bytes.data();
  std::size_t pos = start + 4;
  while (pos + 2 <= end) {
    const int name_length = static_cast<signed char>(b[pos]);
    const int id = static_cast<signed char>(b[pos + 1]);
    // A zero length or id ends the list (the section is padded with NULs).
    if (name_length == 0 || id == 0) break;
    const std::size_t n = static_cast<std::size_t>(name_length < 0 ? -name_length : name_length);
    const std::size_t link = pos + 2 + n;  // the "offset to next record" word
    if (link + 2 > end)
      return make_error(at(pos) + "a record's name of " + std::to_string(n) +
                        " characters runs past the end of the section (byte " +
                        std::to_string(end) + ")");
    const std::string name = upper(bytes.substr(pos + 2, n));
    std::size_t data_end = 0;  // a parameter's: where its data ends
    const int id_abs = id < 0 ? -id : id;
    out.records.push_back({pos, link, id, name});
    // Names are quoted escaped and short: in a corrupt section they are
    // whatever bytes happen to sit there.
    const std::string label =
        id < 0 ? "group '" + text::quote(name) + "'"
               : "parameter '" + text::quote(group_names[id_abs]) + ":" + text::quote(name) + "'";
    if (id < 0) {
      group_names[id_abs] = name;
    } else {
      if (link + 4 > end) return make_error(at(link) + label + " ends at the section's end");
      Parameter p;
      p.name = name;
      p.offset = pos;
      p.type = static_cast<signed char>(b[link + 2]);
      if (p.type != -1 && p.type != 1 && p.type != 2 && p.type != 4)
        return make_error(at(link + 2) + label + " has data type " + std::to_string(p.type) +
                          " (expected -1 char, 1 byte, 2 int16 or 4 float)");
      const std::size_t num_dims = static_cast<unsigned char>(b[link + 3]);
      if (num_dims > 7)
        return make_error(at(link + 3) + label + " has " + std::to_string(num_dims) +
                          " dimensions (at most 7)");
      p.data_offset = link + 4 + num_dims;
      if (p.data_offset > end)
        return make_error(at(link + 4) + label + " dimensions run past the section's end");
      for (std::size_t d = 0; d < num_dims; ++d)
        p.dims.push_back(static_cast<unsigned char>(b[link + 4 + d]));
      const std::uint64_t size = p.count() * static_cast<std::uint64_t>(p.type < 0 ? 1 : p.type);
      if (size > end - p.data_offset) {
        std::string dims;
        for (int d : p.dims) dims += (dims.empty() ? "" : " x ") + std::to_string(d);
        return make_error(at(p.data_offset) + label + " dimensions (" + dims + ") exceed the " +
                          "block: its data would end at byte " +
                          std::to_string(p.data_offset + size) + ", the section at byte " +
                          std::to_string(end));
      }
      data_end = p.data_offset + static_cast<std::size_t>(size);
      out.list.push_back(std::move(p));
      group_ids.push_back(id_abs);
    }
    const int next = codec.i16(b + link);
    if (next == 0) break;  // the last record
    if (next < 0)
      return make_error(at(link) + label + " points backwards to the next record (offset " +
                        std::to_string(next) + ")");
    pos = link + static_cast<std::size_t>(next);
    // The next record inside this one's own link word or data: the records
    // after it would be read from the wrong bytes (and dropped unsaid).
    if (pos < std::max(link + 2, data_end))
      return make_error(into_own_record(link, label, next, pos, std::max(link + 2, data_end)));
    if (pos + 2 > end && pos != end) past_the_end(&out, link, label, next, pos);
  }
  // Groups may follow their parameters, so names are resolved at the end.
  for (std::size_t i = 0; i < out.list.size(); ++i) out.list[i].group = group_names[group_ids[i]];
  return out;
}

double number(std::string_view bytes, const Parameter& p, std::size_t i, const Codec& codec,
              bool unsigned_int) {
  const char* d = bytes.data() + p.data_offset;
  switch (p.type) {
    case 1:
      return static_cast<unsigned char>(d[i]);
    case 2:
      return unsigned_int ? codec.u16(d + 2 * i) : codec.i16(d + 2 * i);
    case 4:
      return codec.f32(d + 4 * i);
    default:
      return std::nan("");
  }
}

std::vector<std::string> strings(std::string_view bytes, const Parameter& p) {
  std::vector<std::string> out;
  if (p.type != -1) return out;
  const std::size_t length = p.dims.empty() ? 1 : static_cast<std::size_t>(p.dims[0]);
  if (length == 0) return out;
  const auto n = static_cast<std::size_t>(p.count() / length);  // checked against the section
  for (std::size_t i = 0; i < n; ++i) {
    std::string_view s = bytes.substr(p.data_offset + i * length, length);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.remove_suffix(1);
    while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
    out.emplace_back(s);
  }
  return out;
}

bool decode_point(const char* p, const Layout& layout, double xyz[3]) {
  const Codec& c = layout.codec;
  if (layout.floats) {
    if (c.f32(p + 12) < 0) return false;
    for (int a = 0; a < 3; ++a) xyz[a] = c.f32(p + 4 * a);
    if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2])) return false;
  } else {
    if (c.i16(p + 6) < 0) return false;
    for (int a = 0; a < 3; ++a) xyz[a] = c.i16(p + 2 * a) * layout.scale;
  }
  return !(xyz[0] == 0 && xyz[1] == 0 && xyz[2] == 0);
}

namespace {
bool fits_int16(double value, double scale) {
  return std::fabs(std::round(value / scale)) <= 32767;  // false for NaN
}
}  // namespace

std::string encode_point(char* p, const Layout& layout, const double xyz[3]) {
  const Codec& c = layout.codec;
  if (layout.floats) {
    char tmp[16];
    for (int a = 0; a < 3; ++a)
      if (!c.put_f32(tmp + 4 * a, static_cast<float>(xyz[a])))
        return "value " + std::to_string(xyz[a]) + " cannot be stored as a " +
               (c.processor() == Processor::Dec ? "VAX" : "32-bit") + " float";
    c.put_f32(tmp + 12, 0.0f);
    std::memcpy(p, tmp, sizeof tmp);
    return "";
  }
  std::int16_t q[3];
  for (int a = 0; a < 3; ++a) {
    if (!fits_int16(xyz[a], layout.scale))
      return "value " + std::to_string(xyz[a]) + " is outside this int16 file's range (+/-" +
             std::to_string(32767 * layout.scale) + " at POINT:SCALE " +
             std::to_string(layout.scale) + ")";
    q[a] = static_cast<std::int16_t>(std::round(xyz[a] / layout.scale));
  }
  for (int a = 0; a < 3; ++a) c.put_i16(p + 2 * a, q[a]);
  c.put_i16(p + 6, 0);
  return "";
}

void encode_missing(char* p, const Layout& layout) {
  const Codec& c = layout.codec;
  if (layout.floats) {
    for (int a = 0; a < 3; ++a) c.put_f32(p + 4 * a, 0.0f);
    c.put_f32(p + 12, -1.0f);
  } else {
    for (int a = 0; a < 3; ++a) c.put_i16(p + 2 * a, 0);
    c.put_i16(p + 6, -1);
  }
}

void ParameterWriter::group(int id, const std::string& name, const std::string& description) {
  begin(name, -id);
  describe(description);
}

std::size_t ParameterWriter::parameter(int group_id, const std::string& name, int type,
                                       const std::vector<int>& dims, const std::string& data,
                                       const std::string& description) {
  begin(name, group_id);
  out_ += static_cast<char>(type);
  out_ += static_cast<char>(dims.size());
  for (int d : dims) out_ += static_cast<char>(d);
  const std::size_t at = out_.size();
  out_ += data;
  describe(description);
  return at;
}

std::size_t ParameterWriter::int16(int group_id, const std::string& name, std::uint16_t v,
                                   const std::string& description) {
  std::string data(2, '\0');
  codec_.put_u16(&data[0], v);
  return parameter(group_id, name, 2, {}, data, description);
}

void ParameterWriter::int16_pair(int group_id, const std::string& name, std::uint64_t v) {
  std::string data(4, '\0');
  codec_.put_u16(&data[0], static_cast<std::uint16_t>(v & 0xFFFF));
  codec_.put_u16(&data[2], static_cast<std::uint16_t>(v >> 16));
  parameter(group_id, name, 2, {2}, data);
}

void ParameterWriter::real(int group_id, const std::string& name, float v) {
  std::string data(4, '\0');
  codec_.put_f32(&data[0], v);
  parameter(group_id, name, 4, {}, data);
}

void ParameterWriter::strings(int group_id, const std::string& name,
                              const std::vector<std::string>& values,
                              const std::string& description) {
  std::size_t width = 1;
  for (const std::string& v : values) width = std::max(width, v.size());
  const std::size_t per_record =
      std::max<std::size_t>(1, std::min<std::size_t>(255, 30000 / width));
  for (std::size_t first = 0, k = 1; first < values.size() || k == 1; first += per_record, ++k) {
    const std::size_t n = std::min(per_record, values.size() - first);
    std::string data;
    for (std::size_t i = 0; i < n; ++i) {
      data += values[first + i];
      data.append(width - values[first + i].size(), ' ');
    }
    parameter(group_id, k == 1 ? name : name + std::to_string(k), -1,
              {static_cast<int>(width), static_cast<int>(n)}, data, description);
  }
}

std::string ParameterWriter::finish(std::size_t* blocks) {
  if (last_link_ != std::string::npos) codec_.put_u16(&out_[last_link_], 0);
  std::string section = std::string("\x01\x50\x00", 3) + static_cast<char>(codec_.processor());
  section += out_;
  *blocks = (section.size() + kBlock - 1) / kBlock;
  section.resize(*blocks * kBlock, '\0');
  if (*blocks <= 255) section[2] = static_cast<char>(*blocks);
  return section;
}

void ParameterWriter::begin(const std::string& name, int id) {
  if (last_link_ != std::string::npos)
    codec_.put_u16(&out_[last_link_], static_cast<std::uint16_t>(out_.size() - last_link_));
  out_ += static_cast<char>(name.size());
  out_ += static_cast<char>(id);
  out_ += name;
  last_link_ = out_.size();
  out_ += std::string(2, '\0');
}

void ParameterWriter::describe(const std::string& description) {
  const std::size_t n = std::min<std::size_t>(description.size(), 127);
  out_ += static_cast<char>(n);
  out_.append(description, 0, n);
}

}  // namespace gapless::c3d
