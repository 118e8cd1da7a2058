// C3D files built in the test from the spec (c3d_builder.h): each processor
// type with float and int16 samples, computed-output exclusion, long
// trials, fills in DEC and big-endian files, fresh files, and malformed input
// that must fail with an error naming the section and byte.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "c3d_builder.h"
#include "c3d_compare.h"
#include "c3d_format.h"
#include "gapless/fill.h"
#include "gapless/io.h"
#include "io_helpers.h"

namespace gapless {
namespace {

using testing::C3dSpec;

// 3 markers x 4 frames (or `frames`); marker 1 frame 1 has residual -1,
// marker 2 frame 2 is all zeros (missing either way). Values are multiples of 0.5 so int16
// files at scale 0.5 hold them exactly.
C3dSpec small_spec(int processor, bool floats, std::size_t frames = 4) {
  C3dSpec s;
  s.processor = processor;
  s.scale = floats ? -0.5f : 0.5f;
  s.rate = 120.5f;
  s.units.assign("mm\0\0", 4);
  s.labels = {"LASI", "RASI  ", "SACR"};
  s.frames = frames;
  s.analog_words = 3;
  for (std::size_t f = 0; f < s.frames; ++f)
    for (std::size_t m = 0; m < 3; ++m)
      s.samples.push_back({100.5 * (m + 1) + f, -20.0 - f, 1000.0 + 0.5 * m, 2.0});
  s.samples[1 * 3 + 1][3] = -1;
  s.samples[2 * 3 + 2] = {0, 0, 0, 3.0};
  return s;
}

TEST(C3dFormat, VaxFloatsFromTheirBitPatterns) {
  // VAX F 1.0 is 0x40800000, stored as words 0x4080, 0x0000, each little-endian.
  EXPECT_EQ(c3d::vax_to_float("\x80\x40\x00\x00"), 1.0f);
  EXPECT_EQ(c3d::vax_to_float("\x20\xC1\x00\x00"), -2.5f);
  EXPECT_EQ(c3d::vax_to_float("\x00\x00\x00\x00"), 0.0f);
  EXPECT_TRUE(std::isnan(c3d::vax_to_float("\x00\x80\x00\x00")));  // reserved operand
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> value(-1e6f, 1e6f);
  for (int i = 0; i < 10000; ++i) {
    const float v = i == 0 ? 1.17549435e-38f : value(rng);
    char vax[4];
    ASSERT_TRUE(c3d::float_to_vax(v, vax));
    ASSERT_EQ(std::string(vax, 4), testing::real32(v, 85)) << v;
    ASSERT_EQ(c3d::vax_to_float(vax), v);
  }
  char vax[4];
  EXPECT_FALSE(c3d::float_to_vax(3e38f, vax));  // VAX F tops out near 1.7e38
  EXPECT_FALSE(c3d::float_to_vax(INFINITY, vax));
}

TEST(C3dRead, EveryProcessorAndSampleFormat) {
  for (int processor : {84, 85, 86})
    for (bool floats : {true, false}) {
      SCOPED_TRACE(std::to_string(processor) + (floats ? " float" : " int16"));
      const C3dSpec spec = small_spec(processor, floats);
      const Trial t = read_ok(testing::build_c3d(spec));
      EXPECT_EQ(t.markers, (std::vector<std::string>{"LASI", "RASI", "SACR"}));
      EXPECT_EQ(t.units, "mm");
      EXPECT_EQ(t.rate, 120.5);
      EXPECT_EQ(t.frame_numbers, (std::vector<double>{1, 2, 3, 4}));
      EXPECT_EQ(t.source.c3d.layout.processor, processor);
      for (std::size_t f = 0; f < 4; ++f)
        for (std::size_t m = 0; m < 3; ++m) {
          const bool gap = (f == 1 && m == 1) || (f == 2 && m == 2);
          ASSERT_EQ(t.missing(f, m), gap) << f << " " << m;
          if (gap) continue;
          for (int a = 0; a < 3; ++a) ASSERT_EQ(t.at(f, m, a), spec.samples[f * 3 + m][a]);
        }
      Result<std::string> same = write_trial(t);
      ASSERT_TRUE(same.ok()) << same.error();
      EXPECT_TRUE(*same == testing::build_c3d(spec));
    }
}

TEST(C3dWrite, FillsInDecAndBigEndianFilesTouchOnlyTheirRecord) {
  for (int processor : {84, 85, 86})
    for (bool floats : {true, false}) {
      SCOPED_TRACE(std::to_string(processor) + (floats ? " float" : " int16"));
      const std::string bytes = testing::build_c3d(small_spec(processor, floats));
      Trial t = read_ok(bytes);
      t.at(1, 1, 0) = 12.5;
      t.at(1, 1, 1) = -7.25;  // int16 at scale 0.5: stored as -7.0 or -7.5
      t.at(1, 1, 2) = 999.0;
      Result<std::string> out = write_trial(t);
      ASSERT_TRUE(out.ok()) << out.error();
      // Only frame 1's point 1 record differs, but for the GAPLESS group
      // listing it (and the data start, if the data moved).
      EXPECT_TRUE(testing::only_group_and_samples_differ(bytes, *out, {{1, 1}}));
      EXPECT_EQ(testing::group_ranges(*out), (std::vector<c3d::FilledRange>{{2, 2, 2}}));
      const Trial back = read_ok(*out);
      ASSERT_FALSE(back.missing(1, 1));
      EXPECT_EQ(back.at(1, 1, 0), 12.5);
      EXPECT_NEAR(back.at(1, 1, 1), -7.25, floats ? 0 : 0.25);
      EXPECT_EQ(back.at(1, 1, 2), 999.0);
      EXPECT_TRUE(back.missing(2, 2));
    }
}

TEST(C3dWrite, Int16OverflowIsAnError) {
  Trial t = read_ok(testing::build_c3d(small_spec(85, false)));
  t.at(1, 1, 0) = 20000;  // 40000 steps of 0.5
  t.at(1, 1, 1) = t.at(1, 1, 2) = 1;
  Result<std::string> out = write_trial(t);
  ASSERT_FALSE(out.ok());
  EXPECT_NE(out.error().find("marker 'RASI', frame 2: value 20000"), std::string::npos)
      << out.error();
}

TEST(C3dRead, ComputedOutputsAreNotMarkers) {
  C3dSpec s = small_spec(84, true);
  // A full PiG segment set (PELO/A/L/P) is the model's; RFOO alone is a
  // forefoot marker (btk/Gait.c3d has RFOO and LFOO).
  s.labels = {"LASI", "LHipAngles", "PELO", "PELA", "PELL", "PELP", "RFOO", "MyScore", "SACR"};
  s.angles = {"LHipAngles"};
  s.type_groups = {"ANGLES", "ANGLE", "SCORES", "SCORE"};
  s.type_lists = {{"LHipAngles"}, {"X"}, {"MyScore"}, {"X"}};
  s.samples.clear();
  for (std::size_t i = 0; i < s.frames * 9; ++i)
    s.samples.push_back({1.0 + i, 2, 3, i % 2 ? -1.0 : 0.0});
  const std::string bytes = testing::build_c3d(s);
  Trial t = read_ok(bytes);
  EXPECT_EQ(t.markers, (std::vector<std::string>{"LASI", "RFOO", "SACR"}));
  EXPECT_EQ(t.source.c3d.marker_points, (std::vector<std::size_t>{0, 6, 8}));
  // Without any model output list, PELO is an ordinary marker name.
  C3dSpec plain = small_spec(84, true);
  plain.labels = {"PELO", "CentreOfMass", "SACR"};
  EXPECT_EQ(read_ok(testing::build_c3d(plain)).num_markers(), 3u);
}

TEST(C3dRead, FramesBeyondTheHeaderRangeInZeroPaddingWereNeverRecorded) {
  // POINT:FRAMES one above the header's range, the extra frame lying in the
  // last block's zero padding: 4 frames, not a 5th with every marker missing.
  C3dSpec s = small_spec(84, true);
  s.frames_param = 5;
  std::string b = testing::build_c3d(s);
  testing::put16(b, 8, 4, 84);  // header: frames 1..4
  b.append(512, '\0');
  const Trial t = read_ok(b);
  EXPECT_EQ(t.num_frames(), 4u);
  bool warned = false;
  for (const std::string& w : t.warnings)
    warned = warned || w.find("zero padding") != std::string::npos;
  EXPECT_TRUE(warned);
  // Recorded (non-zero) bytes there are a frame: it is read.
  const std::size_t fifth = b.size() - 512;
  b[fifth] = 1;
  EXPECT_EQ(read_ok(b).num_frames(), 5u);
}

TEST(C3dRead, FramesBelowTheHeaderRangeReadTheHeaderRange) {
  // POINT:FRAMES 2 where the header's range and the data hold 4 frames: the
  // last two frames (and any gap in them) are read, with a warning.
  C3dSpec s = small_spec(84, true);
  const std::string full = testing::build_c3d(s);
  const Trial expected = read_ok(full);
  ASSERT_EQ(expected.num_frames(), 4u);
  s.frames_param = 2;
  const Trial t = read_ok(testing::build_c3d(s));
  EXPECT_EQ(t.num_frames(), 4u);
  expect_same_coordinates(t, expected);
  bool warned = false;
  for (const std::string& w : t.warnings)
    warned = warned || w.find("POINT:FRAMES is 2 but the header's frame range holds 4") !=
                           std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(C3dRead, PointUsedThatDoesNotFitTheDataGivesWayToTheHeader) {
  // 3 points in the header and the data, POINT:USED 2: frames of 2 points
  // would read every frame past the first from the wrong bytes. Only the
  // header's count makes the 100 frames fill the data section: it is used.
  C3dSpec s = small_spec(84, true, 100);
  const std::string good = testing::build_c3d(s);
  const Trial expected = read_ok(good);
  std::string b = good;
  const std::size_t used = b.find("USED");  // POINT's (the builder writes POINT first)
  ASSERT_NE(used, std::string::npos);
  testing::put16(b, used + 4 + 2 + 1 + 1, 2, 84);
  const Trial t = read_ok(b);
  EXPECT_EQ(t.markers, expected.markers);
  expect_same_coordinates(t, expected);
  bool warned = false;
  for (const std::string& w : t.warnings)
    warned = warned || w.find("POINT:USED is 2 but the header says 3 points; using the header's") !=
                           std::string::npos;
  EXPECT_TRUE(warned);
  // POINT:USED above the header's count, and the data sized for it: USED.
  std::string w = good;
  testing::put16(w, 2, 2, 84);  // header: 2 points
  const Trial tw = read_ok(w);
  EXPECT_EQ(tw.markers, expected.markers);
}

TEST(C3dRead, ARateOfZeroIsSaidToBeUnknown) {
  // as a negative or NaN rate is (and as the text formats say it)
  C3dSpec s = small_spec(84, true);
  s.rate = 0;
  const Trial t = read_ok(testing::build_c3d(s));
  EXPECT_EQ(t.rate, 0);
  bool said = false;
  for (const std::string& w : t.warnings) said = said || w.find("rate unknown (0)") != std::string::npos;
  EXPECT_TRUE(said);
}

// A header whose last frame precedes its first holds no frame range: the
// frames are counted by POINT:FRAMES and numbered from the first, and the
// reader says so (it used to do so silently).
TEST(C3dRead, AHeaderWhoseLastFramePrecedesItsFirstIsSaidToBe) {
  C3dSpec s = small_spec(84, true);
  s.first_frame = 500;
  std::string bytes = testing::build_c3d(s);
  bytes[8] = 10, bytes[9] = 0;  // last frame 10 (little-endian), before the first
  const Trial t = read_ok(bytes);
  const Trial plain = read_ok(testing::build_c3d(s));
  expect_same_coordinates(t, plain);
  EXPECT_EQ(t.frame_numbers.front(), 500);
  bool said = false;
  for (const std::string& w : t.warnings)
    said = said || w.find("header: its last frame (10) precedes its first (500); frames numbered "
                          "from 500, counted by ") != std::string::npos;
  EXPECT_TRUE(said);
}

// A float file's NaN residual is read as measured (only a negative residual
// marks a sample invalid, and other readers keep it), and said.
TEST(C3dRead, ANanResidualIsReadAsMeasuredAndSaidToBe) {
  C3dSpec s = small_spec(84, true);
  s.samples[2 * 3 + 0][3] = std::nan("");  // frame 2, LASI
  const Trial t = read_ok(testing::build_c3d(s));
  EXPECT_FALSE(t.missing(2, 0));
  EXPECT_EQ(t.at(2, 0, 0), 100.5 + 2);
  bool said = false;
  for (const std::string& w : t.warnings)
    said = said || w.find("1 sample(s) with finite coordinates have a residual that is not a "
                          "number (NaN); read as measured") != std::string::npos;
  EXPECT_TRUE(said);
  const Trial plain = read_ok(testing::build_c3d(small_spec(84, true)));
  for (const std::string& w : plain.warnings) EXPECT_EQ(w.find("(NaN)"), std::string::npos) << w;
}

// A C3D whose header lost its key byte is named as a damaged C3D header,
// not as "not a text file".
TEST(C3dRead, ADamagedKeyByteIsNamedAsADamagedC3dHeader) {
  for (int processor : {84, 85, 86}) {
    std::string bytes = testing::build_c3d(small_spec(processor, processor != 86));
    bytes[1] = 0;
    const Result<Trial> r = read_trial(bytes);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error(), "byte 2: 0x00, not the C3D key 0x50, though block 2 starts like a C3D "
                         "parameter section: the C3D header is damaged");
  }
}

TEST(C3dRead, AParameterSectionAtBlock9Or10Or13IsReadAsAC3d) {
  // Byte 1 is then a tab, an LF or a CR, as a text file's could be; the
  // block it points at starts like a C3D parameter section, and the key byte
  // is intact: a C3D, read as one (Intel byte order: the header's word 9,
  // the data start, is little-endian).
  const std::string plain = testing::build_c3d(small_spec(84, true));
  const Result<Trial> want = read_trial(plain);
  ASSERT_TRUE(want.ok()) << want.error();
  for (int block : {9, 10, 13}) {
    std::string bytes = plain;
    bytes.insert(512, std::string(static_cast<std::size_t>(block - 2) * 512, '\0'));
    bytes[0] = static_cast<char>(block);
    const int data_start = (static_cast<unsigned char>(bytes[16]) |
                            static_cast<unsigned char>(bytes[17]) << 8) + block - 2;
    bytes[16] = static_cast<char>(data_start & 0xFF);
    bytes[17] = static_cast<char>(data_start >> 8);
    const Result<Trial> got = read_trial(bytes);
    ASSERT_TRUE(got.ok()) << "block " << block << ": " << got.error();
    expect_same_coordinates(*got, *want);
  }
}

TEST(C3dRead, AFrameCountThatWrappedPast65535ReadsEveryFrame) {
  // 70 000 frames, no TRIAL fields: the header stops at 65535 and the int16
  // POINT:FRAMES wrapped to 70000 - 65536 = 4464. The file holds them all.
  C3dSpec s = small_spec(84, true);
  s.labels = {"A"};
  s.samples.clear();
  s.frames = 70000;
  for (std::size_t f = 0; f < s.frames; ++f)
    s.samples.push_back({1.0 + f % 7, 2, 3, f == 69000 ? -1.0 : 0.0});
  s.frames_param = static_cast<std::uint16_t>(70000 - 65536);
  const Trial t = read_ok(testing::build_c3d(s));
  EXPECT_EQ(t.num_frames(), 70000u);
  EXPECT_TRUE(t.missing(69000, 0));
  EXPECT_FALSE(t.missing(68999, 0));
  bool warned = false;
  for (const std::string& w : t.warnings)
    warned = warned || w.find("wrapped past 65535") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(C3dRead, AHeaderDataStartTheFramesDoNotFitAfterGivesWayToTheParameter) {
  // The header's word points past the parameter section, but so far that
  // the frames do not fit after it; POINT:DATA_START is right: it is used
  // (before, "the frames do not fit" with no word about the parameter).
  C3dSpec s = small_spec(84, true, 100);
  const std::string good = testing::build_c3d(s);
  const Trial expected = read_ok(good);
  std::string b = good;
  const std::size_t blocks = b.size() / 512;
  const std::uint16_t start = static_cast<std::uint16_t>(b[16] & 0xFF);  // the header's, right
  testing::put16(b, b.find("DATA_START") + 10 + 2 + 1 + 1, start, 84);    // the parameter agrees
  testing::put16(b, 16, static_cast<std::uint16_t>(blocks), 84);          // the header: the last block
  const Trial t = read_ok(b);
  expect_same_coordinates(t, expected);
  bool said = false;
  for (const std::string& w : t.warnings) said = said || w.find("where they fit") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST(C3dRead, DataStartParameterDisagreeingWithTheHeader) {
  const C3dSpec s = small_spec(84, true);
  const std::string good = testing::build_c3d(s);
  const Trial expected = read_ok(good);
  // POINT:DATA_START pointing into the parameter section: the header's word wins.
  std::string b = good;
  const std::size_t value = b.find("DATA_START") + 10 + 2 + 1 + 1;
  testing::put16(b, value, 2, 84);
  const Trial t = read_ok(b);
  expect_same_coordinates(t, expected);
  bool warned = false;
  for (const std::string& w : t.warnings)
    warned = warned ||
             w.find("POINT:DATA_START is block 2 but the header says block") != std::string::npos;
  EXPECT_TRUE(warned);
  // A header word pointing into the parameter section (past its first block)
  // loses to a valid parameter.
  C3dSpec wide = small_spec(84, true);
  wide.samples.clear();
  wide.labels.clear();
  for (int m = 0; m < 80; ++m) wide.labels.push_back("MARKER" + std::to_string(m));
  for (std::size_t f = 0; f < wide.frames; ++f)
    for (int m = 0; m < 80; ++m) wide.samples.push_back({1.0 + m, 2.0 + f, 3, 1});
  const std::string wide_good = testing::build_c3d(wide);
  const Trial wide_expected = read_ok(wide_good);
  b = wide_good;
  ASSERT_GE(static_cast<unsigned char>(b[512 + 2]), 2) << "the parameter section spans 2 blocks";
  const std::size_t param_block = static_cast<unsigned char>(b[0]);
  const std::size_t data_block = param_block + static_cast<unsigned char>(b[512 + 2]);
  testing::put16(b, b.find("DATA_START") + 10 + 2 + 1 + 1, static_cast<std::uint16_t>(data_block),
                 84);
  testing::put16(b, 16, static_cast<std::uint16_t>(data_block - 1), 84);
  const Trial u = read_ok(b);
  expect_same_coordinates(u, wide_expected);
}

TEST(C3dFill, AFillBeyondTheInt16RangeStaysAGapAndTheRestIsWritten) {
  // Int16 at scale 1: +/-32767. B rides 3000 ahead of A, whose x reaches
  // 30000; B's end gap would need up to 33000, which the file cannot hold.
  C3dSpec s;
  s.scale = 1.0f;
  s.labels = {"A", "B", "C", "D"};
  s.frames = 300;
  for (std::size_t f = 0; f < s.frames; ++f) {
    const double x = 100.0 * f + 100;  // never 0, 0, 0 (missing in C3D)
    s.samples.push_back({x, 0, 0, 1});
    s.samples.push_back({x + 3000, 500, 0, f >= 280 ? -1.0 : 1.0});
    s.samples.push_back({x, 1000, 0, 1});
    s.samples.push_back({x, 0, 1000, f >= 100 && f < 110 ? -1.0 : 1.0});  // an ordinary gap
  }
  Trial t = read_ok(testing::build_c3d(s));
  FillOptions opt;
  opt.method = Method::Rigid;
  Result<FillReport> r = fill(t, opt);
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_EQ(r->gaps.size(), 2u);
  const GapResult& b = r->gaps[0];
  EXPECT_EQ(b.gap.marker, 1);
  EXPECT_FALSE(b.filled);
  EXPECT_NE(b.reason.find("beyond this int16 C3D file's range of +/-32767"), std::string::npos)
      << b.reason;
  for (int f = 280; f < 300; ++f) EXPECT_TRUE(t.missing(f, 1));
  EXPECT_TRUE(r->gaps[1].filled) << r->gaps[1].reason;
  EXPECT_EQ(t.at(105, 3, 0), 10600);
  Result<std::string> out = write_trial(t);
  ASSERT_TRUE(out.ok()) << out.error();
  const Trial back = read_ok(*out);
  EXPECT_EQ(back.at(105, 3, 2), 1000);
  EXPECT_TRUE(back.missing(290, 1));
}

TEST(C3dRead, AnAnalogOnlyFileReadsWithNoMarkersAndSaysSo) {
  C3dSpec s = small_spec(84, true);
  s.labels.clear();
  s.samples.clear();
  const std::string bytes = testing::build_c3d(s);
  const Trial t = read_ok(bytes);
  EXPECT_EQ(t.num_markers(), 0u);
  bool warned = false;
  for (const std::string& w : t.warnings)
    warned = warned || w.find("no marker points (POINT:USED is 0)") != std::string::npos;
  EXPECT_TRUE(warned);
  Result<std::string> out = write_trial(t);
  ASSERT_TRUE(out.ok()) << out.error();
  EXPECT_EQ(*out, bytes);
}

TEST(C3dRead, TrialFieldsCountPast65535Frames) {
  C3dSpec s;
  s.scale = 1.0f;
  s.labels = {"M1"};
  s.frames = 70000;
  s.trial_fields = true;
  s.trial_start = 65000;
  for (std::size_t f = 0; f < s.frames; ++f) s.samples.push_back({1.0 + f % 1000, 2, 3, 1});
  const Trial t = read_ok(testing::build_c3d(s));
  ASSERT_EQ(t.num_frames(), 70000u);
  EXPECT_EQ(t.frame_numbers.back(), 65000.0 + 69999);
  EXPECT_EQ(t.at(69999, 0, 0), 1.0 + 69999 % 1000);
}

TEST(C3dWrite, FreshFileReadsBackIdentically) {
  Trial t;
  t.markers = {"A", "B", "C", "D"};
  t.rate = 150;
  t.units = "cm";
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> v(-3000, 3000);
  for (std::size_t f = 0; f < 70001; ++f) {
    t.frame_numbers.push_back(10.0 + f);
    for (int k = 0; k < 12; ++k) t.xyz.push_back(v(rng));
  }
  for (int a = 0; a < 3; ++a) t.at(5, 2, a) = std::nan("");
  t.source.format = Format::Trc;
  Result<std::string> out = write_c3d(t);
  ASSERT_TRUE(out.ok()) << out.error();
  const Trial back = read_ok(*out);
  EXPECT_EQ(back.markers, t.markers);
  EXPECT_EQ(back.rate, t.rate);
  EXPECT_EQ(back.units, t.units);
  EXPECT_EQ(back.frame_numbers, t.frame_numbers);
  expect_same_coordinates(back, t);
}

TEST(C3dErrors, MalformedInputNamesSectionAndByte) {
  const std::string good = testing::build_c3d(small_spec(84, true));
  auto expect_error = [](const std::string& bytes, const std::string& part) {
    const std::string message = error_of(bytes);
    EXPECT_NE(message.find(part), std::string::npos) << message;
  };
  expect_error(good.substr(0, 300), "header, byte 1: the file is 300 bytes");
  std::string b = good;
  b[0] = static_cast<char>(200);
  expect_error(b, "header, byte 1: the parameter section (block 200");
  b = good;
  b[512 + 3] = 83;
  expect_error(b, "parameter section, byte 516: unknown processor type 83");
  b = good;
  b[512 + 2] = static_cast<char>(200);
  expect_error(b, "parameter section, byte 515: 200 blocks from byte 513 run past the end");
  C3dSpec s = small_spec(84, true);
  s.labels_dims_override = 250;
  expect_error(testing::build_c3d(s), "parameter 'POINT:LABELS' dimensions (6 x 250) exceed");
  b = good;
  // POINT:RATE's link pointing inside its own record: what follows it would
  // be read from the wrong bytes (LABELS, UNITS dropped unsaid).
  testing::put16(b, b.find("RATE") + 4, 2, 84);
  expect_error(b, "parameter 'POINT:RATE' points into its own record for the next one (offset 2");
  b = good;
  testing::put16(b, 16, 5000, 84);  // header DATA_START
  expect_error(b, "header, byte 17: DATA_START is block 5000, past the end of the file");
  s = small_spec(86, false);
  s.frames_param = 60000;
  b = testing::build_c3d(s);
  testing::put16(b, 8, 60000, 86);  // the header's last frame agrees
  expect_error(b, "data section, byte 1025: 60000 frames of 30 bytes");
  s = small_spec(84, true);
  s.frames_param = 0;
  b = testing::build_c3d(s);
  testing::put16(b, 6, 1, 84);  // header frame range 1..0: empty
  testing::put16(b, 8, 0, 84);
  expect_error(b, "POINT:FRAMES is 0: the file holds no frames of point data");
  C3dSpec empty = small_spec(84, true);  // no points, no analog: no bytes per frame
  empty.labels.clear();
  empty.samples.clear();
  empty.analog_words = 0;
  empty.frames_param = 0;
  std::string e = testing::build_c3d(empty);
  testing::put16(e, 6, 1, 84);
  testing::put16(e, 8, 4, 84);
  expect_error(e, "POINT:FRAMES is 0: the file holds no frames of point data");
  testing::put16(b, 8, 4, 84);  // the header's range (1..4) is read instead
  Result<Trial> from_header = read_trial(b);
  ASSERT_TRUE(from_header.ok()) << from_header.error();
  EXPECT_EQ(from_header->num_frames(), 4u);
  b = good;
  testing::put16(b, 2, 65535, 84);  // header point count; POINT:USED overrides it
  Result<Trial> by_used = read_trial(b);
  ASSERT_TRUE(by_used.ok());
  EXPECT_EQ(by_used->num_markers(), 3u);
  bool warned = false;
  for (const std::string& w : by_used->warnings)
    warned =
        warned || w.find("POINT:USED is 3 but the header says 65535 points") != std::string::npos;
  EXPECT_TRUE(warned);
  s = small_spec(84, false);
  s.labels.assign(3, "M");
  b = testing::build_c3d(s);
  // POINT:USED -1: 65535 points read unsigned, far more than the file
  // holds; the header's 3 are what its frames hold, and are read.
  const std::size_t used = b.find("USED") + 4 + 2 + 2;
  testing::put16(b, used, 0xFFFF, 84);
  const Trial by_header = read_ok(b);
  EXPECT_EQ(by_header.num_markers(), 3u);
  EXPECT_EQ(by_header.num_frames(), 4u);
  bool said = false;
  for (const std::string& w : by_header.warnings)
    said = said || w.find("POINT:USED is 65535 but the header says 3 points; using the header's") !=
                       std::string::npos;
  EXPECT_TRUE(said);
  // With the header saying so too, 65535 points do not fit: an error.
  testing::put16(b, 2, 0xFFFF, 84);
  expect_error(b, "data section, byte 1025: 4 frames of 524286 bytes (65535 points");
  b = good;
  const std::size_t link = b.find("POINT") + 5;  // the group's next-record word
  testing::put16(b, link, 0xFFF0, 84);
  expect_error(b, "parameter section, byte 524: group 'POINT' points backwards");
  b = good;
  b[b.find("USED") + 6] = 3;  // data type
  expect_error(b, "parameter 'POINT:USED' has data type 3");
}

// A record whose link points past the parameter section ends the list: the
// parameters after it are not read, and the reader says so (it was silent;
// the only sign was a later "no POINT:UNITS").
TEST(C3dRead, ARecordPointingPastTheSectionIsWarnedAbout) {
  std::string b = testing::build_c3d(small_spec(84, true));
  Result<Trial> fine = read_trial(b);
  ASSERT_TRUE(fine.ok()) << fine.error();
  for (const std::string& w : fine->warnings) EXPECT_EQ(w.find("points past"), std::string::npos) << w;
  const std::size_t name = b.find("LABELS", 512);
  ASSERT_NE(name, std::string::npos);
  testing::put16(b, name + 6, 30000, 84);  // its link word
  Result<Trial> t = read_trial(b);
  ASSERT_TRUE(t.ok()) << t.error();
  bool said = false;
  for (const std::string& w : t->warnings)
    said |= w.find("parameter 'POINT:LABELS' points past the section's end (offset 30000") !=
                std::string::npos &&
            w.find("any parameters after it are not read") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST(C3dErrors, AnAnalogUsedThatIsNoChannelCountIsNotUsed) {
  // ANALOG:USED as a negative count (a fuzzer's find: it was multiplied out
  // into an unsigned sample count, undefined behaviour, and garbage in the
  // message): the header's analog samples per frame stand, and it is said.
  const std::string good = testing::build_c3d(small_spec(84, true));
  C3dSpec s = small_spec(84, true);
  s.analog_used_float = -7.5f;  // a float parameter, as the fuzzer wrote it (-1.23e14)
  const std::string bad = testing::build_c3d(s);
  Result<Trial> g = read_trial(good), b = read_trial(bad);
  ASSERT_TRUE(g.ok()) << g.error();
  ASSERT_TRUE(b.ok()) << b.error();
  EXPECT_EQ(b->xyz.size(), g->xyz.size());
  for (std::size_t i = 0; i < g->xyz.size(); ++i)
    if (!std::isnan(g->xyz[i])) EXPECT_EQ(b->xyz[i], g->xyz[i]) << i;
  bool said = false;
  for (const std::string& w : b->warnings)
    said |= w.find(
                "ANALOG:USED is -7.5 (not a channel count); using the header's 3 analog "
                "samples per frame") != std::string::npos;
  EXPECT_TRUE(said) << (b->warnings.empty() ? "" : b->warnings.front());
}

TEST(C3dErrors, MutatedFilesNeverCrashOrHang) {
  const std::string good = testing::build_c3d(small_spec(85, false));
  std::mt19937 rng(11);
  for (int i = 0; i < 4000; ++i) {
    std::string b = good;
    const int flips = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < flips; ++k) b[rng() % 1100] = static_cast<char>(rng());
    if (i % 5 == 0) b.resize(rng() % b.size());
    Result<Trial> r = read_trial(b);
    if (r.ok() && r->source.format == Format::C3d) {
      Result<std::string> out = write_trial(*r);
      ASSERT_TRUE(out.ok()) << out.error();
      EXPECT_TRUE(*out == b);
    }
  }
}

}  // namespace
}  // namespace gapless
