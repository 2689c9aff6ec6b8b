#pragma once
// `sandglass study [STUDY.yaml] [--out DIR] [--workers N] [--dry-run]`: everything behind the
// command line (apps/ only parses). Returns the process exit code.
#include <csignal>
#include <string>

namespace sg::study {

struct StudyCommand {
  std::string study_file;  // empty: the built-in default study
  std::string out_dir;     // empty: out/study
  int workers = 0;         // 0: one per core
  bool dry_run = false;
  double sample_seconds = 15.0;  // dry run: length of the timed sample
  std::string engine;            // the sandglass binary to run (default: this one)
  bool quiet = false;
  const volatile std::sig_atomic_t* stop = nullptr;
  std::string* error = nullptr;  // where set, the error message (also printed) goes here too
};

int study_command(const StudyCommand& cmd);

}  // namespace sg::study
