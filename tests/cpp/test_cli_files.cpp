// The command line never loses a file: outputs that are inputs, reports over
// fills, device nodes and FIFOs, concurrent writers, batches into one folder,
// endless or silent streams, and outputs whose extension names another format.
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "cli_run.h"
#include "gapless/io.h"
#include "test_data.h"

namespace gapless {
namespace {

using testing::Cli;
using testing::CliRun;
using testing::read_file;
using testing::run_cli;
namespace fs = std::filesystem;

TEST_F(Cli, ReportOverTheInputIsRefusedBeforeAnythingIsWritten) {
  const std::string in = gapped_trc(), out = tmp_ + "/out.trc";
  const std::string before = read_file(in);
  CliRun r = run_cli("fill " + in + " -o " + out + " --report " + in);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--report " + in + " is the input"), std::string::npos) << r.out;
  EXPECT_EQ(read_file(in), before);
  EXPECT_FALSE(fs::exists(out)) << "nothing may be written when a path is refused";
  // The same file under another spelling: ./, a symlink, a hard link.
  fs::create_symlink(in, tmp_ + "/link.trc");
  fs::create_hard_link(in, tmp_ + "/hard.trc");
  for (const std::string& alias :
       {tmp_ + "/./in.trc", tmp_ + "/link.trc", tmp_ + "/hard.trc",
        tmp_ + "/../" + fs::path(tmp_).filename().string() + "/in.trc"}) {
    r = run_cli("fill " + in + " -o " + out + " --report " + alias);
    EXPECT_EQ(r.code, 2) << alias << ": " << r.out;
    r = run_cli("fill " + in + " -o " + alias);
    EXPECT_EQ(r.code, 2) << alias << ": " << r.out;
    EXPECT_NE(r.out.find("refusing to overwrite a recording"), std::string::npos) << r.out;
  }
  EXPECT_EQ(read_file(in), before);
  EXPECT_TRUE(fs::is_symlink(tmp_ + "/link.trc"));
}

TEST_F(Cli, ReportOverTheFilledOutputIsRefused) {
  const std::string in = gapped_trc(), out = tmp_ + "/out.trc";
  CliRun r = run_cli("fill " + in + " -o " + out + " --report " + out);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("is the same file as -o"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
  r = run_cli("fill " + in + " -o " + out + " --report " + tmp_ + "/./out.trc");
  EXPECT_EQ(r.code, 2) << r.out;
}

TEST_F(Cli, ABatchIntoItsInputsFolderIsRefused) {
  const std::string a = gapped_trc();
  const std::string b = write("b.trc", read_file(a));
  const std::string before = read_file(b);
  CliRun r = run_cli("fill " + a + " " + b + " -o " + tmp_);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("refusing to overwrite a recording"), std::string::npos) << r.out;
  EXPECT_EQ(read_file(b), before);
  EXPECT_FALSE(fs::exists(tmp_ + "/summary.csv"));
  // From inside the folder, with '.'.
  r = run_cli("fill " + a + " " + b + " -o " + tmp_ + "/.");
  EXPECT_EQ(r.code, 2) << r.out;
  // A report folder that is the inputs' folder is fine: reports are NAME.json.
  r = run_cli("fill " + a + " " + b + " -o " + tmp_ + "/out --report " + tmp_);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(tmp_ + "/b.trc.json"));
  EXPECT_EQ(read_file(b), before);
}

TEST_F(Cli, AFifoOutputIsWrittenThroughAndStaysAFifo) {
  const std::string in = gapped_trc(), fifo = tmp_ + "/pipe.trc";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0644), 0);
  // No reader: refused at once instead of blocking forever.
  CliRun r = run_cli("fill " + in + " -o " + fifo);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("no reader"), std::string::npos) << r.out;
  // With a reader, the filled trial flows through the FIFO.
  const std::string got = tmp_ + "/got.trc";
  std::thread reader([&] { std::system(("cat " + fifo + " > " + got).c_str()); });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let cat open the FIFO
  r = run_cli("fill " + in + " -o " + fifo);
  reader.join();
  EXPECT_EQ(r.code, 0) << r.out;
  struct stat st {};
  ASSERT_EQ(stat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode)) << "the FIFO was replaced by a regular file";
  Result<Trial> t = read_trial(read_file(got));
  ASSERT_TRUE(t.ok()) << t.error();
  EXPECT_EQ(t->num_frames(), 300u);
  for (const fs::directory_entry& e : fs::directory_iterator(tmp_))
    EXPECT_EQ(e.path().filename().string().find(".gapless-"), std::string::npos) << e.path();
}

TEST_F(Cli, AFullDiskIsNamedAsTheReason) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this machine";
  const std::string in = gapped_trc();
  CliRun r = run_cli("fill " + in + " -o /dev/full");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("no space left"), std::string::npos) << r.out;
}

