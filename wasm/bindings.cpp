// The embind surface of the Gapless core: the table of functions the page's
// worker calls, over plain JS objects (conversions in convert.cpp). File
// bytes (Uint8Array or string) go in; owned copies come out. Nothing here
// throws into JS: every failure, including a C++ exception from the core or
// a bad option, comes back as {ok: false, error: "<message>"} and
// web/src/worker/engine.js turns it into an Error.
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <chrono>
#include <exception>
#include <map>
#include <new>
#include <string>

#include "convert.h"
#include "gapless/fill.h"
#include "gapless/io.h"
#include "gapless/options.h"
#include "gapless/progress.h"
#include "gapless/report.h"
#include "gapless/review.h"
#include "gapless/trial.h"

namespace {

using emscripten::val;
using gapless::Trial;
using namespace gapless::wasm;

double now_ms() {
  using clock = std::chrono::steady_clock;
  return std::chrono::duration<double, std::milli>(clock::now().time_since_epoch()).count();
}

// How files are read ({zerosMissing: true}: the CLI's --zeros-missing);
// absent or any other value: the defaults.
gapless::ReadOptions read_options_of(const val& read) {
  gapless::ReadOptions o;
  if (read.isUndefined() || read.isNull() || read.typeOf().as<std::string>() != "object") return o;
  o.zeros_missing = read["zerosMissing"].isTrue();
  return o;
}

// A fill's context may say how its training trials are read ({read: {...}}).
gapless::ReadOptions context_read(const val& context) {
  if (context.isUndefined() || context.isNull()) return {};
  return read_options_of(context["read"]);
}

val parse_impl(const std::string& bytes, const val& read) {
  const double t0 = now_ms();
  auto trial = gapless::read_trial(bytes, read_options_of(read));
  if (!trial) return error_value(trial.error());
  val out = trial_value(*trial);
  out.set("parseMs", now_ms() - t0);
  return out;
}

// Fills `trial` in place and writes it in its own format. `progress(done,
// total, what)` is called as the fill's steps are done, by heartbeats between
// them and through writing and handing over the result (gapless/progress.h);
// the JS layer wraps it so it cannot throw through wasm frames. `parse_ms`
// is reported as given.
// `context` ({file, output}) names the trial in the report.
val fill_and_write(Trial& trial, const val& options, const val& progress, double parse_ms,
                   const val& context, gapless::FillReport* kept = nullptr,
                   gapless::FillOptions* kept_options = nullptr) {
  gapless::FillOptions fill_options;
  std::string option_error;
  if (!read_options(options, &fill_options, &option_error)) return error_value(option_error);
  // A review needs every candidate's fill ({alternatives: true} in context).
  fill_options.keep_alternatives =
      !context.isUndefined() && !context.isNull() && context["alternatives"].isTrue();

  const double t1 = now_ms();
  gapless::ProgressFn on_progress = nullptr;
  if (progress.typeOf().as<std::string>() == "function") {
    on_progress = [&progress](int done, int total, const std::string& marker) {
      progress(done, total, marker);
    };
  }
  // Training trials ({training: [{name, bytes}]} in context): parsed here,
  // their frames joined for the fill (gapless::fill_trained).
  std::vector<Trial> training;
  std::vector<gapless::TrainingTrial> train_on;
  const val list =
      context.isUndefined() || context.isNull() ? val::undefined() : context["training"];
  if (!list.isUndefined() && !list.isNull()) {
    const int n = list["length"].as<int>();
    training.reserve(n);
    for (int i = 0; i < n; ++i) {
      const std::string name = list[i]["name"].isString() ? list[i]["name"].as<std::string>() : "";
      auto t = gapless::read_trial(list[i]["bytes"].as<std::string>(), context_read(context));
      if (!t) return error_value("training trial " + name + ": " + t.error());
      training.push_back(std::move(*t));
      train_on.push_back({name, nullptr});
    }
    for (int i = 0; i < n; ++i) train_on[i].trial = &training[i];
  }
  // One scope over the fill and the writing of its file: writing a long
  // trial takes seconds too, and its rows beat as the fill's loops do.
  const gapless::ProgressScope scope(on_progress);
  auto report = list.isUndefined() || list.isNull()
                    ? gapless::fill(trial, fill_options, scope.tracked())
                    : gapless::fill_trained(trial, train_on, fill_options, scope.tracked());
  if (!report) return error_value(report.error());
  const double t2 = now_ms();

  scope.say("writing the filled file");
  auto text = gapless::write_trial(trial);
  if (!text) return error_value(text.error());
  const double t3 = now_ms();
  scope.say("passing the result to the page");

  gapless::ReportContext names = read_context(context);
  names.fill_ms = t2 - t1;
  val out = val::object();
  out.set("ok", true);
  out.set("xyz", float64_copy(trial.xyz));
  scope.say("passing the report to the page");
  out.set("report", report_value(*report, gapless::mm_per_unit(trial.units)));
  // The downloadable report and summary line: the CLI's schema, written by
  // the same code.
  out.set("reportJson", gapless::report_json(trial, *report, fill_options, names));
  out.set("summaryLine", gapless::summary_line(gapless::summary_row(names.file, trial, *report)));
  scope.say("passing the filled file to the page");
  out.set("output", uint8_copy(*text));
  out.set("extension", std::string(gapless::format_extension(trial.source.format)));
  val timings = val::object();
  timings.set("parseMs", parse_ms);
  timings.set("fillMs", t2 - t1);
  timings.set("writeMs", t3 - t2);
  out.set("timings", timings);
  if (kept) *kept = std::move(*report);
  if (kept_options) *kept_options = fill_options;
  return out;
}

// One call: parse `bytes`, fill, write (what the CLI does).
val fill_impl(const std::string& bytes, const val& options, const val& progress,
              const val& context) {
  const double t0 = now_ms();
  auto trial = gapless::read_trial(bytes, context_read(context));
  if (!trial) return error_value(trial.error());
  return fill_and_write(*trial, options, progress, now_ms() - t0, context);
}

// Opened trials, kept parsed between "open" and "fill" so a fill does not
// parse the file again. The worker holds one handle at a time and closes it
// when another file is opened; terminating the worker frees everything.
std::map<int, Trial>& opened_trials() {
  static std::map<int, Trial> trials;
  return trials;
}

// The last fill of each opened trial, kept for its review.
struct LastFill {
  gapless::FillReport report;
  gapless::FillOptions options;
};
std::map<int, LastFill>& last_fills() {
  static std::map<int, LastFill> fills;
  return fills;
}

val open_impl(const std::string& bytes, const val& read) {
  static int next_handle = 1;
  const double t0 = now_ms();
  auto trial = gapless::read_trial(bytes, read_options_of(read));
  if (!trial) return error_value(trial.error());
  const int handle = next_handle++;
  Trial& kept = opened_trials()[handle] = std::move(*trial);
  val out = trial_value(kept);
  out.set("handle", handle);
  out.set("parseMs", now_ms() - t0);
  return out;
}

// Fills opened trial `handle` and then puts its measured coordinates back, so
// the next fill (e.g. with another method) starts from the measured data. A
// fill changes only the coordinates; copying the whole trial instead would
// also copy the rows kept for writing back, as large again as the
// coordinates on a text file, and the wasm heap never shrinks.
val fill_opened_impl(int handle, const val& options, const val& progress, const val& context) {
  auto it = opened_trials().find(handle);
  if (it == opened_trials().end())
    return error_value("no open trial with handle " + std::to_string(handle));
  struct Restore {  // also when the fill throws (guarded reports it)
    Trial& trial;
    std::vector<double> measured;
    ~Restore() { trial.xyz = std::move(measured); }
  } restore{it->second, it->second.xyz};
  LastFill& last = last_fills()[handle];
  return fill_and_write(it->second, options, progress, 0.0, context, &last.report, &last.options);
}

// The last fill of `handle` with the user's decisions applied (review.h):
// the trial, its file, the report and the summary line, as a fill returns them.
val review_impl(int handle, const val& decisions, const val& context) {
  auto it = opened_trials().find(handle);
  auto last = last_fills().find(handle);
  if (it == opened_trials().end() || last == last_fills().end())
    return error_value("no filled trial with handle " + std::to_string(handle));
  std::vector<gapless::GapDecision> list;
  std::string error;
  if (!read_decisions(decisions, &list, &error)) return error_value(error);
  gapless::FillReport report = last->second.report;  // decisions always start from the fill
  auto trial = gapless::apply_decisions(it->second, report, list);
  if (!trial) return error_value(trial.error());
  auto text = gapless::write_trial(*trial);
  if (!text) return error_value(text.error());
  const gapless::ReportContext names = read_context(context);
  val out = val::object();
  out.set("ok", true);
  out.set("xyz", float64_copy(trial->xyz));
  out.set("report", report_value(report, gapless::mm_per_unit(trial->units)));
  out.set("reportJson", gapless::report_json(*trial, report, last->second.options, names));
  out.set("summaryLine", gapless::summary_line(gapless::summary_row(names.file, *trial, report)));
  out.set("output", uint8_copy(*text));
  out.set("extension", std::string(gapless::format_extension(trial->source.format)));
  return out;
}

// The catch-all boundary: an exception never crosses into JS (it would arrive
// as a bare pointer and leak wasm stack).
template <class F>
val guarded(F&& body) {
  try {
    return body();
  } catch (const std::bad_alloc&) {
    return error_value("out of memory (the trial is too large for this browser tab)");
  } catch (const std::exception& e) {
    return error_value(std::string("internal error: ") + e.what());
  } catch (...) {
    return error_value("internal error (unknown exception)");
  }
}

val parse(const std::string& bytes, const val& read) {
  return guarded([&] { return parse_impl(bytes, read); });
}

// `context` is optional in JS (embind passes undefined for a missing
// trailing argument only when declared; the worker always passes it).
val fill_file(const std::string& bytes, const val& options, const val& progress,
              const val& context) {
  return guarded([&] { return fill_impl(bytes, options, progress, context); });
}

val open_trial(const std::string& bytes, const val& read) {
  return guarded([&] { return open_impl(bytes, read); });
}

val fill_opened(int handle, const val& options, const val& progress, const val& context) {
  return guarded([&] { return fill_opened_impl(handle, options, progress, context); });
}

val review(int handle, const val& decisions, const val& context) {
  return guarded([&] { return review_impl(handle, decisions, context); });
}

bool close_trial(int handle) {
  last_fills().erase(handle);
  return opened_trials().erase(handle) > 0;
}

std::string version() { return gapless::version(); }

// The core's option defaults, under the keys the page sends (no default is
// a literal in JS or HTML).
val defaults() { return options_value(gapless::default_options()); }

std::string summary_header() { return gapless::summary_header(); }

// A batch's summary line for a file the page did not fill (failed or
// cancelled) or any other row: {file, status, error, ...}.
std::string summary_line(const val& row) { return gapless::summary_line(read_summary_row(row)); }

}  // namespace

EMSCRIPTEN_BINDINGS(gapless) {
  emscripten::function("parse", &parse);
  emscripten::function("fillFile", &fill_file);
  emscripten::function("openTrial", &open_trial);
  emscripten::function("fillOpened", &fill_opened);
  emscripten::function("review", &review);
  emscripten::function("closeTrial", &close_trial);
  emscripten::function("version", &version);
  emscripten::function("defaults", &defaults);
  emscripten::function("summaryHeader", &summary_header);
  emscripten::function("summaryLine", &summary_line);
}
