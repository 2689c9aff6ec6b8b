#pragma once
// A sweep study (`kind: sweep`): a grid over any `--set` paths times N seeds of one scenario
// case, every run through the study's Executor (keyed runs, resume after kill -9, workers, MPI).
// Outputs: results.csv (a row per run), points.csv (a row per grid point: per key the mean over
// the completed, unjammed runs, its standard error and count; jammed and failed counts),
// study.json, figures (each key against the first axis, a line per value of the others) and
// report.html. Format in docs/study.md.
#include <yaml-cpp/yaml.h>

#include <map>
#include <string>
#include <vector>

#include "sandglass/study/executor.hpp"
#include "sandglass/study/study_file.hpp"

namespace sg::study {

struct SweepAxis {
  std::string path;                 // --set path
  std::vector<std::string> values;  // YAML text of each value, in file order
};

struct SweepDef {
  std::string file, base_dir;
  std::string name = "sweep";
  std::string case_path;           // scenario case, relative to base_dir
  std::vector<Override> set;       // applied to every run before the grid's
  std::vector<SweepAxis> grid;     // in file order: the first axis is the figures' x
  int seeds = 1;                   // replicates per point: seed, seed + 1, ...
  int seed = 1;
  std::string seed_key = "scenario.seed";
  std::vector<std::string> keys;   // numeric summary.json keys to tabulate
  // a run is jammed (its own outcome, never averaged) when jam_key is below jam_below; an empty
  // jam_key: no run is jammed
  std::string jam_key = "discharged_fraction";
  double jam_below = 0.95;
  std::vector<std::string> reductions;  // stated in the report
  // the file line of each key that names a --set path ("set.PATH", "grid.PATH", "seed_key")
  std::map<std::string, int> lines;
};

// An engine's InputError about one of the sweep's overrides restated at the sweep file's line.
InputError in_sweep_terms(const SweepDef& d, const InputError& e);

// Read a sweep study from its parsed root (the `kind: sweep` file); InputError file:line:key.
SweepDef parse_sweep(const YAML::Node& root, const std::string& file, const std::string& base_dir);

struct SweepRun {
  std::vector<size_t> point;  // index into each axis's values
  int seed = 0;
  RunResult result;
  bool jammed = false;
};

struct KeyStats {
  double mean = 0.0, stderr_ = 0.0;  // NaN when no run gave the key
  int n = 0;
};

struct SweepPoint {
  std::vector<size_t> point;
  std::vector<KeyStats> stats;  // per def.keys
  int completed = 0, jammed = 0, failed = 0;
};

struct SweepResults {
  SweepDef def;
  std::vector<SweepRun> runs;      // grid points in row-major order (last axis fastest), seeds
  std::vector<SweepPoint> points;  // the same order
  int runs_made = 0, runs_reused = 0;
  int runs_reanalysed = 0, runs_stale = 0;  // Executor::runs_reanalysed, runs_stale
  double wall_seconds = 0.0;
  std::string version;
};

// The grid's points in row-major order (the last axis fastest).
std::vector<std::vector<size_t>> grid_points(const SweepDef& d);
// Mean, standard error (sd / sqrt(n), 0 for one value) and count of the finite values.
KeyStats key_stats(const std::vector<double>& values);

// Every run of the grid in one batch, then the tables.
SweepResults run_sweep(const SweepDef& d, Executor& ex);

// results.csv, points.csv, study.json, the figures (python3 with matplotlib, fail soft) and
// report.html into out; returns the text printed at the end (a table of the points).
std::string write_sweep_outputs(const SweepResults& r, const std::string& out, bool figures);
std::string sweep_json(const SweepResults& r);

}  // namespace sg::study
