#include "batch.h"

#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <thread>

#include "args.h"
#include "files.h"
#include "fill_file.h"
#include "gapless/options.h"
#include "gapless/report.h"

namespace gapless::cli {

namespace {

struct Job {
  std::string input;  // path as given or found
  std::string rel;    // relative output path under the output folder
};

bool marker_file(const std::string& name) {
  if (name.empty() || name[0] == '.') return false;
  const std::string ext = extension_of(name);
  return ext == "trc" || ext == "c3d" || ext == "csv" || ext == "tsv";
}

// Marker files under `dir`, recursively, sorted; `prefix` is their relative
// folder. Unreadable folders are an error.
bool collect(const std::string& dir, const std::string& prefix, std::vector<Job>* out,
             std::string* error) {
  DIR* d = ::opendir(dir.c_str());
  if (!d) {
    *error = dir + ": cannot read folder (" + std::strerror(errno) + ")";
    return false;
  }
  std::vector<std::string> names;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name.empty() || name[0] == '.') continue;
    names.push_back(name);
  }
  ::closedir(d);
  std::sort(names.begin(), names.end());
  for (const std::string& name : names) {
    const std::string path = dir + "/" + name;
    if (is_dir(path)) {
      if (!collect(path, prefix + name + "/", out, error)) return false;
    } else if (marker_file(name) && name != "summary.csv") {
      out->push_back({path, prefix + name});
    }
  }
  return true;
}

bool make_dirs(const std::string& path, std::string* error) {
  std::string at;
  for (std::size_t i = 0; i <= path.size(); ++i) {
    if (i < path.size() && path[i] != '/') continue;
    at = path.substr(0, i);
    if (at.empty() || is_dir(at)) continue;
    if (::mkdir(at.c_str(), 0755) != 0 && errno != EEXIST) {
      *error = at + ": cannot create folder (" + std::strerror(errno) + ")";
      return false;
    }
    if (!is_dir(at)) {
      *error = at + ": is not a folder";
      return false;
    }
  }
  return true;
}


// The stamp of an output: which version and options wrote it. Kept beside
// the outputs in OUT/.gapless/REL.stamp, one file per output (parallel jobs
// never write the same one).
std::string stamp_text(const FillOptions& fill, const ReadOptions& read,
                       const std::vector<std::string>& train) {
  std::string trained;
  for (const std::string& p : train) trained += "train " + p + "\n";
  return std::string("gapless ") + version() + "\n" + options_json(fill) +
         (read.zeros_missing ? "\nzeros-missing\n" : "\n") + trained;
}

bool newer(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return false;
  return sa.st_mtim.tv_sec > sb.st_mtim.tv_sec ||
         (sa.st_mtim.tv_sec == sb.st_mtim.tv_sec && sa.st_mtim.tv_nsec >= sb.st_mtim.tv_nsec);
}

bool up_to_date(const Job& j, const std::string& out, const std::string& report,
                const std::string& stamp, const std::string& text) {
  std::string old, ignored;
  struct stat st {};
  return newer(out, j.input) && (report.empty() || ::stat(report.c_str(), &st) == 0) &&
         read_input_bytes(stamp, &old, &ignored) && old == text;
}

}  // namespace

int run_batch(const std::vector<std::string>& inputs, const FillOptions& given,
              const ReadOptions& read, const BatchOptions& b) {
  FillOptions opt = given;
  std::vector<Job> jobs;
  for (const std::string& in : inputs) {
    if (is_dir(in)) {
      std::string error;
      if (!collect(in, "", &jobs, &error)) return fail(kBadInput, error);
    } else {
      jobs.push_back({in, base_name(in)});
    }
  }
  if (jobs.empty()) return fail(kUsage, "no marker files (.trc .c3d .csv .tsv) in the inputs");
  std::vector<Output> outputs;
  std::vector<std::string> paths;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    for (std::size_t k = 0; k < i; ++k)
      if (jobs[k].rel == jobs[i].rel)
        return fail(kUsage, "two inputs would both be written as " + jobs[i].rel + " (" +
                                jobs[k].input + ", " + jobs[i].input + ")");
    paths.push_back(jobs[i].input);
    outputs.push_back({"-o", b.out_dir + "/" + jobs[i].rel});
    if (!b.report_dir.empty())
      outputs.push_back({"--report", b.report_dir + "/" + jobs[i].rel + ".json"});
  }
  paths.insert(paths.end(), b.train_paths.begin(), b.train_paths.end());
  outputs.push_back({"the summary", b.out_dir + "/summary.csv"});
  const std::string conflict = path_conflict(paths, outputs);
  if (!conflict.empty()) return fail(kUsage, conflict);
  for (const std::string& d : {b.out_dir, b.report_dir}) {
    std::string error;
    if (!d.empty() && !make_dirs(d, &error)) return fail(kBadInput, error);
  }

  const int n = std::max(1, std::min<int>(b.jobs, static_cast<int>(jobs.size())));
  opt.threads = b.threads > 0 ? b.threads : default_threads(n);
  const std::string stamp = stamp_text(opt, read, b.train_paths);
  std::vector<int> codes(jobs.size(), kOk);
  std::vector<std::string> lines(jobs.size());
  std::vector<char> skipped(jobs.size(), 0);
  std::atomic<std::size_t> next{0};
  std::mutex print;
  auto work = [&]() {
    for (std::size_t i = next++; i < jobs.size(); i = next++) {
      const Job& j = jobs[i];
      const std::string out = b.out_dir + "/" + j.rel;
      const std::string report = b.report_dir.empty() ? "" : b.report_dir + "/" + j.rel + ".json";
      const std::string stamp_path = b.out_dir + "/.gapless/" + j.rel + ".stamp";
      std::string error;
      if (!b.force && up_to_date(j, out, report, stamp_path, stamp)) {
        skipped[i] = 1;
        std::lock_guard<std::mutex> hold(print);
        std::printf("%-40s up to date (written by this version with these options; --force "
                    "redoes it)\n",
                    j.rel.c_str());
        continue;
      }
      if (!make_dirs(folder_of(out), &error) ||
          (!report.empty() && !make_dirs(folder_of(report), &error))) {
        codes[i] = fail(kBadInput, error);
        continue;
      }
      SummaryRow row;
      codes[i] = fill_one(j.input, out, report, opt, read, false, &row, b.train);
      row.file = j.rel;
      lines[i] = summary_line(row);
      if (codes[i] == kOk || codes[i] == kUnfilled) {
        if (make_dirs(folder_of(stamp_path), &error)) write_output(stamp_path, stamp, &error);
      }
      std::lock_guard<std::mutex> hold(print);
      std::printf("%-40s %4zu markers %5zu gaps %5d filled %5d not filled  %s\n", j.rel.c_str(),
                  row.markers, row.gaps, row.filled, row.not_filled, row.error.c_str());
      std::fflush(stdout);
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < n; ++k) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();

  int worst = kOk;
  std::vector<std::pair<std::string, std::string>> rows;  // (first cell, line)
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const int code = codes[i];
    if (code == kBadInput || code == kUsage)
      worst = std::max(worst, kBadInput);
    else if (code == kUnfilled && worst == kOk)
      worst = kUnfilled;
    if (skipped[i] || lines[i].empty()) continue;
    rows.push_back({csv_field(jobs[i].rel), lines[i]});
  }
  std::string error;
  if (!update_summary(b.out_dir + "/summary.csv", summary_header(), rows, &error))
    return fail(kBadInput, error);
  std::printf("summary written to %s/summary.csv\n", b.out_dir.c_str());
  return worst;
}

}  // namespace gapless::cli
