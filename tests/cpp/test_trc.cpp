// TRC reader/writer on small generated files: each tolerance real files need,
// each error message, and the writer's preservation rule.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "gapless/io.h"
#include "io_helpers.h"

namespace gapless {
namespace {

const char* kKeys =
    "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\t"
    "OrigNumFrames\n";

// A two-marker tab TRC with the given data rows (each ending in "\n").
std::string two_markers(const std::string& rows,
                        const std::string& values = "100\t100\t3\t2\tmm\t100\t1\t3\n") {
  return std::string("PathFileType\t4\t(X/Y/Z)\ttest.trc\n") + kKeys + values +
         "Frame#\tTime\tA\t\t\tB\t\t\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n\n" + rows;
}

bool has_warning(const Trial& t, const std::string& part) {
  for (const std::string& w : t.warnings)
    if (w.find(part) != std::string::npos) return true;
  return false;
}

TEST(TrcRead, StandardFile) {
  const Trial t =
      read_ok(two_markers("1\t0.00\t1.5\t2.5\t3.5\t4\t5\t6\n2\t0.01\t1\t2\t3\t4\t5\t6\n"
                          "3\t0.02\t7\t8\t9\t10\t11\t12\n"));
  ASSERT_EQ(t.markers, (std::vector<std::string>{"A", "B"}));
  EXPECT_EQ(t.num_frames(), 3u);
  EXPECT_DOUBLE_EQ(t.rate, 100);
  EXPECT_EQ(t.units, "mm");
  EXPECT_EQ(t.frame_numbers, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(t.times, (std::vector<double>{0.0, 0.01, 0.02}));
  EXPECT_EQ(t.at(0, 0, 1), 2.5);
  EXPECT_EQ(t.at(2, 1, 2), 12);
  EXPECT_TRUE(t.warnings.empty());
  EXPECT_EQ(t.source.format, Format::Trc);
}

TEST(TrcRead, CrlfTrailingTabsNoFinalNewline) {
  std::string text = two_markers(
      "1\t0\t1\t2\t3\t4\t5\t6\t\n2\t0.01\t1\t2\t3\t4\t5\t6\t\n"
      "3\t0.02\t1\t2\t3\t4\t5\t6\t");
  std::string crlf;
  for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  const Trial t = read_ok(crlf);
  EXPECT_EQ(t.num_markers(), 2u);
  EXPECT_EQ(t.num_frames(), 3u);
  EXPECT_EQ(t.at(2, 1, 2), 6);
  EXPECT_EQ(t.source.line_ending, "\r\n");
  EXPECT_FALSE(t.source.final_newline);
  EXPECT_EQ(write_ok(t), crlf);  // unchanged file: byte for byte
}

TEST(TrcRead, NanSpellingsAndEmptyFieldsAreMissing) {
  const Trial t = read_ok(
      two_markers("1\t0\tNaN\tnan\t  NAN\t4\t5\t6\n2\t0.01\tnaN\t2\t3\t\t\t\n3\t0.02\t1\t2\t3\t4\t "
                  "  Nan\t6\n"));
  EXPECT_TRUE(t.missing(0, 0));
  EXPECT_FALSE(t.missing(0, 1));
  EXPECT_TRUE(t.missing(1, 0));
  EXPECT_TRUE(t.missing(1, 1));
  EXPECT_TRUE(t.missing(2, 1));
  // normalize_missing: one missing coordinate makes all three NaN.
  EXPECT_TRUE(std::isnan(t.at(1, 0, 1)));
  EXPECT_TRUE(std::isnan(t.at(2, 1, 0)));
  EXPECT_EQ(t.at(2, 0, 0), 1);
}

TEST(TrcRead, ENotationAndPaddedHeaderValues) {
  const Trial t = read_ok(two_markers("1\t0\t-2.73E-01\t7.46e-02\t1.5E+00\t1\t2\t3\n",
                                      "  119.88\t  119.88\t   1\t     2\t m \t119.88\t1\t1\n"));
  EXPECT_DOUBLE_EQ(t.rate, 119.88);
  EXPECT_EQ(t.units, "m");
  EXPECT_DOUBLE_EQ(t.at(0, 0, 0), -0.273);
  EXPECT_DOUBLE_EQ(t.at(0, 0, 1), 0.0746);
  EXPECT_DOUBLE_EQ(t.at(0, 0, 2), 1.5);
  EXPECT_TRUE(t.warnings.empty());
}

TEST(TrcRead, NumFramesMismatchTrustsRowsWithWarning) {
  const Trial t =
      read_ok(two_markers("1\t0\t1\t2\t3\t4\t5\t6\n", "100\t100\t1000000000\t2\tmm\t100\t1\t3\n"));
  EXPECT_EQ(t.num_frames(), 1u);
  EXPECT_TRUE(has_warning(t, "NumFrames says '1000000000'"));
  EXPECT_LT(t.xyz.capacity(), 100u);  // the header's claim reserved nothing
}

// Rows the export left out, repeated or reordered: the fills take the rows as
// evenly spaced frames, so the reader says where the numbering breaks.
TEST(TrcRead, FrameNumbersThatBreakTheirStepAreWarnedAbout) {
  const std::string row = "\t0\t1\t2\t3\t4\t5\t6\n";
  auto rows = [&](std::initializer_list<int> frames) {
    std::string out;
    for (int f : frames) out += std::to_string(f) + row;
    return out;
  };
  const std::string values = "100\t100\t5\t2\tmm\t100\t1\t5\n";
  EXPECT_TRUE(has_warning(read_ok(two_markers(rows({1, 2, 3, 10, 11}), values)),
                          "frame numbers break their step of 1: frame 10 follows 3;"));
  EXPECT_TRUE(has_warning(read_ok(two_markers(rows({1, 2, 2, 3, 3}), values)),
                          "frame 2 follows 2 (and 1 more break);"));
  EXPECT_TRUE(has_warning(read_ok(two_markers(rows({5, 4, 3, 2, 1}), values)),
                          "frame numbers do not increase: frame 4 follows 5"));
  // an export of every other frame keeps its own step
  EXPECT_FALSE(has_warning(read_ok(two_markers(rows({1, 3, 5, 7, 9}), values)), "frame numbers"));
  EXPECT_FALSE(has_warning(read_ok(two_markers(rows({0, 1, 2, 3, 4}), values)), "frame numbers"));
  // steps of 0.1 do not add up exactly, and are no break
  std::string tenths;
  for (const char* f : {"1.1", "1.2", "1.3", "1.4", "1.5"}) tenths += std::string(f) + row;
  EXPECT_FALSE(has_warning(read_ok(two_markers(tenths, values)), "frame numbers"));
}

TEST(TrcRead, CommaSeparated) {
  const std::string text =
      "PathFileType,4,(X/Y/Z),x.trc,,\nDataRate,CameraRate,NumFrames,NumMarkers,Units,"
      "OrigDataRate,OrigDataStartFrame,OrigNumFrames\n100,100,2,1,mm,100,0,2\n"
      "Frame#,Time,Head,,\n,,X1,Y1,Z1\n,,,,\n1,0,1.5,2.5,3.5\n2,0.01,4,5,6\n";
  const Trial t = read_ok(text);
  EXPECT_EQ(t.source.delimiter, ',');
  ASSERT_EQ(t.markers, std::vector<std::string>{"Head"});
  EXPECT_EQ(t.at(1, 0, 2), 6);
  EXPECT_EQ(write_ok(t), text);
}

TEST(TrcRead, RaggedShortRowsAreMissingTrailingMarkers) {
  const Trial t = read_ok(two_markers("1\t0\t1\t2\t3\n2\t0.01\t1\t2\t3\t4\t5\n3\t0.02\n"));
  EXPECT_EQ(t.num_markers(), 2u);
  EXPECT_FALSE(t.missing(0, 0));
  EXPECT_TRUE(t.missing(0, 1));
  EXPECT_TRUE(t.missing(1, 1));  // x and y but no z
  EXPECT_TRUE(t.missing(2, 0));
}

TEST(TrcRead, ExtraColumnsBeyondNamesBecomeUnnamedMarkers) {
  // Like btk/Gait.trc: more triplets on some rows than the header names.
  const std::string text =
      two_markers("1\t0\t1\t2\t3\t4\t5\t6\n2\t0.01\t1\t2\t3\t4\t5\t6\t\t\t\t7\t8\t9\n");
  const Trial t = read_ok(text);
  ASSERT_EQ(t.markers, (std::vector<std::string>{"A", "B", "Unnamed_3", "Unnamed_4"}));
  EXPECT_TRUE(t.missing(0, 3));
  EXPECT_TRUE(t.missing(1, 2));
  EXPECT_EQ(t.at(1, 3, 0), 7);
  EXPECT_TRUE(has_warning(t, "line 8: rows hold up to 4 markers but the header names 2"));
  EXPECT_EQ(write_ok(t), text);  // short first row stays short
}

TEST(TrcRead, NoNamesAtAllLikeBtkUnnamed) {
  const std::string text = std::string("PathFileType\t4\t(X/Y/Z)\tu.trc\n") + kKeys +
                           "400.00\t400.00\t2\t0\tmm\t400.00\t1\t2\nFrame#\tTime\t\n\t\t\n\n"
                           "1\t0.000\t\n2\t0.002\t1\t2\t3\t\t\t\t4\t5\t6\t\n";
  const Trial t = read_ok(text);
  ASSERT_EQ(t.markers, (std::vector<std::string>{"Unnamed_1", "Unnamed_2", "Unnamed_3"}));
  // Said, not done silently: a name the lab never gave is not its marker's.
  EXPECT_TRUE(has_warning(t, "3 marker(s) have no name in the file, named Unnamed_N by position: "
                             "marker(s) 1, 2, 3"));
  EXPECT_TRUE(t.missing(0, 0));
  EXPECT_TRUE(t.missing(1, 1));
  EXPECT_EQ(t.at(1, 2, 2), 6);
  EXPECT_EQ(write_ok(t), text);
}

TEST(TrcRead, TabsOnlyLineNoXRowAndNamesWithSpaces) {
  const std::string text =
      std::string("PathFileType\t4\t(X/Y/Z)\tt.trc\n") + kKeys +
      "100\t100\t1\t2\tmm\t100\t1\t1\nFrame#\tTime\tknee 1\t\t\t right toe \t\t\n"
      "\t\t\t\t\t\t\t\n1\t0\t1\t2\t3\t4\t5\t6";
  const Trial t = read_ok(text);
  EXPECT_EQ(t.markers, (std::vector<std::string>{"knee 1", "right toe"}));
  EXPECT_EQ(t.num_frames(), 1u);
  EXPECT_EQ(write_ok(t), text);
}

TEST(TrcRead, MisalignedNamesAreTakenInOrder) {
  // opensim-core std_walking2_markers.trc puts names two cells apart.
  const std::string text = std::string("PathFileType\t4\t(X/Y/Z)\ts.trc\n") + kKeys +
                           "250\t250\t1\t2\tmm\t250\t1\t1\nFrame#\tTime\t\tA\t\tB\n"
                           "\t\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n\n1\t0\t1\t2\t3\t4\t5\t6\n";
  const Trial t = read_ok(text);
  EXPECT_EQ(t.markers, (std::vector<std::string>{"A", "B"}));
  EXPECT_TRUE(has_warning(t, "not three columns apart"));
}

TEST(TrcRead, ManyDuplicateNamesStayUniqueWithBoundedWarnings) {
  // 5000 markers all called 'A', plus one already called 'A_3': every name
  // ends up unique and the warnings stop at 20 plus a count.
  std::string names = "Frame#\tTime\tA_3\t\t\t", row = "1\t0\t1\t2\t3";
  for (int m = 0; m < 5000; ++m) {
    names += "A\t\t\t";
    row += "\t1\t2\t3";
  }
  const std::string text = std::string("PathFileType\t4\t(X/Y/Z)\ts.trc\n") + kKeys +
                           "100\t100\t1\t5001\tmm\t100\t1\t1\n" + names + "\n\n" + row + "\n";
  const Trial t = read_ok(text);
  ASSERT_EQ(t.num_markers(), 5001u);
  std::set<std::string> unique(t.markers.begin(), t.markers.end());
  EXPECT_EQ(unique.size(), 5001u);
  EXPECT_EQ(t.markers[1], "A");
  EXPECT_EQ(t.markers[2], "A_2");
  EXPECT_EQ(t.markers[3], "A_4");  // A_3 is taken
  std::size_t renames = 0;
  for (const std::string& w : t.warnings) renames += w.find("duplicate name") != std::string::npos;
  EXPECT_EQ(renames, 20u);
  EXPECT_TRUE(has_warning(t, "4979 more duplicate marker names were renamed"));
}

TEST(TrcRead, AxisLabelNumbersDoNotInventMarkers) {
  // A corrupted axis row ('Y150680', found by fuzzing) covers only the
  // columns it labels: it must not claim 150680 markers.
  const std::string text = std::string("PathFileType\t4\t(X/Y/Z)\ts.trc\n") + kKeys +
                           "250\t250\t1\t2\tmm\t250\t1\t1\nFrame#\tTime\tA\t\t\tB\n"
                           "\t\tX1\tY150680\tZ1\tX2\tY2\tZ2\n\n1\t0\t1\t2\t3\t4\t5\t6\n";
  const Trial t = read_ok(text);
  EXPECT_EQ(t.markers, (std::vector<std::string>{"A", "B"}));
  EXPECT_EQ(t.xyz.size(), 6u);
  // A row of labels without names still gives its markers.
  const std::string unnamed = std::string("PathFileType\t4\t(X/Y/Z)\ts.trc\n") + kKeys +
                              "250\t250\t1\t3\tmm\t250\t1\t1\nFrame#\tTime\n"
                              "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\tX3\tY3\tZ3\n\n1\t0\t1\t2\t3\n";
  EXPECT_EQ(read_ok(unnamed).num_markers(), 3u);
}

TEST(TrcRead, BadRatesGiveZeroWithWarning) {
  for (const char* rate : {"0", "-100", "NaN", "", "abc"}) {
    const std::string values = std::string(rate) + "\t" + rate + "\t1\t2\tmm\t100\t1\t1\n";
    const Trial t = read_ok(two_markers("1\t0\t1\t2\t3\t4\t5\t6\n", values));
    EXPECT_EQ(t.rate, 0) << rate;
    EXPECT_TRUE(has_warning(t, "rate unknown (0)")) << rate;
  }
  const Trial camera =
      read_ok(two_markers("1\t0\t1\t2\t3\t4\t5\t6\n", "0\t250\t1\t2\tmm\t100\t1\t1\n"));
  EXPECT_EQ(camera.rate, 250);
  EXPECT_TRUE(has_warning(camera, "using CameraRate"));
}

TEST(TrcRead, DuplicateNamesAreDisambiguatedWithWarning) {
  const std::string text = std::string("PathFileType\t4\t(X/Y/Z)\td.trc\n") + kKeys +
                           "100\t100\t1\t2\tmm\t100\t1\t1\nFrame#\tTime\tRKNE\t\t\tRKNE\t\t\n"
                           "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n\n1\t0\t1\t2\t3\t4\t5\t6\n";
  const Trial t = read_ok(text);
  EXPECT_EQ(t.markers, (std::vector<std::string>{"RKNE", "RKNE_2"}));
  EXPECT_TRUE(has_warning(t, "duplicate name 'RKNE'"));
  EXPECT_EQ(write_ok(t), text);  // the file's own header is untouched
}

TEST(TrcErrors, MessagesNameLineColumnAndProblem) {
  EXPECT_EQ(error_of(""), "empty file (0 bytes)");
  EXPECT_EQ(error_of("  \n\n"), "empty file: it holds only whitespace");
  EXPECT_EQ(error_of(two_markers("1\t0\t1\t2\t3\t4\t5\t6\n2\t0.01\t1\t2\t3\tabc\t5\t6\n")),
            "line 8, column 6: 'abc' is not a number");
  EXPECT_EQ(error_of(two_markers("1\t0\t1\t2\t3\t4\t5\t6\nx\t0.01\t1\t2\t3\t4\t5\t6\n")),
            "line 8, column 1: 'x' is not a frame number");
  EXPECT_EQ(error_of(two_markers("1\tzero\t1\t2\t3\t4\t5\t6\n")),
            "line 7, column 2: 'zero' is not a time");
  EXPECT_EQ(error_of(two_markers("1\t0\t1\t2\t3\t4\t5\t1.2.3\n")),
            "line 7, column 8: '1.2.3' is not a number");
  EXPECT_EQ(error_of(two_markers("")), "line 7: no data rows after the header");
  EXPECT_NE(error_of("PathFileType\t4\t(X/Y/Z)\tx.trc\nDataRate\n").find("line 3: the header ends"),
            std::string::npos);
  EXPECT_NE(error_of(std::string("PathFileType\t4\n") + kKeys + "100\n1\t0\t1\t2\t3\n")
                .find("line 4: expected the marker-name row starting with 'Frame#'"),
            std::string::npos);
  EXPECT_NE(error_of("PathFileType\t4\nfoo\nbar\nFrame#\tTime\n").find("line 2: expected the"),
            std::string::npos);
  // A file whose tabs became spaces is told so, not that its keys are missing.
  EXPECT_NE(error_of("PathFileType 4 (X/Y/Z) x.trc\nDataRate CameraRate NumFrames NumMarkers "
                     "Units\n100 100 1 1 mm\nFrame# Time A\n X1 Y1 Z1\n\n1 0 1 2 3\n")
                .find("line 2: the cells are separated by spaces; TRC cells are separated by tabs"),
            std::string::npos);
  EXPECT_EQ(error_of(two_markers("1\t0\t1\t2\t3\t4\t5\tinf\n")),
            "line 7, column 8: 'inf' is infinite; a marker coordinate must be a finite number or a "
            "missing value");
  for (const std::string out_of_range : {std::string("1e-400"), std::string("-2.5E+999")})
    EXPECT_EQ(error_of(two_markers("1\t0\t1\t2\t3\t4\t5\t" + out_of_range + "\n")),
              "line 7, column 8: '" + out_of_range +
                  "' is out of the range of a double (too large or too small for any "
                  "coordinate)");
  EXPECT_NE(error_of(two_markers("1\t0\t1\t2\t3\t4\t5\t" + std::string(400, '9') + "\n"))
                .find("' is out of the range of a double"),
            std::string::npos);
  EXPECT_EQ(error_of(two_markers("1\t0\t1\t2\t3\t4\t5\t1e\n")),
            "line 7, column 8: '1e' is not a number");
}

TEST(TrcErrors, RaggedMemoryBombIsRefused) {
  // One very wide row and many short ones must not allocate rows x widest.
  std::string rows = "1\t0";
  for (int i = 0; i < 30000; ++i) rows += "\t1";
  rows += "\n";
  for (int i = 2; i < 60000; ++i) rows += std::to_string(i) + "\t0\n";
  const std::string message = error_of(two_markers(rows));
  EXPECT_NE(message.find("line 7: a row with 10000 markers"), std::string::npos) << message;
}

TEST(TrcErrors, BinaryAndC3d) {
  std::string c3d(512, '\0');
  c3d[0] = 2;
  c3d[1] = 0x50;
  EXPECT_EQ(error_of(c3d),
            "header, byte 1: the parameter section (block 2, byte 513) starts past the end of "
            "the file (512 bytes)");
  EXPECT_EQ(error_of(std::string("PathFileType\0\x01", 14)),
            "not a text file: byte 13 is 0x00 (expected a TRC, C3D, CSV or TSV file)");
}

TEST(TrcWrite, MeasuredCellsKeepTextFilledUseFileDecimalsMissingKeepsText) {
  const std::string text = two_markers(
      "1\t0.000\t1.50000\t2.00000\t3.00000\t4.25000\t5.00000\t6.00000\n"
      "2\t0.010\t  1.10000\t\t\t4.00000\t5.00000\t6.00000\n"
      "3\t0.020\t1.00000\t2.00000\t3.00000\tNaN\tNaN\tNaN\n");
  Trial t = read_ok(text);
  EXPECT_EQ(t.source.decimals, 5);
  t.at(1, 0, 0) = 1.123456789;  // filled
  t.at(1, 0, 1) = 2;
  t.at(1, 0, 2) = -3.5;
  const std::string out = write_ok(t);
  // Unchanged cells keep their text (padding and trailing zeros included); the
  // fill uses the file's 5 decimals but writes only the coordinates the
  // partial triplet lacked: its measured X keeps its text. NaN stays NaN.
  EXPECT_NE(out.find("\n1\t0.000\t1.50000\t2.00000\t3.00000\t4.25000\t5.00000\t6.00000\n"),
            std::string::npos);
  EXPECT_NE(out.find("\n2\t0.010\t  1.10000\t2.00000\t-3.50000\t4.00000\t5.00000\t6.00000\n"),
            std::string::npos);
  EXPECT_NE(out.find("\n3\t0.020\t1.00000\t2.00000\t3.00000\tNaN\tNaN\tNaN\n"), std::string::npos);
  // Un-filling again gives the partially missing row of the input back as it
  // was: its one measured coordinate is not the fill's to delete.
  t.at(1, 0, 0) = t.at(1, 0, 1) = t.at(1, 0, 2) = std::nan("");
  EXPECT_NE(write_ok(t).find("\n2\t0.010\t  1.10000\t\t\t4.00000"), std::string::npos);
}

// A time cell the reader read as missing (a NaN spelling) keeps its text,
// like a missing coordinate: writing an unfilled file changes nothing.
TEST(TrcWrite, MissingTimeCellsKeepTheirSpelling) {
  const std::string text = two_markers(
      "1\tNaN\t1.5\t2\t3\t4\t5\t6\n"
      "2\t-1.#IND\t1.5\t2\t3\t4\t5\t6\n"
      "3\tnan\t1.5\t2\t3\t\t\t\n");
  Trial t = read_ok(text);
  EXPECT_TRUE(std::isnan(t.times[0]));
  EXPECT_TRUE(std::isnan(t.times[1]));
  EXPECT_EQ(write_ok(t), text);
  // and with a fill in those rows, the labels still keep theirs
  t.at(2, 1, 0) = 4, t.at(2, 1, 1) = 5, t.at(2, 1, 2) = 6;
  const std::string out = write_ok(t);
  EXPECT_NE(out.find("\n1\tNaN\t1.5\t"), std::string::npos) << out;
  EXPECT_NE(out.find("\n2\t-1.#IND\t1.5\t"), std::string::npos) << out;
  EXPECT_NE(out.find("\n3\tnan\t1.5\t2\t3\t4"), std::string::npos) << out;
}

TEST(TrcWrite, FilledValuesGetAtLeastMicrometrePrecision) {
  Trial mm = read_ok(two_markers("1\t0\t1.5\t2\t3\t\t5\t\n"));
  mm.at(0, 1, 0) = 4.123456;
  mm.at(0, 1, 1) = 5.25;
  mm.at(0, 1, 2) = 6;
  // y keeps its original "5": it was measured (the triplet is partial).
  EXPECT_NE(write_ok(mm).find("\t1.5\t2\t3\t4.123\t5\t6.000\n"), std::string::npos);
  Trial m = read_ok(two_markers("1\t0\t0.1\t0.2\t0.3\t\t\t\n", "100\t100\t1\t2\tm\t100\t1\t1\n"));
  m.at(0, 1, 0) = 0.123456789;
  m.at(0, 1, 1) = m.at(0, 1, 2) = 0.5;
  EXPECT_NE(write_ok(m).find("\t0.1\t0.2\t0.3\t0.123457\t0.500000\t0.500000\n"), std::string::npos);
  Trial e = read_ok(
      two_markers("1\t0\t-2.73E-01\t7.46E-02\t1.50E+00\t\t\t\n", "100\t100\t1\t2\tm\t100\t1\t1\n"));
  e.at(0, 1, 0) = e.at(0, 1, 1) = e.at(0, 1, 2) = -0.0123456789;
  EXPECT_NE(write_ok(e).find("\t1.50E+00\t-1.234568E-02\t-1.234568E-02\t-1.234568E-02\n"),
            std::string::npos);
}

TEST(TrcWrite, FreshHeaderIsWhatOpenSimReads) {
  Trial t;
  t.markers = {"LASI", "RASI"};
  t.rate = 240;
  t.units = "mm";
  t.frame_numbers = {1, 2};
  t.times = {0, 1.0 / 240};
  t.xyz = {1, 2, 3, std::nan(""), std::nan(""), std::nan(""), 7, 8, 9, 10.5, 11, 12};
  t.source.format = Format::Trc;
  const std::string out = write_ok(t);
  EXPECT_EQ(out,
            "PathFileType\t4\t(X/Y/Z)\tgapless.trc\n"
            "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\t"
            "OrigDataStartFrame\tOrigNumFrames\n"
            "240\t240\t2\t2\tmm\t240\t1\t2\n"
            "Frame#\tTime\tLASI\t\t\tRASI\t\t\n"
            "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n"
            "\n"
            "1\t0\t1.00000\t2.00000\t3.00000\t\t\t\n"
            "2\t0.004166666666666667\t7.00000\t8.00000\t9.00000\t10.50000\t11.00000\t12.00000\n");
  const Trial back = read_ok(out);
  EXPECT_EQ(back.markers, t.markers);
  EXPECT_EQ(back.times, t.times);
  EXPECT_TRUE(back.missing(0, 1));
  EXPECT_EQ(back.at(1, 1, 0), 10.5);
}

TEST(TrialModel, MmPerUnitAndNormalizeMissing) {
  EXPECT_EQ(mm_per_unit("mm"), 1);
  EXPECT_EQ(mm_per_unit(" CM "), 10);
  EXPECT_EQ(mm_per_unit("M"), 1000);
  EXPECT_EQ(mm_per_unit("furlong"), 1);
  EXPECT_EQ(mm_per_unit(""), 1);
  EXPECT_EQ(mm_per_unit("in"), 25.4);
  EXPECT_EQ(mm_per_unit("Inches"), 25.4);
  for (const char* u : {"mm", " MM ", "cm", "m", "inch"}) EXPECT_TRUE(known_units(u)) << u;
  for (const char* u : {"furlong", "", "mmm", "feet", "m m"}) EXPECT_FALSE(known_units(u)) << u;
  // the page's table (web/src/shared/geometry.js; the same list in io-options.test.js)
  for (const auto& [u, mm] : std::vector<std::pair<const char*, double>>{{" Metres ", 1000},
                                                                         {"meters", 1000},
                                                                         {"METER", 1000},
                                                                         {"Centimetres", 10},
                                                                         {"in", 25.4},
                                                                         {"Inches", 25.4},
                                                                         {"millimeter", 1}})
    EXPECT_EQ(mm_per_unit(u), mm) << u;
  // read as mm, and said so
  const Trial feet = read_ok(two_markers("1\t0\t1\t2\t3\t4\t5\t6\n2\t0.01\t1\t2\t3\t4\t5\t6\n",
                                         "100\t100\t2\t2\tfeet\t100\t1\t2\n"));
  EXPECT_EQ(feet.units, "feet");
  EXPECT_TRUE(has_warning(feet, "units 'feet' not recognised (mm, cm, m, in): read as mm"));
  EXPECT_FALSE(has_warning(read_ok(two_markers("1\t0\t1\t2\t3\t4\t5\t6\n")), "not recognised"));
  Trial t;
  t.markers = {"A", "B"};
  t.frame_numbers = {1};
  t.xyz = {1, std::nan(""), 3, 4, 5, 6};
  normalize_missing(t);
  EXPECT_TRUE(std::isnan(t.xyz[0]) && std::isnan(t.xyz[2]));
  EXPECT_EQ(t.xyz[3], 4);
}

}  // namespace
}  // namespace gapless
