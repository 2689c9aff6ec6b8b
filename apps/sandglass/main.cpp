// sandglass command line: run a case file (or the built-in default case).
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <string>
#include <vector>

#include "sandglass/core/error.hpp"
#include "sandglass/run/load_case.hpp"
#include "sandglass/run/run_file.hpp"
#include "sandglass/run/runner.hpp"
#include "sandglass/scenario/multi_run.hpp"
#include "sandglass/study/command.hpp"

namespace {
// The only global: a signal handler can reach nothing else.
volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int sig) {
  g_stop = sig;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sandglass: discrete element simulation of granular material under any gravity"};
  app.require_subcommand(1);
  std::string case_path;
  sg::RunOptions options;
  bool quiet = false;
  CLI::App* run = app.add_subcommand("run", "Run a case file (the built-in default case if none)");
  run->add_option("case", case_path, "Case file (YAML)")->check(CLI::ExistingFile);
  run->add_option("--out", options.out_dir, "Output directory (overrides output.directory)");
  run->add_option("--threads", options.threads, "OpenMP threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  run->add_flag("--quiet", quiet, "No progress line");
  std::string resume_dir;
  run->add_option("--resume", resume_dir,
                  "Continue the run in this output directory from its checkpoint")
      ->check(CLI::ExistingDirectory);
  CLI::App* check = app.add_subcommand("check", "Read and validate a case file, run nothing");
  check->add_option("case", case_path, "Case file (YAML)")->required()->check(CLI::ExistingFile);
  bool check_json = false;
  check->add_flag("--json", check_json,
                  "Print the findings as one JSON object (particles, pours, walls, step, steps)");
  CLI::App* expand =
      app.add_subcommand("expand",
                         "Print the complete plain case (YAML) that run would run: --set applied, "
                         "scenario expanded");
  expand->add_option("case", case_path, "Case file (YAML)")->required()->check(CLI::ExistingFile);
  std::vector<std::string> sets;
  for (CLI::App* sub : {run, check, expand})
    sub->add_option("--set", sets,
                    "Override a key: PATH=VALUE, PATH dotted with list indices "
                    "(interactions[0].adhesion.fraction=0.5), VALUE as YAML; repeatable")
        ->take_all()
        ->allow_extra_args(false);
  std::string stl_dir = "walls_stl";
  CLI::App* walls = app.add_subcommand("export-walls", "Write each wall of a case as STL (t = 0)");
  walls->add_option("case", case_path, "Case file (YAML)")->required()->check(CLI::ExistingFile);
  walls->add_option("--out", stl_dir, "Directory for wall_K.stl (default walls_stl)");
  sg::study::StudyCommand study_cmd;
  CLI::App* study =
      app.add_subcommand("study", "Run a gravity study (the built-in default study if no file)");
  study->add_option("study", study_cmd.study_file, "Study file (YAML)")->check(CLI::ExistingFile);
  study->add_option("--out", study_cmd.out_dir, "Output directory (default out/study)");
  study
      ->add_option("--workers", study_cmd.workers,
                   "Concurrent single-threaded runs (default: one per core)")
      ->check(CLI::Range(1, 4096));
  study->add_flag("--dry-run", study_cmd.dry_run,
                  "Print the runs, their particle counts and a cost estimate; run nothing");
  study
      ->add_option("--sample-seconds", study_cmd.sample_seconds,
                   "Dry run: wall seconds of the timed sample (default 15)")
      ->check(CLI::Range(1.0, 3600.0));
  study->add_flag("--quiet", study_cmd.quiet, "No progress lines");
  study
      ->add_option("--engine", study_cmd.engine,
                   "sandglass binary for the runs (default: this one)")
      ->group("");  // hidden: tests use a fake engine
  CLI11_PARSE(app, argc, argv);
  if (study->parsed()) {
    study_cmd.stop = &g_stop;
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    return sg::study::study_command(study_cmd);
  }

  try {
    options.progress = !quiet;
    options.stop = &g_stop;
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    sg::RunSummary s;
    std::string dir;
    if (!resume_dir.empty() && !options.out_dir.empty()) {
      std::fprintf(stderr,
                   "error: --out cannot be combined with --resume (the run continues in "
                   "its own directory)\n");
      return 2;
    }
    std::vector<sg::Override> overrides;
    for (const std::string& a : sets) overrides.push_back(sg::parse_override(a));
    if (expand->parsed()) {
      // a multi-run scenario (direct_shear) expands to its sub-cases (scenario/multi_run.hpp)
      const auto multi = sg::scenario::open_multi_run(case_path, overrides);
      std::fputs(multi ? multi->type->multi_run->expand(multi->rd, multi->root, multi->base_dir)
                             .c_str()
                       : sg::expand_case_file(case_path, overrides).c_str(),
                 stdout);
      return 0;
    }
    if (check->parsed()) {
      std::fputs(check_json ? sg::scenario::check_case_json(case_path, overrides).c_str()
                            : sg::scenario::check_case_file(case_path, overrides).c_str(),
                 stdout);
      return 0;
    }
    if (walls->parsed()) {
      const sg::Case c = sg::load_case_file(case_path, overrides);
      sg::write_walls_stl(c.model, c.state, stl_dir);
      std::printf("%zu walls written to %s/wall_K.stl\n", c.model.walls.size(), stl_dir.c_str());
      return 0;
    }
    if (!resume_dir.empty()) {
      dir = resume_dir;
      std::fprintf(stderr, "sandglass: resuming the run in %s\n", dir.c_str());
      s = sg::resume_run(resume_dir, case_path, options, overrides);
    } else {
      const sg::FileRunResult r = sg::run_file(case_path, overrides, options, true);
      dir = r.directory;
      if (r.multi) {
        if (r.status == "interrupted") return 128 + static_cast<int>(g_stop);
        return r.status == "completed" ? 0 : 3;
      }
      s = r.summary;
    }
    if (s.status == "interrupted") {
      std::fprintf(stderr, "sandglass: %s\n", s.message.c_str());
      return 128 + static_cast<int>(g_stop);
    }
    std::fprintf(stderr,
                 "sandglass: done: %lld steps in %.2f s (%.3g particle-steps/s, %d threads); "
                 "output in %s\n",
                 static_cast<long long>(s.steps), s.wall_seconds, s.particle_steps_per_second,
                 s.threads, dir.c_str());
    return 0;
  } catch (const sg::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const sg::RunError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
