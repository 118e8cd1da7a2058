// A batch: several files, or folders of them, filled into an output folder.
// Folders are searched recursively for marker files (.trc .c3d .csv .tsv;
// hidden files and folders skipped) and their relative paths are kept under
// the output folder. Outputs that are newer than their input and were written
// by this version with these options are skipped (a run cut off resumes);
// --force redoes them. --jobs N fills N files at a time. summary.csv in the
// output folder is updated under a lock, so batches and parallel jobs into
// one folder merge their rows.
#pragma once

#include <string>
#include <vector>

#include "gapless/fill.h"
#include "fill_file.h"
#include "gapless/io.h"

namespace gapless::cli {

struct BatchOptions {
  std::string out_dir, report_dir;  // report_dir "" = no reports
  int jobs = 1;
  // --threads as given; 0: the default for the jobs that run at once (fewer
  // than --jobs when there are fewer files).
  int threads = 0;
  bool force = false;
  // --train: the trials every file trains on (null: none), and their paths
  // (in the outputs' stamps; never overwritten).
  const std::vector<TrainingFile>* train = nullptr;
  std::vector<std::string> train_paths;
};

// Returns the exit code of the batch (the worst over its files).
int run_batch(const std::vector<std::string>& inputs, const FillOptions& fill,
              const ReadOptions& read, const BatchOptions& batch);

}  // namespace gapless::cli