TEST_F(Cli, OutputsThroughASymlinkReplaceTheTargetAndKeepTheLink) {
  const std::string in = gapped_trc(), real = tmp_ + "/real.trc", link = tmp_ + "/link-out.trc";
  write("real.trc", "old");
  chmod(real.c_str(), 0640);
  fs::create_symlink(real, link);
  CliRun r = run_cli("fill " + in + " -o " + link);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_TRUE(read_trial(read_file(real)).ok());
  struct stat st {};
  ASSERT_EQ(stat(real.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u) << "the replaced file keeps its permissions";
}

// A symlink to a file not there yet: the file is created, the link stays
// (it was replaced by a regular file); a loop is named; and a link counts as
// its target when outputs are compared.
TEST_F(Cli, ADanglingSymlinkOutputCreatesItsTargetAndKeepsTheLink) {
  const std::string in = gapped_trc(), target = tmp_ + "/made.trc", link = tmp_ + "/to-made.trc";
  fs::create_symlink("made.trc", link);
  CliRun r = run_cli("fill " + in + " -o " + link);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_TRUE(read_trial(read_file(target)).ok());
  // the report named as the link's target is the same file as -o
  fs::remove(target);
  r = run_cli("fill " + in + " -o " + link + " --report " + target);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("is the same file as -o"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(target));
  fs::create_symlink("loop-b", tmp_ + "/loop-a");
  fs::create_symlink("loop-a", tmp_ + "/loop-b");
  r = run_cli("fill " + in + " -o " + tmp_ + "/loop-a --method linear");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("is a symlink loop"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::is_symlink(tmp_ + "/loop-a"));
}

// A link another user planted in a shared folder (sticky, world-writable, as
// /tmp) is not followed: the kernel's protected_symlinks would not let the
// CLI open through it, and the CLI, which resolves links itself, must not
// either. Needs root, to give the link to another user.
TEST_F(Cli, ALinkAnotherUserPlantedInASharedFolderIsNotFollowed) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root (chown of the planted link)";
  const std::string in = gapped_trc(), shared = tmp_ + "/shared";
  fs::create_directory(shared);
  ::chmod(shared.c_str(), 01777);
  const std::string victim = tmp_ + "/victim.txt", link = shared + "/out.trc";
  write("victim.txt", "precious");
  for (const std::string& target : {victim, tmp_ + "/not-there-yet.trc"}) {
    fs::remove(link);
    fs::create_symlink(target, link);
    ASSERT_EQ(::lchown(link.c_str(), 12345, 12345), 0);
    CliRun r = run_cli("fill " + in + " -o " + link);
    EXPECT_NE(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("is a symlink that another user owns in a shared folder; not followed"),
              std::string::npos)
        << r.out;
    EXPECT_EQ(read_file(victim), "precious");
    EXPECT_FALSE(fs::exists(tmp_ + "/not-there-yet.trc"));
    EXPECT_TRUE(fs::is_symlink(link));
  }
  // the caller's own link there is followed
  fs::remove(link);
  fs::create_symlink(tmp_ + "/mine.trc", link);
  EXPECT_EQ(run_cli("fill " + in + " -o " + link).code, 0);
  EXPECT_TRUE(read_trial(read_file(tmp_ + "/mine.trc")).ok());
}

// An output whose every write permission was taken away is not replaced,
// even by root (who would not be asked), directly or through a link.
TEST_F(Cli, AWriteProtectedOutputIsNotReplaced) {
  const std::string in = gapped_trc(), out = tmp_ + "/kept.trc", link = tmp_ + "/to-kept.trc";
  write("kept.trc", "keep me");
  chmod(out.c_str(), 0444);
  fs::create_symlink(out, link);
  for (const std::string& o : {out, link}) {
    CliRun r = run_cli("fill " + in + " -o " + o + " --method linear");
    EXPECT_NE(r.code, 0) << o;
    EXPECT_NE(r.out.find("is write-protected (mode 444); not replaced"), std::string::npos) << r.out;
    EXPECT_EQ(read_file(out), "keep me");
  }
  chmod(out.c_str(), 0644);
  EXPECT_EQ(run_cli("fill " + in + " -o " + out).code, 0);
  EXPECT_TRUE(read_trial(read_file(out)).ok());
}

TEST_F(Cli, EightWritersOfOneOutputAllSucceedAndLeaveNoTemporaryFile) {
  const std::string in = gapped_trc(), out = tmp_ + "/out.trc";
  std::vector<pid_t> pids;
  for (int i = 0; i < 8; ++i) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      const std::string cli = GAPLESS_CLI_PATH;
      const int devnull = open("/dev/null", O_WRONLY);
      dup2(devnull, 1);
      dup2(devnull, 2);
      execl(cli.c_str(), cli.c_str(), "fill", in.c_str(), "-o", out.c_str(), "--method", "linear",
            "--no-validate", static_cast<char*>(nullptr));
      _exit(127);
    }
    pids.push_back(pid);
  }
  for (pid_t pid : pids) {
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 3) << "linear leaves the end gap: exit 3, never 1";
  }
  EXPECT_TRUE(read_trial(read_file(out)).ok());
  int entries = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(tmp_)) {
    ++entries;
    EXPECT_EQ(e.path().filename().string().find(".gapless-"), std::string::npos) << e.path();
  }
  EXPECT_EQ(entries, 2);  // in.trc and out.trc
}

