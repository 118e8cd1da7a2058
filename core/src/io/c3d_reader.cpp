// C3D reader, from the C3D User Guide (c3d.org). The parameters are the
// truth and the header the fallback (real files leave POINT:DATA_START 0 or
// POINT:FRAMES one too high); every count is checked against the file's size
// before anything is allocated. Only marker points become the trial's
// markers: computed model outputs stay in the file, untouched. A sample is
// missing when its residual word is negative, when a float coordinate is
// not finite (kineticstoolkit writes NaN with residual 0: racing_full.c3d),
// or when X, Y and Z are all exactly 0: some exporters write gaps as zeros
// with a valid residual, and a measured marker never sits exactly on the
// origin. (None of the recordings in ../shared/data needs that last rule.)
// A GAPLESS group (c3d_filled.h: the samples an earlier fill wrote) is not
// needed to read the file; a note says what it lists.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>

#include "c3d_filled.h"
#include "c3d_format.h"
#include "format_number.h"
#include "gapless/io.h"
#include "reader_util.h"

namespace gapless {

namespace {

using c3d::Parameter;
using c3d::Parameters;

std::string header_at(std::size_t offset) {
  return "header, byte " + std::to_string(offset + 1) + ": ";
}

std::string param_at(const Parameter& p) {
  return "parameter section, byte " + std::to_string(p.data_offset + 1) + ": ";
}

// A numeric parameter's first element, if the parameter exists and has one.
const Parameter* numeric(const Parameters& params, const char* group, const char* name) {
  const Parameter* p = params.find(group, name);
  return p && p->type != -1 && p->count() >= 1 ? p : nullptr;
}

// LABELS, LABELS2, LABELS3, ...: long lists continue in numbered parameters
// because one dimension holds at most 255 entries.
std::vector<std::string> string_series(const Parameters& params, std::string_view bytes,
                                       const std::string& name) {
  std::vector<std::string> out;
  for (int k = 1;; ++k) {
    const Parameter* p = params.find("POINT", k == 1 ? name : name + std::to_string(k));
    if (!p) break;
    std::vector<std::string> part = c3d::strings(bytes, *p);
    out.insert(out.end(), part.begin(), part.end());
  }
  return out;
}

std::string after_prefix(const std::string& label) {
  const std::size_t colon = label.rfind(':');
  return colon == std::string::npos ? label : label.substr(colon + 1);
}

// Points that are computed outputs, not markers: those listed under
// POINT:ANGLES, FORCES, MOMENTS, POWERS, SCALARS, REACTIONS and any other
// list that POINT:TYPE_GROUPS names. When a model has run (some list is not
// empty), also Plug-in-Gait's virtual points, which Vicon writes into POINT
// without listing them: each segment's origin and three axis points
// (PELO/PELA/PELL/PELP, ...) and the centre of mass.
std::vector<bool> computed_points(const Parameters& params, std::string_view bytes,
                                  const std::vector<std::string>& labels) {
  std::vector<std::string> lists = {"ANGLES", "FORCES",  "MOMENTS",
                                    "POWERS", "SCALARS", "REACTIONS"};
  if (const Parameter* p = params.find("POINT", "TYPE_GROUPS"))
    for (const std::string& s : c3d::strings(bytes, *p))
      if (!s.empty() && std::find(lists.begin(), lists.end(), s) == lists.end()) {
        const Parameter* named = params.find("POINT", s);
        if (named && named->type == -1 && s != "LABELS" && s != "DESCRIPTIONS" && s != "UNITS")
          lists.push_back(s);
      }
  std::set<std::string> computed;
  for (const std::string& list : lists)
    for (std::string& label : string_series(params, bytes, list))
      if (!label.empty()) computed.insert(std::move(label));
  const bool model_ran = !computed.empty();
  static const char* const kSegments[] = {"HED", "TRX", "PEL", "LCL", "RCL", "LHU", "RHU",
                                          "LRA", "RRA", "LHN", "RHN", "LFE", "RFE", "LTI",
                                          "RTI", "LFO", "RFO", "LTO", "RTO"};
  // A segment's axis points count only as its full set (origin, anterior,
  // lateral, proximal: RFOO, RFOA, RFOL, RFOP): RFOO alone may well be a real
  // forefoot marker.
  auto segment_point = [&](const std::string& name) {  // without the subject prefix
    if (name.size() != 4 || std::string("OALP").find(name[3]) == std::string::npos) return false;
    for (const char* segment : kSegments)
      if (name.compare(0, 3, segment) == 0) return true;
    return false;
  };
  std::set<std::string> labelled(labels.begin(), labels.end());
  auto full_set = [&](const std::string& label) {
    const std::string stem = label.substr(0, label.size() - 1);
    for (char axis : std::string("OALP"))
      if (!labelled.count(stem + axis)) return false;
    return true;
  };
  std::vector<bool> out(labels.size(), false);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (computed.count(labels[i])) out[i] = true;
    if (!model_ran) continue;
    const std::string name = after_prefix(labels[i]);
    if (name == "CentreOfMass" || name == "CentreOfMassFloor") out[i] = true;
    if (segment_point(name) && full_set(labels[i])) out[i] = true;
  }
  return out;
}

// TRIAL:ACTUAL_START_FIELD / ACTUAL_END_FIELD: two unsigned 16-bit words,
// least significant first, forming one 32-bit frame number (the guide's
// "* 65535" is taken as the 65536 that "form a 32-bit value" means).
bool trial_field(const Parameters& params, std::string_view bytes, const c3d::Codec& codec,
                 const char* name, std::uint64_t* out) {
  const Parameter* p = params.find("TRIAL", name);
  if (!p || p->type != 2 || p->count() < 2) return false;
  *out = static_cast<std::uint64_t>(c3d::number(bytes, *p, 0, codec, true)) +
         65536u * static_cast<std::uint64_t>(c3d::number(bytes, *p, 1, codec, true));
  return true;
}

}  // namespace

