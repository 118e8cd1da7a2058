// CSV reader/writer on small generated files: headerless, named columns,
// names over an X/Y/Z row, Vicon Nexus exports, errors, and the writer.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "gapless/io.h"
#include "io_helpers.h"

namespace gapless {
namespace {

bool has_warning(const Trial& t, const std::string& part) {
  for (const std::string& w : t.warnings)
    if (w.find(part) != std::string::npos) return true;
  return false;
}

const char* kVicon =
    "Trajectories,,,,,,,\r\n"
    "100,,,,,,,\r\n"
    ",,Sub:LASI,,,Sub:RASI,,\r\n"
    "Frame,Sub Frame,X,Y,Z,X,Y,Z\r\n"
    ",,mm,mm,mm,mm,mm,mm\r\n"
    "1,0,1.5,2.5,3.5,,,\r\n"
    "2,0,1.25,2.5,3.5,4,5,6\r\n"
    "\r\n"
    "Devices\r\n"
    "1000\r\n"
    ",,Force Plate 1\r\n";

TEST(CsvRead, HeaderlessNumbers) {
  const std::string text = "1.5,2,3,4,5,6\n1.25,2,3,NaN,NaN,NaN\n1,2,3,4,5,NaN\n";
  const Trial t = read_ok(text);
  EXPECT_EQ(t.source.format, Format::Csv);
  EXPECT_EQ(t.markers, (std::vector<std::string>{"M1", "M2"}));
  EXPECT_EQ(t.frame_numbers, (std::vector<double>{1, 2, 3}));
  EXPECT_TRUE(t.times.empty());
  EXPECT_EQ(t.rate, 0);
  EXPECT_EQ(t.units, "mm");
  EXPECT_TRUE(has_warning(t, "no units in the file; assuming mm"));
  EXPECT_TRUE(has_warning(t, "rate unknown (0)"));
  EXPECT_EQ(t.at(1, 0, 0), 1.25);
  EXPECT_TRUE(t.missing(1, 1));
  EXPECT_TRUE(t.missing(2, 1));
  EXPECT_TRUE(std::isnan(t.at(2, 1, 0)));  // normalized
  EXPECT_EQ(t.source.missing_text, "NaN");
  // Unchanged: identical bytes. The partly missing marker of row 3 is missing
  // in the trial, but its measured coordinates keep their text in the file.
  EXPECT_EQ(write_ok(t), text);
}

TEST(CsvRead, HeaderlessFrameAndTimeColumnsAreNotCoordinates) {
  // QTM or Motive with the header switched off: frame, time, then triplets.
  const std::string text =
      "1,0.00833,-84.8,235.2,956.3,,,\n2,0.01667,-84.7,235.3,956.4,158,249.7,959.6\n"
      "3,0.025,-84.6,235.4,956.5,158.1,249.8,959.7\n";
  Trial t = read_ok(text);
  EXPECT_EQ(t.num_markers(), 2u);
  EXPECT_EQ(t.frame_numbers, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(t.times, (std::vector<double>{0.00833, 0.01667, 0.025}));
  EXPECT_EQ(t.at(0, 0, 0), -84.8);
  EXPECT_TRUE(t.missing(0, 1));
  EXPECT_TRUE(has_warning(t, "column 1 is read as frame numbers and column 2 as times"));
  EXPECT_EQ(write_ok(t), text);
  // A time column alone (three rows or more, evenly spaced to the text's rounding).
  const Trial timed = read_ok("0.000,1,2,3\n0.008,1,2,3\n0.017,1,2,3\n0.025,1,2,3\n");
  EXPECT_EQ(timed.num_markers(), 1u);
  EXPECT_EQ(timed.times.size(), 4u);
  // Coordinates that merely increase are coordinates.
  const Trial moving = read_ok("1,2,3\n2.5,2,3\n3.1,2,3\n");
  EXPECT_EQ(moving.num_markers(), 1u);
  EXPECT_TRUE(moving.times.empty());
  EXPECT_EQ(moving.at(2, 0, 0), 3.1);
}

TEST(CsvRead, HeaderlessWidthThatIsNotTripletsIsRefused) {
  // A frame column and 7 values: reading on would shift every triplet.
  const std::string e = error_of(
      "1,-84.8,235.2,956.3,NaN,NaN,NaN,-24.6\n2,-84.7,235.3,956.4,158.0,249.7,959.6,-24.5\n"
      "3,-84.6,235.4,956.5,158.1,249.8,959.7,-24.4\n");
  EXPECT_NE(e.find("line 1: 8 coordinate columns is not a multiple of 3"), std::string::npos) << e;
  EXPECT_NE(error_of("1.5,2,3,4\n1,2,3,4\n").find("4 coordinate columns is not a multiple of 3"),
            std::string::npos);
}

TEST(CsvRead, HeaderlessEvenCoordinatesStayCoordinates) {
  // An evenly moving first coordinate is not a clock when the rest would
  // not be triplets, nor when it is written without decimals.
  const Trial a = read_ok("10,5,7,1,2,3\n20,5,7,1,2,3\n30,5,7,,,\n40,5,7,1,2,3\n");
  EXPECT_EQ(a.num_markers(), 2u);
  EXPECT_TRUE(a.missing(2, 1));
  EXPECT_EQ(a.at(3, 0, 0), 40);
  const Trial b = read_ok("1.5,5,7\n2.5,5,7\n3.5,5,7\n4.5,5,7\n");
  EXPECT_EQ(b.num_markers(), 1u);
  EXPECT_TRUE(b.times.empty());
}

TEST(CsvRead, TabDelimitedNexusWithAnUnpaddedTitle) {
  const std::string text =
      "Trajectories\n100\n\t\tS:A\t\t\tS:B\t\t\nFrame\tSub Frame\tX\tY\tZ\tX\tY\tZ\n"
      "\t\tmm\tmm\tmm\tmm\tmm\tmm\n1\t0\t1\t2\t3\t4\t5\t6\n2\t0\t1\t2\t3\t\t\t\n";
  const Trial t = read_ok(text);
  EXPECT_EQ(t.markers, (std::vector<std::string>{"S:A", "S:B"}));
  EXPECT_EQ(t.rate, 100);
  EXPECT_TRUE(t.missing(1, 1));
  EXPECT_EQ(write_ok(t), text);
}

TEST(CsvRead, NamedColumnsWithFrameAndTime) {
  const std::string text =
      "Frame,Time,LASI_X,LASI_Y,LASI_Z,R ASI_X,R ASI_Y,R ASI_Z\n"
      "10,0.00,1,2,3,4,5,6\n11,0.01,1,2,3,,,\n12,0.02,1,2,3,4,5,6\n";
  const Trial t = read_ok(text);
  EXPECT_EQ(t.markers, (std::vector<std::string>{"LASI", "R ASI"}));
  EXPECT_EQ(t.frame_numbers, (std::vector<double>{10, 11, 12}));
  EXPECT_EQ(t.times, (std::vector<double>{0, 0.01, 0.02}));
  EXPECT_DOUBLE_EQ(t.rate, 100);
  EXPECT_TRUE(has_warning(t, "derived from the time column"));
  EXPECT_TRUE(t.missing(1, 1));
  EXPECT_EQ(write_ok(t), text);
}

TEST(CsvRead, NamesOverAxisRow) {
  const std::string text =
      "Frame,Time,LASI,,,,,,RASI,,\n,,X,Y,Z,X,Y,Z,X,Y,Z\n"
      "1,0,1,2,3,4,5,6,7,8,9\n";
  const Trial t = read_ok(text);
  EXPECT_EQ(t.markers, (std::vector<std::string>{"LASI", "Unnamed_2", "RASI"}));
  EXPECT_TRUE(has_warning(t, "1 marker(s) have no name in the file, named Unnamed_N by position: "
                             "marker(s) 2"));
  EXPECT_EQ(t.source.frame_column, 0);
  EXPECT_EQ(t.source.time_column, 1);
  EXPECT_EQ(t.at(0, 2, 2), 9);
  EXPECT_EQ(write_ok(t), text);
}

TEST(CsvRead, ViconNexusExportKeepsOtherSections) {
  const Trial t = read_ok(kVicon);
  EXPECT_EQ(t.markers, (std::vector<std::string>{"Sub:LASI", "Sub:RASI"}));
  EXPECT_EQ(t.rate, 100);
  EXPECT_EQ(t.units, "mm");
  EXPECT_TRUE(t.times.empty());  // "Sub Frame" is not a time
  EXPECT_EQ(t.frame_numbers, (std::vector<double>{1, 2}));
  EXPECT_TRUE(t.missing(0, 1));
  EXPECT_EQ(t.at(1, 0, 0), 1.25);
  EXPECT_EQ(t.source.line_ending, "\r\n");
  EXPECT_EQ(t.source.trailer_lines.size(), 4u);
  EXPECT_EQ(t.source.trailer_lines[1], "Devices");
  EXPECT_EQ(write_ok(t), kVicon);
}

// Excel's "CSV UTF-8" starts the file with a byte-order mark: not part of the
// first cell. A Vicon export and a headerless file were refused with it.
TEST(CsvRead, AByteOrderMarkIsNotPartOfTheFirstCellAndIsWrittenBack) {
  const std::string bom = "\xEF\xBB\xBF";
  const Trial vicon = read_ok(bom + kVicon);
  EXPECT_EQ(vicon.markers, (std::vector<std::string>{"Sub:LASI", "Sub:RASI"}));
  EXPECT_EQ(vicon.rate, 100);
  EXPECT_TRUE(vicon.missing(0, 1));
  EXPECT_EQ(write_ok(vicon), bom + kVicon);
  const std::string headerless = bom + "10.5,2,3,4,5,6\n11,2,3,,,\n";
  Trial t = read_ok(headerless);
  EXPECT_EQ(t.markers, (std::vector<std::string>{"M1", "M2"}));
  EXPECT_EQ(t.at(0, 0, 0), 10.5);
  EXPECT_EQ(write_ok(t), headerless);
  t.at(1, 1, 0) = 4, t.at(1, 1, 1) = 5, t.at(1, 1, 2) = 6;  // filled
  EXPECT_EQ(write_ok(t).substr(0, 18), bom + "10.5,2,3,4,5,6\n");
  const std::string named = bom + "Frame,Time,A_X,A_Y,A_Z\n1,0,1,2,3\n2,0.01,1,2,3\n";
  const Trial n = read_ok(named);
  EXPECT_EQ(n.markers, (std::vector<std::string>{"A"}));
  EXPECT_EQ(n.frame_numbers, (std::vector<double>{1, 2}));
  EXPECT_EQ(write_ok(n), named);
  // written as another format, no mark
  EXPECT_EQ(write_trial_as(n, Format::Trc)->substr(0, 12), "PathFileType");
}

TEST(CsvRead, ViconDevicesSectionBeforeTrajectories) {
  const std::string text = std::string("Devices\n1000\n,,FP1\nFrame,Sub Frame,Fx\n,,N\n1,0,5\n\n") +
                           "Trajectories\n100\n,,S:A,,\nFrame,Sub Frame,X,Y,Z\n,,mm,mm,mm\n"
                           "1,0,1,2,3\n";
  const Trial t = read_ok(text);
  EXPECT_EQ(t.markers, std::vector<std::string>{"S:A"});
  EXPECT_EQ(t.source.header_lines.size(), 12u);
  EXPECT_EQ(write_ok(t), text);
}

// Nexus with velocity (X') and acceleration (X'') columns after each
// marker's positions; S:B is missing in frame 2, derivatives too.
const char* kViconDerivatives =
    "Trajectories,,,,,,,,,,,,,,,,,,,\n"
    "100,,,,,,,,,,,,,,,,,,,\n"
    ",,S:A,,,,,,,,,S:B,,,,,,,,\n"
    "Frame,Sub Frame,X,Y,Z,X',Y',Z',X'',Y'',Z'',X,Y,Z,X',Y',Z',X'',Y'',Z''\n"
    ",,mm,mm,mm,mm/s,mm/s,mm/s,mm/s^2,mm/s^2,mm/s^2,mm,mm,mm,mm/s,mm/s,mm/s,mm/s^2,mm/s^2,"
    "mm/s^2\n"
    "1,0,1.5,2.5,3.5,10,20,30,0.5,0.25,0.125,4,5,6,40,50,60,1,2,3\n"
    "2,0,1.6,2.6,3.6,10,20,30,0.5,0.25,0.125,,,,,,,,,\n"
    "3,0,1.7,2.7,3.7,10,20,30,0.5,0.25,0.125,4.2,5.2,6.2,40,50,60,1,2,3\n";

TEST(CsvRead, ViconVelocityAndAccelerationColumnsAreKeptNotRead) {
  const Trial t = read_ok(kViconDerivatives);
  EXPECT_EQ(t.markers, (std::vector<std::string>{"S:A", "S:B"}));
  EXPECT_EQ(t.units, "mm");
  EXPECT_EQ(t.rate, 100);
  EXPECT_EQ(t.frame_numbers, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(t.source.coord_columns, (std::vector<int>{2, 3, 4, 11, 12, 13}));
  EXPECT_EQ(t.at(0, 0, 2), 3.5);
  EXPECT_EQ(t.at(0, 1, 0), 4);
  EXPECT_EQ(t.at(2, 1, 2), 6.2);
  EXPECT_FALSE(t.missing(1, 0));
  EXPECT_TRUE(t.missing(1, 1));
  std::size_t missing = 0;
  for (std::size_t f = 0; f < t.num_frames(); ++f)
    for (std::size_t m = 0; m < t.num_markers(); ++m) missing += t.missing(f, m) ? 1 : 0;
  EXPECT_EQ(missing, 1u);
  EXPECT_TRUE(has_warning(t,
                          "line 4: 12 velocity/acceleration columns (X', X'', ...) are kept "
                          "as exported and are not recomputed for filled samples"));
  EXPECT_EQ(write_ok(t), kViconDerivatives);

  // Filled: only the gap's position cells change; its derivatives stay empty.
  Trial filled = t;
  filled.at(1, 1, 0) = 4.1;
  filled.at(1, 1, 1) = 5.1;
  filled.at(1, 1, 2) = 6.1;
  std::string expected = kViconDerivatives;
  const std::string gap_row = "2,0,1.6,2.6,3.6,10,20,30,0.5,0.25,0.125,,,,,,,,,\n";
  expected.replace(expected.find(gap_row), gap_row.size(),
                   "2,0,1.6,2.6,3.6,10,20,30,0.5,0.25,0.125,4.100,5.100,6.100,,,,,,\n");
  EXPECT_EQ(write_ok(filled), expected);
}

TEST(CsvRead, ViconDerivativeColumnsInOtherShapes) {
  // Velocities only, in metres: the positions' unit is the trial's.
  const Trial v = read_ok(
      "Trajectories\n100\n,,S:A,,,,,,S:B,,,,,\nFrame,Sub Frame,X,Y,Z,X',Y',Z',X,Y,Z,X',Y',Z'\n"
      ",,m,m,m,m/s,m/s,m/s,m,m,m,m/s,m/s,m/s\n1,0,1,2,3,0.1,0.2,0.3,4,5,6,0.4,0.5,0.6\n"
      "2,0,1.1,2.1,3.1,0.1,0.2,0.3,,,,,,\n");
  EXPECT_EQ(v.markers, (std::vector<std::string>{"S:A", "S:B"}));
  EXPECT_EQ(v.units, "m");
  EXPECT_EQ(v.at(0, 1, 2), 6);
  EXPECT_TRUE(v.missing(1, 1));
  // No units row at all (was read as one marker).
  const std::string bare =
      "Trajectories\n100\n,,S:A,,,,,,S:B,,,,,\nFrame,Sub Frame,X,Y,Z,X',Y',Z',X,Y,Z,X',Y',Z'\n"
      "1,0,1,2,3,0.1,0.2,0.3,4,5,6,0.4,0.5,0.6\n2,0,1.1,2.1,3.1,0.1,0.2,0.3,,,,,,\n";
  const Trial b = read_ok(bare);
  EXPECT_EQ(b.markers, (std::vector<std::string>{"S:A", "S:B"}));
  EXPECT_EQ(b.at(0, 1, 0), 4);
  EXPECT_TRUE(has_warning(b, "no units in the file; assuming mm"));
  EXPECT_EQ(write_ok(b), bare);
  // A marker with derivatives but no positions cannot be read as one.
  EXPECT_EQ(error_of("Trajectories\n100\n,,S:A,,,S:B,,\nFrame,Sub Frame,X,Y,Z,X',Y',Z'\n"
                     "1,0,1,2,3,0.1,0.2,0.3\n"),
            "line 4, column 6: 'X'' starts marker 'S:B' without its X, Y, Z positions (only "
            "velocity or acceleration exported?)");
}

TEST(CsvErrors, MessagesNameLineColumnAndProblem) {
  EXPECT_EQ(error_of(""), "empty file (0 bytes)");
  EXPECT_EQ(error_of("1,2,3\n4,5,abc\n"), "line 2, column 3: 'abc' is not a number");
  EXPECT_EQ(error_of("Frame,A_X,A_Y,A_Z\n1,1,2,3\n2,1,2,3,4\n"),
            "line 3: 5 columns but the header describes 4 (more coordinates than named markers)");
  EXPECT_EQ(error_of("Frame,A_X,A_Y,A_Z\n"), "line 2: no data rows");
  EXPECT_EQ(error_of("Frame,A_X,A_Y,A_Z\nx,1,2,3\n"),
            "line 2, column 1: 'x' is not a frame number");
  EXPECT_EQ(error_of("A_X,A_Y,B_X,A_Z\n1,2,3,4\n"),
            "line 1, column 1: 'A_X' is not part of an X,Y,Z column triplet of one marker");
  EXPECT_EQ(error_of("foo,bar\nbaz,qux\n1,2\n"),
            "line 2: expected an X/Y/Z row under the marker names (or names like LASI_X)");
  EXPECT_EQ(error_of("Devices\n1000\n,,FP1\n"),
            "line 1: 'Devices' section found but no 'Trajectories' section (Vicon export "
            "without marker trajectories?)");
  EXPECT_EQ(error_of("Trajectories\nfast\n,,A\nFrame,Sub Frame,X,Y,Z\n1,0,1,2,3\n"),
            "line 2, column 1: 'fast' is not a sampling rate");
}

TEST(CsvRead, DetectionIsByContentNotExtension) {
  // What mogapfill's gait-raw.c3d really holds.
  EXPECT_EQ(read_ok("-479.8,525.85,953.93\n-454.11,525.18,949.43\n").num_markers(), 1u);
  std::string junk("1,2,3\n\x01\x02\x03", 9);
  EXPECT_EQ(error_of(junk),
            "not a text file: byte 7 is 0x01 (expected a TRC, C3D, CSV or TSV file)");
}

TEST(CsvWrite, FilledValuesAndMissingSpelling) {
  Trial t = read_ok(kVicon);
  EXPECT_EQ(t.source.missing_text, "");
  t.at(0, 1, 0) = 4.0;  // filled: the file writes 2 decimals at most -> at least 3
  t.at(0, 1, 1) = 5.123456;
  t.at(0, 1, 2) = 6.5;
  t.at(1, 0, 0) = std::nan("");  // un-measured: written as the file's empty field
  t.at(1, 0, 1) = t.at(1, 0, 2) = std::nan("");
  const std::string out = write_ok(t);
  EXPECT_NE(out.find("\r\n1,0,1.5,2.5,3.5,4.000,5.123,6.500\r\n"), std::string::npos) << out;
  EXPECT_NE(out.find("\r\n2,0,,,,4,5,6\r\n"), std::string::npos) << out;

  Trial h = read_ok("1.5,2,3\nNaN,NaN,NaN\n");
  h.at(1, 0, 0) = 1.25;
  h.at(1, 0, 1) = h.at(1, 0, 2) = 2;
  EXPECT_EQ(write_ok(h), "1.5,2,3\n1.250,2.000,2.000\n");
}

TEST(CsvWrite, TrialFromTrcGetsFreshHeader) {
  Trial t;
  t.markers = {"A", "B"};
  t.frame_numbers = {1, 2};
  t.rate = 50;
  t.xyz = {1, 2, 3, 4, 5, 6, 7, 8, 9, std::nan(""), std::nan(""), std::nan("")};
  t.source.format = Format::Csv;
  const std::string out = write_ok(t);
  EXPECT_EQ(out,
            "Frame,Time,A_X,A_Y,A_Z,B_X,B_Y,B_Z\n"
            "1,0,1.00000,2.00000,3.00000,4.00000,5.00000,6.00000\n"
            "2,0.02,7.00000,8.00000,9.00000,,,\n");
  const Trial back = read_ok(out);
  EXPECT_EQ(back.markers, t.markers);
  EXPECT_EQ(back.rate, 50);
  EXPECT_TRUE(back.missing(1, 1));

  // A TRC-sourced trial written as CSV keeps its cells' text.
  Result<Trial> trc = read_trial(
      "PathFileType\t4\t(X/Y/Z)\tx.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n"
      "100\t100\t1\t1\tmm\nFrame#\tTime\tA\t\t\n\t\tX1\tY1\tZ1\n\n1\t0.00\t1.10\t2.20\t3.30\n");
  ASSERT_TRUE(trc.ok()) << trc.error();
  EXPECT_EQ(write_csv(*trc).value(), "Frame,Time,A_X,A_Y,A_Z\n1,0.00,1.10,2.20,3.30\n");
}

}  // namespace
}  // namespace gapless
