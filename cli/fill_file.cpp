#include "fill_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <string>
#include <vector>

#include "files.h"

namespace gapless::cli {

namespace {

std::mutex& output_lock() {
  static std::mutex m;
  return m;
}

}  // namespace

int fail(int code, const std::string& message) {
  std::lock_guard<std::mutex> hold(output_lock());
  std::cerr << "gapless: " << message << "\n";
  return code;
}

void warn(const std::string& message) {
  std::lock_guard<std::mutex> hold(output_lock());
  std::cerr << "gapless: warning: " << message << "\n";
}

bool read_input(const std::string& path, const ReadOptions& read, Trial* trial, int* code,
                const std::string& flag) {
  std::string bytes, error;
  if (!cli::read_input_bytes(path, &bytes, &error)) {
    *code = fail(kBadInput, flag + error);
    return false;
  }
  Result<Trial> r = read_trial(bytes, read);
  if (!r) {
    *code = fail(kBadInput, flag + path + ": " + r.error());
    return false;
  }
  *trial = std::move(*r);
  for (const std::string& w : trial->warnings) warn(path + ": " + w);
  return true;
}

bool read_training(const std::vector<std::string>& paths, const ReadOptions& read,
                   std::vector<TrainingFile>* out, int* code) {
  for (const std::string& path : paths) {
    Trial t;
    if (!read_input(path, read, &t, code, "--train ")) return false;
    out->push_back({path, std::move(t)});
  }
  return true;
}

namespace {

const MethodScore* score_of(const GapResult& g, Method m) {
  for (const MethodScore& s : g.expected)
    if (s.method == m && s.simulated > 0) return &s;
  return nullptr;
}

std::string fmt(double v, const char* f = "%.2f") {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

// Per gap, then the expected error against gap length per method: the paper's
// Figure 7 for this trial, from self-validation.
void print_summary(const Trial& t, const FillReport& r) {
  const double mm = mm_per_unit(t.units);  // expected errors are shown in mm
  std::printf("%-20s %7s %7s %7s  %-8s %9s %9s %6s %6s  %s\n", "marker", "first", "last", "length",
              "method", "exp.mean", "exp.max", "jump<", "jump>", "status");
  std::printf("%-20s %7s %7s %7s  %-8s %9s %9s %6s %6s\n", "", "", "", "", "", "(mm)", "(mm)",
              "(step)", "(step)");
  for (const GapResult& g : r.gaps) {
    std::printf("%-20s %7s %7s %7d  %-8s %9s %9s %6s %6s  %s\n", t.markers[g.gap.marker].c_str(),
                file_frame(t, g.gap.start).c_str(), file_frame(t, g.gap.end).c_str(),
                g.gap.length(), method_name(g.method),
                fmt(g.expected_mean * mm).c_str(), fmt(g.expected_max * mm).c_str(),
                fmt(g.jump_start, "%.1f").c_str(), fmt(g.jump_end, "%.1f").c_str(),
                gap_status(g).c_str());
    for (const std::string& w : g.warnings) std::printf("%-20s   warning: %s\n", "", w.c_str());
  }
  std::printf("%d of %zu gaps filled\n", r.filled_count(), r.gaps.size());
  if (!r.trained_on.empty()) {
    std::string names;
    for (const std::string& n : r.trained_on) names += (names.empty() ? "" : ", ") + n;
    std::printf("trained on this trial and %zu other%s: %s (their frames fit the models and hold "
                "simulated gaps; none is written; each gap's report says which of them measure "
                "its marker)\n",
                r.trained_on.size(), r.trained_on.size() == 1 ? "" : "s", names.c_str());
  }
  for (const SuspectFrames& q : r.suspects)
    std::printf("suspect: %s frames %s-%s lie up to %.0f mm from where the other markers put it "
                "(typically %.1f mm): a ghost or a loose marker? (listed, not changed)\n",
                t.markers[q.marker].c_str(), file_frame(t, q.start).c_str(),
                file_frame(t, q.end).c_str(), q.max_distance * mm, q.typical * mm);
  std::vector<Method> methods;
  for (const GapResult& g : r.gaps)
    for (const MethodScore& s : g.expected)
      if (std::find(methods.begin(), methods.end(), s.method) == methods.end())
        methods.push_back(s.method);
  if (methods.empty()) return;
  std::printf("\nexpected mean error (mm) by gap length, from self-validation on this trial:\n");
  const int edges[] = {0, 10, 50, 200, 1 << 30};
  const char* labels[] = {"1-10", "11-50", "51-200", ">200"};
  std::printf("%-8s", "frames");
  for (Method m : methods) std::printf(" %9s", method_name(m));
  std::printf("\n");
  for (int b = 0; b < 4; ++b) {
    std::vector<double> sum(methods.size(), 0);
    std::vector<int> n(methods.size(), 0);
    for (const GapResult& g : r.gaps)
      if (g.gap.length() > edges[b] && g.gap.length() <= edges[b + 1])
        for (size_t k = 0; k < methods.size(); ++k)
          if (const MethodScore* s = score_of(g, methods[k])) sum[k] += s->mean_error * mm, ++n[k];
    bool any = false;
    for (int c : n) any |= c > 0;
    if (!any) continue;
    std::printf("%-8s", labels[b]);
    for (size_t k = 0; k < methods.size(); ++k)
      std::printf(" %9s", n[k] ? fmt(sum[k] / n[k]).c_str() : "-");
    std::printf("\n");
  }
}

namespace {

// The format to write `out` in. An output with the input's own extension, or
// one no format is known by, keeps the input's format (extensions lie: a CSV
// named .c3d is written back as the CSV it is); .trc, .c3d, .csv and .tsv
// otherwise name the format, and the trial is converted, with a note of what
// the target cannot hold.
Format output_format(const std::string& in, const std::string& out, const Trial& t,
                     std::string* note) {
  const Format source = t.source.format;
  const std::string ext = cli::extension_of(out);
  if (ext == cli::extension_of(in)) return source;
  Format target = source;
  if (ext == "trc")
    target = Format::Trc;
  else if (ext == "c3d")
    target = Format::C3d;
  else if (ext == "csv")
    target = source == Format::Motive ? Format::Motive : Format::Csv;
  else if (ext == "tsv")
    target = Format::Qualisys;
  if (target == source) return source;
  std::string lost;
  if (source == Format::C3d)
    lost =
        "; only the marker trajectories are written: the C3D's analog channels, force plates, "
        "events, computed model outputs and parameters are not (write a .c3d to keep them)";
  else if (source == Format::Motive)
    lost = "; Motive's rigid-body and bone columns are not written";
  else if (source == Format::Qualisys)
    lost = "; only the markers' X, Y, Z are written (QTM's header keys and other columns are not)";
  *note = "writing " + std::string(format_name(target)) + " as the name " + cli::base_name(out) +
          " asks, converted from the input's " + format_name(source) + lost;
  return target;
}

}  // namespace

// Reads, fills and writes one file; returns the exit code for it. `row` is
// its line of a batch's summary.csv.
int fill_one(const std::string& in, const std::string& out, const std::string& report_path,
             const FillOptions& opt, const ReadOptions& read, bool print, SummaryRow* row,
             const std::vector<TrainingFile>* train) {
  row->file = cli::base_name(in);
  row->status = "failed";
  Trial t;
  int code = 0;
  if (!read_input(in, read, &t, &code)) {
    row->error = "unreadable";
    return code;
  }
  std::vector<TrainingTrial> training;
  if (train) {
    const cli::FileId self = cli::identify(in);
    for (const TrainingFile& f : *train) {
      if (cli::same_file(cli::identify(f.path), self)) {  // never trains on itself
        if (train->size() == 1) warn(in + ": is its own only --train trial: filled without training");
        continue;
      }
      training.push_back({cli::base_name(f.path), &f.trial});
    }
  }
  Result<FillReport> r = train ? fill_trained(t, training, opt) : fill(t, opt);
  if (!r) {
    row->error = r.error();
    // A training trial that cannot serve is bad input; the rest, bad options.
    return fail(r.error().rfind("training trial", 0) == 0 ? kBadInput : kUsage,
                in + ": " + r.error());
  }
  for (const std::string& w : r->warnings) warn(in + ": " + w);
  std::string note;
  const Format format = output_format(in, out, t, &note);
  if (!note.empty()) warn(out + ": " + note);
  Result<std::string> text = write_trial_as(t, format);
  if (!text) {
    row->error = text.error();
    return fail(kBadInput, in + ": " + text.error());
  }
  std::string error;
  if (!cli::write_output(out, *text, &error)) {
    row->error = error;
    return fail(kBadInput, error);
  }
  const ReportContext context{cli::base_name(in), cli::base_name(out)};
  if (!report_path.empty() &&
      !cli::write_output(report_path, report_json(t, *r, opt, context), &error)) {
    row->error = error;
    return fail(kBadInput, error);
  }
  if (print) print_summary(t, *r);
  *row = summary_row(cli::base_name(in), t, *r);
  return r->unfilled_count() > 0 ? kUnfilled : kOk;
}

// Every output against every input and every other output, before anything
// is written: a fill never overwrites a recording, and a report never
// overwrites a fill. Returns the refusal, or "" when all paths are distinct.
std::string path_conflict(const std::vector<std::string>& inputs,
                          const std::vector<Output>& outputs) {
  std::vector<cli::FileId> in_ids, out_ids;
  for (const std::string& p : inputs) in_ids.push_back(cli::identify(p));
  for (const Output& o : outputs) out_ids.push_back(cli::identify(o.path));
  for (size_t k = 0; k < outputs.size(); ++k) {
    for (size_t i = 0; i < inputs.size(); ++i)
      if (cli::same_file(out_ids[k], in_ids[i]))
        return outputs[k].role + " " + outputs[k].path + " is the input " + inputs[i] +
               ": refusing to overwrite a recording (name another output)";
    for (size_t j = 0; j < k; ++j)
      if (cli::same_file(out_ids[k], out_ids[j]))
        return outputs[k].role + " " + outputs[k].path + " is the same file as " + outputs[j].role +
               " " + outputs[j].path + ": one would overwrite the other";
  }
  return "";
}

}  // namespace gapless::cli