Result<Trial> read_c3d(std::string_view bytes) {
  if (bytes.size() < c3d::kBlock)
    return make_error(header_at(0) + "the file is " + std::to_string(bytes.size()) +
                      " bytes, shorter than the 512-byte C3D header (truncated?)");
  if (static_cast<unsigned char>(bytes[1]) != 0x50)
    return make_error(header_at(1) + "not a C3D file (byte 2 is not the 0x50 key)");
  const std::size_t param_block = static_cast<unsigned char>(bytes[0]);
  if (param_block < 2)
    return make_error(header_at(0) + "the parameter section pointer is block " +
                      std::to_string(param_block) + " (it must follow the header, block 1)");
  const std::size_t start = (param_block - 1) * c3d::kBlock;
  if (start + 4 > bytes.size())
    return make_error(header_at(0) + "the parameter section (block " + std::to_string(param_block) +
                      ", byte " + std::to_string(start + 1) +
                      ") starts past the end of the file (" + std::to_string(bytes.size()) +
                      " bytes)");
  const int processor = static_cast<unsigned char>(bytes[start + 3]);
  if (processor < 84 || processor > 86)
    return make_error("parameter section, byte " + std::to_string(start + 4) +
                      ": unknown processor type " + std::to_string(processor) +
                      " (expected 84 Intel, 85 DEC or 86 SGI/MIPS)");
  const std::size_t blocks = static_cast<unsigned char>(bytes[start + 2]);
  const std::size_t end = start + blocks * c3d::kBlock;
  if (blocks == 0 || end > bytes.size())
    return make_error("parameter section, byte " + std::to_string(start + 3) + ": " +
                      std::to_string(blocks) + " blocks from byte " + std::to_string(start + 1) +
                      (blocks == 0 ? " leave no room for parameters"
                                   : " run past the end of the file (" +
                                         std::to_string(bytes.size()) + " bytes)"));
  const c3d::Codec codec(static_cast<c3d::Processor>(processor));
  // Real files undercount the section (btk/Dance.c3d says 3 blocks and fills
  // 6), so records may run on up to the header's data start.
  const std::size_t header_data =
      (std::max<std::size_t>(codec.u16(bytes.data() + 16), 1) - 1) * c3d::kBlock;
  const std::size_t limit = std::max(end, std::min(header_data, bytes.size()));
  Result<Parameters> parsed = c3d::parse_parameters(bytes, start, limit, codec);
  if (!parsed) return Error{parsed.error()};
  const Parameters& params = *parsed;
  Trial trial;
  std::vector<std::string>& warnings = trial.warnings;
  warnings = params.warnings;
  auto value = [&](const Parameter* p) { return c3d::number(bytes, *p, 0, codec, true); };
  if (const c3d::FilledGroup filled = c3d::read_filled_group(bytes, params, codec); filled.present)
    warnings.push_back(
        filled.readable
            ? "filled before by Gapless " + (filled.version.empty() ? "?" : filled.version) + ": " +
                  std::to_string(filled.ranges.size()) +
                  (filled.ranges.size() == 1 ? " range" : " ranges") +
                  " of samples (the GAPLESS group); they are data in a new fill, and a write "
                  "keeps them listed"
            : std::string("the GAPLESS group of filled samples cannot be read (USED, POINT, FIRST "
                          "and LAST disagree); a write replaces it"));

  // Counts, pointers and the sample format.
  double points = codec.u16(bytes.data() + 2);
  if (const Parameter* p = numeric(params, "POINT", "USED")) points = value(p);
  if (!(points >= 0 && points <= 65535))
    return make_error(param_at(*numeric(params, "POINT", "USED")) + "POINT:USED is " +
                      std::to_string(points) + " (expected 0 to 65535)");
  const std::uint64_t header_points = codec.u16(bytes.data() + 2);
  // When they disagree, which one is used is decided with the data's size.
  const bool points_disagree = points != static_cast<double>(header_points);
  double scale = codec.f32(bytes.data() + 12);
  std::string scale_source = header_at(12) + "SCALE";
  if (const Parameter* p = numeric(params, "POINT", "SCALE")) {
    scale = value(p);
    scale_source = param_at(*p) + "POINT:SCALE";
  }
  if (!std::isfinite(scale) || scale == 0)
    return make_error(scale_source + " is " + std::to_string(scale) +
                      ": neither integer (> 0) nor float (< 0) point data");
  double rate = codec.f32(bytes.data() + 20);
  if (const Parameter* p = numeric(params, "POINT", "RATE")) rate = value(p);
  if (!std::isfinite(rate) || rate <= 0) {
    warnings.push_back("POINT:RATE is " + std::to_string(rate) + "; rate unknown (0)");
    rate = 0;
  }
  std::size_t data_start = codec.u16(bytes.data() + 16);
  std::string data_start_source = header_at(16) + "DATA_START";
  std::size_t other_start = 0;  // the one of the two that was not used, when they disagree
  if (const Parameter* p = numeric(params, "POINT", "DATA_START"))
    if (value(p) >= 1 && static_cast<std::size_t>(value(p)) != data_start) {
      // Some writers leave it 0 and rely on the header. When the two
      // disagree, the header's word wins if it points past the parameter
      // section's declared blocks and into the file (as BTK and ezc3d read it).
      const std::size_t from_param = static_cast<std::size_t>(value(p));
      const bool header_ok =
          data_start >= param_block + blocks && (data_start - 1) * c3d::kBlock <= bytes.size();
      warnings.push_back(param_at(*p) + "POINT:DATA_START is block " + std::to_string(from_param) +
                         " but the header says block " + std::to_string(data_start) +
                         "; using the " + (header_ok ? "header's" : "parameter's"));
      other_start = header_ok ? from_param : data_start;
      if (!header_ok) {
        data_start = from_param;
        data_start_source = param_at(*p) + "POINT:DATA_START";
      }
    }
  if (data_start < 1 || (data_start - 1) * c3d::kBlock > bytes.size())
    return make_error(data_start_source + " is block " + std::to_string(data_start) +
                      (data_start < 1 ? ", before the first block"
                                      : ", past the end of the file (" +
                                            std::to_string(bytes.size()) + " bytes)"));
  const std::uint64_t header_first = codec.u16(bytes.data() + 6);
  const std::uint64_t header_last = codec.u16(bytes.data() + 8);
  const std::uint64_t header_frames =
      header_last >= header_first && header_last > 0 ? header_last - header_first + 1 : 0;
  double declared = static_cast<double>(header_frames);
  std::string frames_source = header_at(6) + "the frame range";
  bool frames_from_parameter = false;
  for (const char* name : {"FRAMES", "LONG_FRAMES"})
    if (const Parameter* p = numeric(params, "POINT", name))
      if (name[0] == 'F' || value(p) > declared) {
        declared = value(p);
        frames_source = param_at(*p) + "POINT:" + name;
        frames_from_parameter = true;
      }
  if (!(declared >= 0 && declared < 4294967296.0))
    return make_error(frames_source + " is " + std::to_string(declared) + " (not a frame count)");
  std::uint64_t frames = static_cast<std::uint64_t>(declared);
  std::uint64_t first_frame = header_first;
  std::uint64_t trial_start = 0, trial_end = 0;
  if (trial_field(params, bytes, codec, "ACTUAL_START_FIELD", &trial_start) &&
      trial_field(params, bytes, codec, "ACTUAL_END_FIELD", &trial_end) &&
      trial_end >= trial_start) {
    first_frame = trial_start;
    // Only needed past 65535, where the 16-bit POINT:FRAMES cannot count.
    if (trial_end - trial_start + 1 > 65535) frames = std::max(frames, trial_end - trial_start + 1);
  }
  if (header_last > 0 && header_last < header_first)
    warnings.push_back("header: its last frame (" + std::to_string(header_last) +
                       ") precedes its first (" + std::to_string(header_first) +
                       "); frames numbered from " + std::to_string(first_frame) +
                       (frames_from_parameter ? ", counted by " + frames_source
                                              : ", and no POINT:FRAMES counts them"));
  // Analog samples per 3D frame: the header's word 3, or ANALOG:USED times
  // the whole number of analog samples per point frame.
  const std::uint64_t header_analog = codec.u16(bytes.data() + 4);
  std::uint64_t analog = header_analog;
  const Parameter* analog_used = numeric(params, "ANALOG", "USED");
  const Parameter* analog_rate = numeric(params, "ANALOG", "RATE");
  // ANALOG:USED is a channel count (an int16 in the spec): anything else
  // is not used, and the header's word 3 stands.
  const double used = analog_used ? value(analog_used) : 0;
  if (analog_used && !(used >= 0 && used <= 65535 && used == std::floor(used))) {
    warnings.push_back(param_at(*analog_used) + "ANALOG:USED is " + format_shortest(used) +
                       " (not a channel count); using the header's " +
                       std::to_string(header_analog) + " analog samples per frame");
    analog_used = nullptr;
  }
  if (analog_used && used == 0) {
    analog = 0;
  } else if (analog_used && analog_rate && rate > 0) {
    const double ratio = std::round(value(analog_rate) / rate);
    if (ratio >= 1 && ratio <= 65535) analog = static_cast<std::uint64_t>(used * ratio);
  }
  c3d::Layout layout;
  layout.codec = codec;
  layout.floats = scale < 0;
  layout.scale = std::fabs(scale);
  layout.points = static_cast<std::size_t>(points);
  layout.data_offset = (data_start - 1) * c3d::kBlock;
  const std::uint64_t word_bytes = layout.floats ? 4 : 2;
  auto bytes_per_frame = [&](std::uint64_t point_count) {
    return (point_count * 4 + analog) * word_bytes;
  };
  std::uint64_t frame_bytes = bytes_per_frame(layout.points);
  std::uint64_t available = bytes.size() - layout.data_offset;
  if (other_start >= 1 && (other_start - 1) * c3d::kBlock < bytes.size() && frame_bytes > 0) {
    // The data start used leaves too few bytes for the frames, the other
    // one not: that one is where the data is.
    const std::uint64_t count = header_frames > 0 ? header_frames : frames;
    const std::uint64_t other = bytes.size() - (other_start - 1) * c3d::kBlock;
    if (count > 0 && count > available / frame_bytes && count <= other / frame_bytes) {
      warnings.push_back("the data start " + std::to_string(data_start) + " leaves room for " +
                         std::to_string(available / frame_bytes) + " of the " +
                         std::to_string(count) + " frames; using block " +
                         std::to_string(other_start) + ", where they fit");
      data_start = other_start;
      layout.data_offset = (data_start - 1) * c3d::kBlock;
      available = other;
    }
  }
  if (points_disagree) {
    // POINT:USED wins (the guide's rule) unless only the header's count
    // makes the header's frame range end in the file's last block: frames
    // of the wrong size would read every frame past the first from the
    // wrong bytes.
    auto ends_in_last_block = [&](std::uint64_t point_count) {
      const std::uint64_t fb = bytes_per_frame(point_count);
      const std::uint64_t need = header_frames * fb;
      return header_frames > 0 && fb > 0 && need <= available && available - need < c3d::kBlock;
    };
    const bool use_header =
        !ends_in_last_block(layout.points) && ends_in_last_block(header_points);
    warnings.push_back("POINT:USED is " + std::to_string(layout.points) + " but the header says " +
                       std::to_string(header_points) + " points; using " +
                       (use_header ? "the header's, the only count whose frames fill the data "
                                     "section"
                                   : "POINT:USED (check the markers if the file looks wrong)"));
    if (use_header) {
      layout.points = static_cast<std::size_t>(header_points);
      frame_bytes = bytes_per_frame(layout.points);
    }
  }
  if (frame_bytes == 0 && frames > 0)
    return make_error("POINT:USED and the analog channels are 0: the file holds no samples");
  auto fits = [&](std::uint64_t n) { return frame_bytes == 0 || n <= available / frame_bytes; };
  if (analog != header_analog) {
    const std::uint64_t header_bytes =
        (layout.points * std::uint64_t{4} + header_analog) * word_bytes;
    // The parameters win unless only the header's count fits the file.
    const bool use_header = !fits(frames) && header_bytes > 0 && frames <= available / header_bytes;
    warnings.push_back("the analog parameters give " + std::to_string(analog) +
                       " samples per frame, the header " + std::to_string(header_analog) +
                       "; using the " + (use_header ? "header" : "parameters"));
    if (use_header) {
      analog = header_analog;
      frame_bytes = header_bytes;
    }
  }
  if (!fits(frames)) {
    if (header_frames > 0 && fits(header_frames)) {
      warnings.push_back("POINT:FRAMES is " + std::to_string(frames) + " but the file holds " +
                         std::to_string(available / frame_bytes) + " frames; reading the " +
                         std::to_string(header_frames) + " of the header's frame range");
      frames = header_frames;
    } else {
      return make_error("data section, byte " + std::to_string(layout.data_offset + 1) + ": " +
                        std::to_string(frames) + " frames of " + std::to_string(frame_bytes) +
                        " bytes (" + std::to_string(layout.points) + " points, " +
                        std::to_string(analog) + " analog samples) do not fit in the " +
                        std::to_string(available) + " bytes left in the file");
    }
  }
  if (frames > 0 && frames < header_frames && frame_bytes > 0 && fits(header_frames) &&
      frames_from_parameter) {
    // POINT:FRAMES below the header's range, which the file holds: a count
    // that wrapped past 65535 (an int16) or a writer that stopped counting.
    // Reading it would drop the last frames, and their gaps, silently.
    const std::uint64_t held = available / frame_bytes;
    const bool wrapped = held > 65535 && held % 65536 == frames % 65536;
    const std::uint64_t use = wrapped ? held : header_frames;
    warnings.push_back(frames_source + " is " + std::to_string(frames) + " but " +
                       (wrapped ? "the file holds " + std::to_string(held) +
                                      " frames (a 16-bit count wrapped past 65535)"
                                : "the header's frame range holds " +
                                      std::to_string(header_frames) + ", which the file has") +
                       "; reading " + std::to_string(use) + " frames");
    frames = use;
  }
  if (header_frames > 0 && frames > header_frames && frames <= 65535 && frame_bytes > 0) {
    // POINT:FRAMES one (or a few) above the header's range, the surplus lying
    // in the zero padding of the last block (btk/Dance.c3d): those frames
    // were never recorded.
    const std::size_t from = layout.data_offset + header_frames * frame_bytes;
    const std::size_t to = layout.data_offset + frames * frame_bytes;
    if (std::all_of(bytes.begin() + from, bytes.begin() + to, [](char c) { return c == 0; })) {
      warnings.push_back(frames_source + " is " + std::to_string(frames) + " but the header's " +
                         "frame range holds " + std::to_string(header_frames) +
                         " and the rest is the last block's zero padding; reading " +
                         std::to_string(header_frames) + " frames");
      frames = header_frames;
    }
  }
  if (frames == 0) {
    // Nothing to read or fill; refusing here also keeps a header that
    // claims 65535 points over no samples from costing 65535 named markers.
    if (header_frames > 0 && frame_bytes > 0 && fits(header_frames)) {
      warnings.push_back(frames_source + " is 0; reading the " + std::to_string(header_frames) +
                         " frames of the header's frame range");
      frames = header_frames;
    } else {
      return make_error(frames_source + " is 0: the file holds no frames of point data");
    }
  }
  layout.frames = static_cast<std::size_t>(frames);
  layout.frame_bytes = static_cast<std::size_t>(frame_bytes);

  // Labels and units; which points are markers.
  std::vector<std::string> labels = string_series(params, bytes, "LABELS");
  if (labels.size() < layout.points && layout.points > 0)
    warnings.push_back("POINT:LABELS names " + std::to_string(labels.size()) + " of " +
                       std::to_string(layout.points) + " points; the rest are unnamed");
  labels.resize(layout.points);
  const std::vector<bool> computed = computed_points(params, bytes, labels);
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < layout.points; ++i)
    if (!computed[i]) kept.push_back(i);
  if (kept.size() < layout.points)
    warnings.push_back(std::to_string(layout.points - kept.size()) +
                       " computed points (angles, forces, moments, powers, model outputs) are " +
                       "not markers; they are kept in the file as they are");
  if (kept.empty())
    warnings.push_back("the file holds no marker points (POINT:USED is " +
                       std::to_string(layout.points) +
                       (layout.points > 0 ? ", all computed outputs" : std::string()) +
                       "); there is nothing to fill");
  for (std::size_t i : kept) trial.markers.push_back(labels[i]);
  reader::name_markers(trial.markers, warnings);
  trial.units.clear();
  if (const Parameter* p = params.find("POINT", "UNITS")) {
    const std::vector<std::string> units = c3d::strings(bytes, *p);
    if (!units.empty()) trial.units = units[0];
  }
  if (trial.units.empty()) {
    trial.units = "mm";
    warnings.push_back("no POINT:UNITS; assuming mm");
  }
  trial.rate = rate;

  // The samples.
  const std::size_t markers = kept.size();
  trial.frame_numbers.resize(layout.frames);
  for (std::size_t f = 0; f < layout.frames; ++f)
    trial.frame_numbers[f] = static_cast<double>(first_frame + f);
  trial.xyz.assign(layout.frames * markers * 3, std::numeric_limits<double>::quiet_NaN());
  // A NaN residual is neither valid nor invalid by the C3D rule (negative
  // marks invalid); read as measured, as other readers do, and said.
  std::size_t nan_residuals = 0;
  for (std::size_t f = 0; f < layout.frames; ++f)
    for (std::size_t m = 0; m < markers; ++m) {
      const char* p = bytes.data() + layout.offset(f, kept[m]);
      double xyz[3];
      if (!c3d::decode_point(p, layout, xyz)) continue;
      std::copy(xyz, xyz + 3, &trial.xyz[(f * markers + m) * 3]);
      nan_residuals += layout.floats && std::isnan(layout.codec.f32(p + 12));
    }
  if (nan_residuals)
    warnings.push_back(std::to_string(nan_residuals) +
                       " sample(s) with finite coordinates have a residual that is not a number "
                       "(NaN); read as measured (in C3D only a negative residual marks a sample "
                       "invalid)");

  SourceInfo& s = trial.source;
  s.format = Format::C3d;
  s.num_markers = markers;
  s.c3d.bytes = std::make_shared<const std::string>(bytes);
  s.c3d.marker_points = std::move(kept);
  s.c3d.layout = layout;
  s.c3d.layout.processor = processor;
  if (!layout.floats && layout.scale > 0) {
    s.storable_step = layout.scale;
    s.storable_steps = 32767;
    s.storable_range = "this int16 C3D file's range of +/-" +
                       format_shortest(32767 * layout.scale) + " (32767 x POINT:SCALE)";
  }
  return trial;
}

}  // namespace gapless
