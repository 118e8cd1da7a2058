// The gapless command line: exact spellings, exit codes, messages, outputs.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli_run.h"
#include "gapless/io.h"
#include "synthetic.h"
#include "test_data.h"

namespace gapless {
namespace {

using testing::Cli;
using testing::CliRun;
using testing::run_cli;

TEST_F(Cli, InfoJsonHasTheDocumentedKeys) {
  const std::string in = gapped_trc();
  CliRun r = run_cli("info " + in + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* key :
       {"\"markers\":[\"M1\"", "\"frames\":300", "\"rate\":100", "\"units\":\"mm\"", "\"gaps\":["})
    EXPECT_NE(r.out.find(key), std::string::npos) << key << " in " << r.out;
  EXPECT_NE(r.out.find("{\"marker\":\"M3\",\"start\":100,\"end\":140,\"first_frame\":101,\"last_frame\":141}"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("{\"marker\":\"M6\",\"start\":250,\"end\":299,\"first_frame\":251,\"last_frame\":300}"), std::string::npos)
      << r.out;
}

TEST_F(Cli, FillWritesTheInputFormatAndKeepsMeasuredSamples) {
  const std::string in = gapped_trc(), out = tmp_ + "/out.trc";
  CliRun r = run_cli("fill " + in + " -o " + out + " --report " + tmp_ + "/report.json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("2 of 2 gaps filled"), std::string::npos) << r.out;
  Result<Trial> before = read_trial(testing::read_file(in));
  Result<Trial> after = read_trial(testing::read_file(out));
  ASSERT_TRUE(before.ok() && after.ok());
  EXPECT_EQ(after->markers, before->markers);
  for (size_t i = 0; i < before->xyz.size(); ++i) {
    if (std::isnan(before->xyz[i]))
      EXPECT_TRUE(std::isfinite(after->xyz[i]));
    else
      ASSERT_EQ(before->xyz[i], after->xyz[i]);
  }
  const std::string report = testing::read_file(tmp_ + "/report.json");
  EXPECT_NE(report.find("\"status\":\"filled\""), std::string::npos) << report;
}

TEST_F(Cli, UnfillableGapsExitThreeAndSayWhy) {
  const std::string in = gapped_trc(), out = tmp_ + "/out.trc";
  CliRun r = run_cli("fill " + in + " -o " + out + " --method spline");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("not filled: needs data on both sides"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 of 2 gaps filled"), std::string::npos) << r.out;
}

TEST_F(Cli, BadUsageExitsTwoWithOneLineReason) {
  const std::string in = gapped_trc(), out = tmp_ + "/out.trc";
  EXPECT_EQ(run_cli("fill " + in).code, 2);
  CliRun r = run_cli("fill " + in + " -o " + out + " --method cubic");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("unknown method 'cubic'"), std::string::npos) << r.out;
  r = run_cli("fill " + in + " -o " + out + " --sigma abc");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--sigma expects a number"), std::string::npos) << r.out;
  r = run_cli("fill " + in + " -o " + out + " --method pca2013 --near NOPE");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("unknown neighbour marker 'NOPE'"), std::string::npos) << r.out;
  EXPECT_EQ(run_cli("frobnicate").code, 2);
}

TEST_F(Cli, BadInputExitsOneNamingTheLineAndLeavesNoOutput) {
  std::string text = testing::read_file(gapped_trc());
  const size_t pos = text.find("\n", text.find("\n\n") + 2);  // second data row
  size_t cell = pos;
  for (int tabs = 0; tabs < 3; ++tabs) cell = text.find('\t', cell + 1);  // 2nd coordinate
  text.insert(cell + 1, "abc");
  const std::string in = write("bad.trc", text), out = tmp_ + "/out.trc";
  CliRun r = run_cli("fill " + in + " -o " + out);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("line 8"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("not a number"), std::string::npos) << r.out;
  EXPECT_NE(access(out.c_str(), F_OK), 0) << "no output may be written for bad input";
  EXPECT_EQ(run_cli("info " + tmp_ + "/does-not-exist.trc").code, 1);
}

TEST_F(Cli, RefusesAFileOverTheSizeLimitBeforeReadingIt) {
  // A sparse 3 GB file: refused from its size alone (reading it would take
  // seconds and gigabytes).
  const std::string in = tmp_ + "/huge.trc";
  { std::ofstream(in, std::ios::binary) << "PathFileType\t4\t(X/Y/Z)\thuge.trc\n"; }
  std::filesystem::resize_file(in, 3ull << 30);
  const std::string out = tmp_ + "/huge_filled.trc";
  CliRun r = run_cli("fill " + in + " -o " + out);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("3072 MB, over the 2048 MB limit"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST_F(Cli, SeveralFilesGoToAFolderWithASummary) {
  const std::string a = gapped_trc();
  std::string text = testing::read_file(a);
  const std::string b = write("second.trc", text);
  CliRun r = run_cli("fill " + a + " " + b + " -o " + tmp_ + "/out --report " + tmp_ + "/rep");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(read_trial(testing::read_file(tmp_ + "/out/in.trc")).ok());
  EXPECT_TRUE(read_trial(testing::read_file(tmp_ + "/out/second.trc")).ok());
  EXPECT_NE(testing::read_file(tmp_ + "/rep/second.trc.json").find("\"gaps\":["),
            std::string::npos);
  const std::string csv = testing::read_file(tmp_ + "/out/summary.csv");
  EXPECT_EQ(csv.rfind(
                "file,markers,frames,gaps,filled,not_filled,expected_error_mm,units,status,"
                "filled_ranges,error\n",
                0),
            0u);
  EXPECT_NE(csv.find("\"second.trc\",8,300,2,2,0,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",mm,done,\"M3 101-141; M6 251-300\",\"\"\n"), std::string::npos) << csv;
  // One unreadable input: the others are still written, the exit code says so.
  const std::string bad = write("bad.trc", "PathFileType\t4\n");
  r = run_cli("fill " + a + " " + bad + " -o " + tmp_ + "/out2");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(read_trial(testing::read_file(tmp_ + "/out2/in.trc")).ok());
  const std::string csv2 = testing::read_file(tmp_ + "/out2/summary.csv");
  EXPECT_NE(csv2.find("\"bad.trc\",,,,,,,,failed,\"\",\"unreadable\"\n"), std::string::npos)
      << csv2;
}

TEST_F(Cli, ZerosInATrcAreWarnedAboutAndReadAsGapsWithZerosMissing) {
  Trial t = testing::synthetic_trial(200, 6, 8);
  for (int f = 50; f < 80; ++f)
    for (int a = 0; a < 3; ++a) t.at(f, 1, a) = 0.0;
  t.source.format = Format::Trc;
  const std::string in = write("zeros.trc", *write_trc(t));
  CliRun r = run_cli("info " + in + " --json");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("M2 is exactly 0, 0, 0 in frames 51-80"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"gaps\":[]"), std::string::npos) << r.out;
  r = run_cli("info " + in + " --json --zeros-missing");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("{\"marker\":\"M2\",\"start\":50,\"end\":79,\"first_frame\":51,\"last_frame\":80}"), std::string::npos) << r.out;
  const std::string out = tmp_ + "/filled.trc";
  r = run_cli("fill " + in + " -o " + out + " --zeros-missing");
  EXPECT_EQ(r.code, 0) << r.out;
  Result<Trial> back = read_trial(testing::read_file(out));
  ASSERT_TRUE(back.ok());
  for (int f = 50; f < 80; ++f) EXPECT_NE(back->at(f, 1, 0), 0.0) << "frame " << f << " is filled";
}

TEST_F(Cli, EvaluateRunsThePapersProtocol) {
  GAPLESS_REQUIRE_DATA(dir);
  const std::string trial = dir + "/federolf2013/OneLegBalancing_18seconds_noGaps.trc";
  CliRun r = run_cli("evaluate " + trial + " --marker LSHO --keep-frames 2150 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"compared\":2150"), std::string::npos) << r.out;
  const size_t at = r.out.find("\"mean_euclidean\":");
  ASSERT_NE(at, std::string::npos);
  const double mean = std::stod(r.out.substr(at + 17));
  EXPECT_GT(mean, 0.0);
  EXPECT_LT(mean, 3.0);  // the paper: < 0.5 mm per axis for LSHO at 50 %
  r = run_cli("evaluate " + trial +
              " --marker LKNE --keep-frames 2150 --method pca2013 --near LTIB,LTHI "
              "--second LANK,LASIS");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("euclidean distance: mean"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("% ROM"), std::string::npos) << r.out;
}

TEST_F(Cli, ThreadsChangeNeitherTheFileNorTheReport) {
  const std::string in = gapped_trc();
  std::string first_file, first_report;
  for (const char* threads : {"1", "3"}) {
    SCOPED_TRACE(threads);
    const std::string out = tmp_ + "/out" + threads + ".trc", rep = tmp_ + "/r" + threads + ".json";
    CliRun r = run_cli("fill " + in + " -o " + out + " --report " + rep + " --threads " + threads);
    ASSERT_EQ(r.code, 0) << r.out;
    // The report names its output: the rest must be the same.
    std::string report = testing::read_file(rep);
    const size_t at = report.find(out.substr(tmp_.size() + 1));
    ASSERT_NE(at, std::string::npos);
    report.erase(at, out.size() - tmp_.size() - 1);
    if (first_file.empty()) {
      first_file = testing::read_file(out), first_report = report;
      EXPECT_NE(first_file, testing::read_file(in));  // something was filled
    } else {
      EXPECT_EQ(testing::read_file(out), first_file);
      EXPECT_EQ(report, first_report);
    }
  }
  for (const char* bad : {"0", "-2", "two"}) {
    CliRun r = run_cli("fill " + in + " -o " + tmp_ + "/x.trc --threads " + bad);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.out;
    EXPECT_NE(r.out.find("--threads"), std::string::npos) << r.out;
  }
}

}  // namespace
}  // namespace gapless
