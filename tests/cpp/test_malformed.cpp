// The bad-input corpus: malformed files for every text reader (TRC, generic
// CSV, Vicon CSV, Qualisys TSV, Motive CSV), built in code. Each case must
// give an error, or a trial with a warning where tolerance is the documented
// behaviour, whose message says where (line/column or byte) and what is
// wrong; must finish quickly; and must not allocate more than the file's size
// justifies (a global operator new records the largest single request).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "gapless/io.h"

namespace {
// Largest single allocation while `g_tracking` is set. One program-wide
// replacement; it only watches sizes, so other tests are unaffected.
std::size_t g_largest = 0;
bool g_tracking = false;
}  // namespace

void* operator new(std::size_t size) {
  if (g_tracking && size > g_largest) g_largest = size;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace gapless {
namespace {

std::string repeat(const std::string& s, std::size_t n) {
  std::string out;
  out.reserve(s.size() * n);
  for (std::size_t i = 0; i < n; ++i) out += s;
  return out;
}

const std::string kTrcHead =
    "PathFileType\t4\t(X/Y/Z)\tbad.trc\n"
    "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n";
std::string trc(const std::string& values, const std::string& body) {
  return kTrcHead + values + "\nFrame#\tTime\tA\t\t\tB\t\t\n\tX1\tY1\tZ1\tX2\tY2\tZ2\n\n" + body;
}
const std::string kTrcRow = "1\t0\t1\t2\t3\t4\t5\t6\n";

const std::string kVicon = "Trajectories\n100\n,,S:A,,\nFrame,Sub Frame,X,Y,Z\n,,mm,mm,mm\n";

std::string qtm(const std::string& keys, const std::string& body) {
  return "NO_OF_FRAMES\t1\nNO_OF_CAMERAS\t8\nNO_OF_MARKERS\t2\n" + keys +
         "DATA_INCLUDED\t3D\nMARKER_NAMES\tA\tB\n" + body;
}
const std::string kQtmColumns = "Frame\tTime\tA X\tA Y\tA Z\tB X\tB Y\tB Z\n";

const std::string kMotiveMeta = "Format Version,1.23,Export Frame Rate,120,Length Units,Meters";
const std::string kMotiveRows =
    "\n,Type,Rigid Body,Rigid Body,Rigid Body,Marker,Marker,Marker\n"
    ",Name,RB,RB,RB,A,A,A\n,ID,1,1,1,2,2,2\n,,Position,Position,Position,Position,Position,"
    "Position\nFrame,Time (Seconds),X,Y,Z,X,Y,Z\n";
std::string motive(const std::string& body) { return kMotiveMeta + "\n" + kMotiveRows + body; }

struct Case {
  const char* name;
  std::string input;
  bool error;                       // false: a trial with a warning
  std::vector<std::string> expect;  // parts the error (or one warning) must contain
};

std::vector<Case> corpus() {
  const std::string big_claim = "1000000000";
  return {
      // Whole-file problems (any reader).
      {"empty", "", true, {"empty file (0 bytes)"}},
      {"whitespace only", " \n\t\r\n  ", true, {"empty file: it holds only whitespace"}},
      {"a MATLAB .mat file",
       std::string("MATLAB 5.0 MAT-file, Platform: GLNXA64\0\0\0\x01", 42),
       true,
       {"byte 1", "MATLAB .mat file", "export the trial"}},
      {"a ZIP archive", std::string("PK\x03\x04\x14\0\0\0", 8), true, {"byte 1", "ZIP archive"}},
      {"binary junk",
       std::string("\x7f"
                   "ELF\x02\x01\x01\0\0\0",
                   10),
       true,
       {"byte 5", "0x02", "not a text file"}},
      {"NUL after text",
       std::string("1,2,3\n4,5\0"
                   "6\n",
                   12),
       true,
       {"byte 10", "0x00"}},
      // TRC.
      {"trc truncated after PathFileType",
       "PathFileType\t4\t(X/Y/Z)\tbad.trc\n",
       true,
       {"line 2", "header ends early"}},
      {"trc truncated after keys", kTrcHead, true, {"line 3", "header ends early"}},
      {"trc truncated after values",
       kTrcHead + "100\t100\t1\t2\tmm\n",
       true,
       {"line 4", "header ends early"}},
      {"trc no data rows", trc("100\t100\t1\t2\tmm", ""), true, {"line 7", "no data rows"}},
      {"trc no Frame# row",
       kTrcHead + "100\t100\t1\t2\tmm\nTime\tA\n1\t2\n",
       true,
       {"line 4", "'Frame#'"}},
      {"trc no header keys",
       "PathFileType\t4\nfoo\tbar\n1\t2\nFrame#\tTime\n",
       true,
       {"line 2", "header keys"}},
      {"trc non-numeric coordinate",
       trc("100\t100\t1\t2\tmm", "1\t0\t1\tabc\t3\t4\t5\t6\n"),
       true,
       {"line 7, column 4", "'abc' is not a number"}},
      {"trc bad frame number",
       trc("100\t100\t1\t2\tmm", "x1\t0\t1\t2\t3\t4\t5\t6\n"),
       true,
       {"line 7, column 1", "not a frame number"}},
      {"trc bad time",
       trc("100\t100\t1\t2\tmm", "1\tnoon\t1\t2\t3\t4\t5\t6\n"),
       true,
       {"line 7, column 2", "not a time"}},
      {"trc claims 10^9 frames",
       trc("100\t100\t" + big_claim + "\t2\tmm", kTrcRow),
       false,
       {"line 3", "NumFrames says '1000000000'", "1 data rows"}},
      {"trc negative rate",
       trc("-100\t-100\t1\t2\tmm", kTrcRow),
       false,
       {"line 3", "no valid DataRate", "'-100'"}},
      {"trc zero rate", trc("0\t0\t1\t2\tmm", kTrcRow), false, {"line 3", "rate unknown (0)"}},
      {"trc NaN rate", trc("NaN\tnan\t1\t2\tmm", kTrcRow), false, {"line 3", "'NaN'"}},
      {"trc Inf rate", trc("inf\tInfinity\t1\t2\tmm", kTrcRow), false, {"line 3", "'inf'"}},
      {"trc duplicate names",
       kTrcHead + "100\t100\t1\t2\tmm\nFrame#\tTime\tA\t\t\tA\t\t\n\n" + kTrcRow,
       false,
       {"marker 2", "duplicate name 'A'"}},
      {"trc ragged memory bomb",
       trc("100\t100\t1\t2\tmm", "1\t0" + repeat("\t1", 300000) + "\n" + repeat("2\t0\n", 200000)),
       true,
       {"line 7", "far more memory than the file's size justifies"}},
      {"trc data row of 10^6 tabs",
       trc("100\t100\t2\t2\tmm", kTrcRow + repeat("\t", 1000000) + "\n" + kTrcRow),
       false,
       {"line 8", "blank line inside the data"}},
      // Generic CSV.
      {"csv non-numeric", "1,2,3\n4,5,abc\n", true, {"line 2, column 3", "'abc' is not a number"}},
      {"csv too many columns",
       "Frame,A_X,A_Y,A_Z\n1,1,2,3\n2,1,2,3,4\n",
       true,
       {"line 3", "5 columns but the header describes 4"}},
      {"csv header only", "Frame,A_X,A_Y,A_Z\n", true, {"line 2", "no data rows"}},
      {"csv broken triplet",
       "A_X,A_Y,B_X,A_Z\n1,2,3,4\n",
       true,
       {"line 1, column 1", "not part of an X,Y,Z column triplet"}},
      {"csv absurdly long line",
       "Frame,A_X,A_Y,A_Z\n1,1,2,3" + repeat(",5", 1000000) + "\n",
       true,
       {"line 2", "1000004 columns but the header describes 4"}},
      {"csv absurdly long number",
       "1,2," + repeat("9", 2000000) + "\n1,2,3\n",
       true,
       {"line 1, column 3", "...' is out of the range of a double"}},
      // Vicon Nexus CSV.
      {"vicon no Trajectories",
       "Devices\n1000\n,,FP1\n",
       true,
       {"line 1", "no 'Trajectories' section"}},
      {"vicon truncated after title",
       "Trajectories\n100\n",
       true,
       {"line 1", "ends before its rate, names and X/Y/Z rows"}},
      {"vicon bad rate",
       "Trajectories\nfast\n,,S:A\nFrame,Sub Frame,X,Y,Z\n1,0,1,2,3\n",
       true,
       {"line 2, column 1", "'fast' is not a sampling rate"}},
      {"vicon negative rate",
       "Trajectories\n-100\n,,S:A\nFrame,Sub Frame,X,Y,Z\n1,0,1,2,3\n",
       true,
       {"line 2, column 1", "'-100' is not a sampling rate"}},
      {"vicon zero rate",
       "Trajectories\n0\n,,S:A\nFrame,Sub Frame,X,Y,Z\n1,0,1,2,3\n",
       true,
       {"line 2, column 1", "'0' is not a sampling rate"}},
      {"vicon NaN rate",
       "Trajectories\nNaN\n,,S:A\nFrame,Sub Frame,X,Y,Z\n1,0,1,2,3\n",
       true,
       {"line 2, column 1", "'NaN' is not a sampling rate"}},
      {"vicon truncated after units", kVicon, true, {"line 6", "no data rows"}},
      {"vicon non-numeric", kVicon + "1,0,1,2,x\n", true, {"line 6, column 5", "'x'"}},
      {"vicon too many columns",
       kVicon + "1,0,1,2,3,4\n",
       true,
       {"line 6", "6 columns but the header describes 5"}},
      // Qualisys TSV.
      {"qtm truncated after NO_OF_FRAMES",
       "NO_OF_FRAMES\t10\n",
       true,
       {"line 2", "ends after the header (NO_OF_FRAMES)", "no data rows"}},
      {"qtm truncated after MARKER_NAMES",
       qtm("FREQUENCY\t100\n", ""),
       true,
       {"line 7", "(MARKER_NAMES)"}},
      {"qtm truncated after column header",
       qtm("FREQUENCY\t100\n", kQtmColumns),
       true,
       {"line 8", "no data rows"}},
      {"qtm wrong column count",
       qtm("FREQUENCY\t100\n", "1\t2\t3\t4\t5\t6\t7\n"),
       true,
       {"line 7", "7 columns", "need 6", "or 8 (with Frame and Time)"}},
      {"qtm row longer than header",
       qtm("FREQUENCY\t100\n", kQtmColumns + "1\t0\t1\t2\t3\t4\t5\t6\t7\n"),
       true,
       {"line 8", "9 columns but the header describes 8"}},
      {"qtm data row of 10^6 tabs",
       qtm("FREQUENCY\t100\n", kQtmColumns + "1\t0" + repeat("\t", 1000000) + "5\n"),
       true,
       {"line 8", "1000002 columns but the header describes 8"}},
      {"qtm non-numeric",
       qtm("FREQUENCY\t100\n", kQtmColumns + "1\t0\t1\tx1\t3\t4\t5\t6\n"),
       true,
       {"line 8, column 4", "'x1' is not a number"}},
      {"qtm bad frame",
       qtm("FREQUENCY\t100\n", kQtmColumns + "one\t0\t1\t2\t3\t4\t5\t6\n"),
       true,
       {"line 8, column 1", "not a frame number"}},
      {"qtm 2D data",
       "NO_OF_FRAMES\t1\nDATA_INCLUDED\t2D\nMARKER_NAMES\tA\n1\t2\n",
       true,
       {"line 2, column 2", "'2D' is not 3D"}},
      {"qtm broken column header",
       qtm("FREQUENCY\t100\n", "Frame\tTime\tA X\tA Y\tB Z\tB X\n1\t0\t1\t2\t3\t4\n"),
       true,
       {"line 7, column 3", "'A X' is not part of an X, Y, Z column triplet"}},
      {"qtm names disagree with columns",
       qtm("FREQUENCY\t100\n", "Frame\tTime\tA X\tA Y\tA Z\n1\t0\t1\t2\t3\n"),
       true,
       {"line 7", "1 marker triplets but MARKER_NAMES (line 6) names 2"}},
      {"qtm claims 10^9 frames",
       "NO_OF_FRAMES\t" + big_claim + "\nMARKER_NAMES\tA\n1\t2\t3\n",
       false,
       {"line 1", "NO_OF_FRAMES says '1000000000'", "1 data rows"}},
      {"qtm claims 10^9 markers, no names",
       "NO_OF_FRAMES\t1\nNO_OF_MARKERS\t" + big_claim + "\n1\t2\t3\n",
       true,
       {"line 3", "NO_OF_MARKERS says '1000000000'", "far too short"}},
      {"qtm negative frequency",
       qtm("FREQUENCY\t-100\n", kQtmColumns + "1\t0\t1\t2\t3\t4\t5\t6\n"),
       false,
       {"line 4, column 2", "'-100' is not a valid FREQUENCY"}},
      {"qtm zero frequency",
       qtm("FREQUENCY\t0\n", kQtmColumns + "1\t0\t1\t2\t3\t4\t5\t6\n"),
       false,
       {"line 4, column 2", "'0' is not a valid FREQUENCY"}},
      {"qtm NaN frequency",
       qtm("FREQUENCY\tNaN\n", kQtmColumns + "1\t0\t1\t2\t3\t4\t5\t6\n"),
       false,
       {"line 4, column 2", "'NaN' is not a valid FREQUENCY"}},
      {"qtm Inf frequency",
       qtm("FREQUENCY\tinf\n", kQtmColumns + "1\t0\t1\t2\t3\t4\t5\t6\n"),
       false,
       {"line 4, column 2", "'inf' is not a valid FREQUENCY"}},
      {"qtm duplicate names",
       "NO_OF_FRAMES\t1\nMARKER_NAMES\tA\tA\n1\t2\t3\t4\t5\t6\n",
       false,
       {"marker 2", "duplicate name 'A'"}},
      {"qtm no marker names at all",
       "NO_OF_FRAMES\t1\nFREQUENCY\t100\n1\t2\t3\n",
       true,
       {"line 3", "no MARKER_NAMES, NO_OF_MARKERS or column header"}},
      // Motive CSV.
      {"motive truncated after metadata",
       kMotiveMeta + "\n",
       true,
       {"line 2", "header ends before the 'Frame,Time (Seconds)"}},
      {"motive truncated after ID row",
       kMotiveMeta + "\n\n,Type,Marker,Marker,Marker\n,Name,A,A,A\n,ID,1,1,1\n",
       true,
       {"line 6", "header ends before"}},
      {"motive no Type row",
       kMotiveMeta + "\n\n,Name,A,A,A\n,,Position,Position,Position\nFrame,Time,X,Y,Z\n0,0,1,2,3\n",
       true,
       {"line 5", "no ',Type,...' row"}},
      {"motive truncated after Frame row", motive(""), true, {"line 8", "no data rows"}},
      {"motive rigid bodies only",
       kMotiveMeta + "\n\n,Type,Rigid Body,Rigid Body,Rigid Body\n,Name,RB,RB,RB\n"
                     ",,Position,Position,Position\nFrame,Time (Seconds),X,Y,Z\n0,0,1,2,3\n",
       true,
       {"line 3", "no Marker position columns"}},
      {"motive non-numeric marker",
       motive("0,0,1,2,3,4,abc,6\n"),
       true,
       {"line 8, column 7", "'abc' is not a number"}},
      {"motive bad frame",
       motive("zero,0,1,2,3,4,5,6\n"),
       true,
       {"line 8, column 1", "not a frame number"}},
      {"motive row too long",
       motive("0,0,1,2,3,4,5,6,7\n"),
       true,
       {"line 8", "9 columns but the header describes 8"}},
      {"motive broken triplet",
       kMotiveMeta + "\n\n,Type,Marker,Marker,Marker\n,Name,A,A,B\n,,Position,Position,Position\n"
                     "Frame,Time (Seconds),X,Y,Z\n0,0,1,2,3\n",
       true,
       {"line 6, column 3", "'X' is not the X of an X, Y, Z position triplet"}},
      {"motive unsupported units",
       "Format Version,1.23,Length Units,Furlongs\n" + kMotiveRows + "0,0,1,2,3,4,5,6\n",
       true,
       {"line 1, column 4", "'Furlongs' is not a supported Length Units"}},
      {"motive negative rate",
       "Format Version,1.23,Export Frame Rate,-120\n" + kMotiveRows + "0,0,1,2,3,4,5,6\n",
       false,
       {"line 1, column 4", "'-120' is not a valid Export Frame Rate"}},
      {"motive NaN rate",
       "Format Version,1.23,Export Frame Rate,NaN\n" + kMotiveRows + "0,0,1,2,3,4,5,6\n",
       false,
       {"line 1, column 4", "'NaN' is not a valid Export Frame Rate"}},
      {"motive claims 10^9 frames",
       "Format Version,1.23,Total Exported Frames," + big_claim + "\n" + kMotiveRows +
           "0,0,1,2,3,4,5,6\n",
       false,
       {"line 1, column 4", "Total Exported Frames says '1000000000'"}},
      {"motive junk header row",
       kMotiveMeta + "\n\ngarbage,Type,Marker\n",
       true,
       {"line 3, column 1", "'garbage' is not a Motive header row"}},
      {"motive header that never ends",
       kMotiveMeta + "\n" + repeat(",Type,Marker\n", 40),
       true,
       {"line 25", "header ends before"}},
      {"motive duplicate names",
       kMotiveMeta + "\n\n,Type,Marker,Marker,Marker,Marker,Marker,Marker\n,Name,A,A,A,A,A,A\n"
                     ",,Position,Position,Position,Position,Position,Position\n"
                     "Frame,Time (Seconds),X,Y,Z,X,Y,Z\n0,0,1,2,3,4,5,6\n",
       false,
       {"marker 2", "duplicate name 'A'"}},
  };
}

TEST(Malformed, EveryCaseSaysWhereAndWhatQuicklyAndWithinTheFilesMemory) {
  const std::vector<Case> cases = corpus();
  EXPECT_GE(cases.size(), 30u);
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    g_largest = 0;
    g_tracking = true;
    const auto start = std::chrono::steady_clock::now();
    Result<Trial> r = read_trial(c.input);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    g_tracking = false;
    // A hang guard, not a speed target: every case is at most a few MB and
    // reads in milliseconds; only a hang or a quadratic blow-up takes 10 s.
    EXPECT_LT(seconds, 10.0);
    // A line index costs 16 bytes a line and may double while growing; the
    // trial is bounded by reader::check_size (4 cells a byte plus 1 Mi).
    const std::size_t allowed = 64 * c.input.size() + (9u << 20);
    EXPECT_LE(g_largest, allowed) << "largest allocation " << g_largest;
    if (c.error) {
      ASSERT_FALSE(r.ok()) << "read should fail";
      for (const std::string& part : c.expect)
        EXPECT_NE(r.error().find(part), std::string::npos) << r.error() << "\n  lacks: " << part;
      continue;
    }
    ASSERT_TRUE(r.ok()) << r.error();
    bool found = false;
    for (const std::string& w : r->warnings) {
      bool all = true;
      for (const std::string& part : c.expect) all = all && w.find(part) != std::string::npos;
      found = found || all;
    }
    std::string warnings;
    for (const std::string& w : r->warnings) warnings += "\n  " + w;
    EXPECT_TRUE(found) << "no warning has all of the expected parts; warnings:" << warnings;
  }
}

TEST(Malformed, HugeClaimsInTinyFilesAllocateNothingLikeTheClaim) {
  // 100-byte files claiming 10^9 frames or markers: the reader must not
  // reserve for the claim (10^9 frames x 2 markers x 3 doubles = 48 GB).
  const std::vector<std::string> tiny = {
      trc("100\t100\t1000000000\t2\tmm", kTrcRow),
      "NO_OF_FRAMES\t1000000000\nMARKER_NAMES\tA\n1\t2\t3\n",
      "NO_OF_FRAMES\t1\nNO_OF_MARKERS\t1000000000\n1\t2\t3\n",
      "Format Version,1.23,Total Exported Frames,1000000000\n" + kMotiveRows + "0,0,1,2,3,4,5,6\n",
  };
  for (const std::string& input : tiny) {
    g_largest = 0;
    g_tracking = true;
    Result<Trial> r = read_trial(input);
    g_tracking = false;
    EXPECT_LT(g_largest, 4096u) << input.substr(0, 60) << (r.ok() ? "" : r.error());
  }
}

}  // namespace
}  // namespace gapless