TEST_F(Cli, ASecondBatchIntoAFolderUpdatesItsSummary) {
  const std::string a = gapped_trc();
  const std::string b = write("b.trc", read_file(a)), c = write("c.trc", read_file(a));
  ASSERT_EQ(run_cli("fill " + a + " " + b + " -o " + tmp_ + "/out").code, 0);
  CliRun r = run_cli("fill " + b + " " + c + " -o " + tmp_ + "/out --method linear");
  EXPECT_EQ(r.code, 3) << r.out;
  const std::string csv = read_file(tmp_ + "/out/summary.csv");
  EXPECT_NE(csv.find("\"in.trc\",8,300,2,2,0,"), std::string::npos) << csv;  // first batch, kept
  EXPECT_NE(csv.find("\"b.trc\",8,300,2,1,1,"), std::string::npos) << csv;   // replaced
  EXPECT_NE(csv.find("\"c.trc\",8,300,2,1,1,"), std::string::npos) << csv;
  EXPECT_EQ(csv.find("\"b.trc\",8,300,2,2,0,"), std::string::npos) << "the old row of b stays";
}

TEST_F(Cli, EndlessAndBinaryStreamsAreRefusedFromTheirFirstBytes) {
  for (const char* dev : {"/dev/zero", "/dev/urandom"}) {
    if (!fs::exists(dev)) continue;
    const auto t0 = std::chrono::steady_clock::now();
    CliRun r = run_cli(std::string("info ") + dev);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.code, 1) << dev << ": " << r.out;
    EXPECT_NE(r.out.find("not a text file"), std::string::npos) << dev << ": " << r.out;
    // Not a timing target: a bound that only an endless read breaks.
    EXPECT_LT(s, 30.0) << dev;
  }
}

TEST_F(Cli, AFifoWithNoWriterIsGivenUpWithAReason) {
  const std::string fifo = tmp_ + "/in.fifo";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0644), 0);
  CliRun r = run_cli("info " + fifo);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("nothing wrote to"), std::string::npos) << r.out;
  // A FIFO with a writer is read like a file.
  const std::string in = gapped_trc();
  std::thread writer([&] { std::system(("cat " + in + " > " + fifo).c_str()); });
  r = run_cli("info " + fifo + " --json");
  writer.join();
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"frames\":300"), std::string::npos) << r.out;
}

TEST_F(Cli, InputsThatAreNotFilesAreNamedForWhatTheyAre) {
  CliRun r = run_cli("info " + tmp_);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("is a folder"), std::string::npos) << r.out;
  fs::create_symlink(tmp_ + "/loop-b", tmp_ + "/loop-a");
  fs::create_symlink(tmp_ + "/loop-a", tmp_ + "/loop-b");
  r = run_cli("info " + tmp_ + "/loop-a");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("symlink loop"), std::string::npos) << r.out;
  r = run_cli("info " + tmp_ + "/absent.trc");
  EXPECT_NE(r.out.find("no such file"), std::string::npos) << r.out;
}

TEST_F(Cli, AnOutputNamedForAnotherFormatIsConverted) {
  const std::string in = gapped_trc();
  // TRC in, C3D out: a C3D, not TRC text in a .c3d file.
  CliRun r = run_cli("fill " + in + " -o " + tmp_ + "/out.c3d");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("writing C3D as the name out.c3d asks, converted from the input's TRC"),
            std::string::npos)
      << r.out;
  const std::string c3d = read_file(tmp_ + "/out.c3d");
  ASSERT_GT(c3d.size(), 512u);
  EXPECT_EQ(static_cast<unsigned char>(c3d[1]), 0x50);
  Result<Trial> back = read_trial(c3d);
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(back->source.format, Format::C3d);
  EXPECT_EQ(back->num_frames(), 300u);
  EXPECT_EQ(back->num_markers(), 8u);
  // C3D in, TRC out: a TRC, with a note of what a TRC cannot hold.
  r = run_cli("fill " + tmp_ + "/out.c3d -o " + tmp_ + "/again.trc");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("analog channels, force plates, events"), std::string::npos) << r.out;
  Result<Trial> trc = read_trial(read_file(tmp_ + "/again.trc"));
  ASSERT_TRUE(trc.ok()) << trc.error();
  EXPECT_EQ(trc->source.format, Format::Trc);
  EXPECT_EQ(trc->markers, back->markers);
  // Same extension, or one that names no format: the input's format, silently.
  r = run_cli("fill " + in + " -o " + tmp_ + "/plain.out");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.find("converted"), std::string::npos) << r.out;
  EXPECT_EQ(read_trial(read_file(tmp_ + "/plain.out"))->source.format, Format::Trc);
}

}  // namespace
}  // namespace gapless
