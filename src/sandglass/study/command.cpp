#include "sandglass/study/command.hpp"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "sandglass/core/error.hpp"
#include "sandglass/study/executor.hpp"
#include "sandglass/study/report.hpp"
#include "sandglass/study/study.hpp"
#include "sandglass/study/sweep.hpp"

namespace fs = std::filesystem;

namespace sg::study {
namespace {

struct CaseSize {
  long particles = -1;
  long long steps = -1;
};

CaseSize check_size(const std::string& engine, const std::string& case_path,
                    const std::vector<Override>& sets) {
  std::vector<std::string> a{engine, "check", case_path, "--json"};
  for (const Override& o : sets) {
    a.push_back("--set");
    a.push_back(o.path + "=" + o.value);
  }
  int code = 0;
  const std::string out = run_child(a, code);
  if (code != 0) engine_failed(engine, "check", case_path, sets, code, out);
  // `check --json`: one object (scenario/multi_run.hpp, check_case_json)
  CaseSize s;
  try {
    const YAML::Node j = YAML::Load(out);
    if (j["particles_total"] && !j["particles_total"].IsNull())
      s.particles = j["particles_total"].as<long>();
    if (j["steps"] && !j["steps"].IsNull()) s.steps = j["steps"].as<long long>();
  } catch (const YAML::Exception& e) {
    throw RunError(engine + " check --json " + case_path + ": unreadable answer (" + e.what() +
                   "): " + out);
  }
  return s;
}

// Every kind of override set the study will apply, checked by the engine before anything runs or
// is written: the study's `set:` with the level and seed keys, the calibrated parameters at both
// ends of their ranges, the centrifuge's keys. A bad path or value is refused at once (at its
// line of the study file, see in_study_terms), not when the sweep or the calibration reach it.
void check_overrides(const StudyDef& d, const std::string& engine, const std::string& case_path) {
  auto at_level = [&](double G) {
    std::vector<Override> sets = d.set;
    sets.push_back({d.level_key, fmt::format("{:.6g}", G)});
    sets.push_back({d.seed_key, std::to_string(d.seed)});
    return sets;
  };
  const double G = d.levels.front();
  check_size(engine, case_path, at_level(G));
  if (!d.stages.empty())
    for (const bool low : {true, false}) {
      std::vector<Override> sets = at_level(G);
      for (const CalibrationStage& st : d.stages)
        sets.push_back({st.parameter, fmt::format("{:.6g}", low ? st.lo : st.hi)});
      try {
        check_size(engine, case_path, sets);
      } catch (const InputError& e) {
        // about a calibrated parameter: say at which value of its range
        for (size_t k = 0; k < d.stages.size(); ++k)
          if (e.file() == "--set " + d.stages[k].parameter)
            throw InputError(
                e.file(), e.line(), e.key(),
                fmt::format("{} (checked at {:.6g}, the {} end of calibration[{}].range)",
                            e.reason(), low ? d.stages[k].lo : d.stages[k].hi, low ? "low" : "high",
                            k));
        throw;
      }
    }
  // every law's block, at each of its values, is a case the engine accepts
  for (const LawDef& law : d.laws)
    for (double v : law.values) {
      std::vector<Override> sets = at_level(G);
      sets.push_back({law.block, law_block_value(law, v)});
      check_size(engine, case_path, sets);
    }
  // every static test's case, as it is and with each law's block at its first value
  for (const StaticTest& t : d.statics) {
    check_size(engine, t.case_path, {});
    for (const LawDef& law : d.laws)
      check_size(engine, t.case_path, {{t.block, law_block_value(law, law.values.front())}});
  }
  if (d.centrifuge) {
    std::vector<Override> sets = at_level(d.centrifuge_level);
    sets.push_back({d.mode_key, "centrifuge"});
    sets.push_back({d.radius_key, fmt::format("{:.6g}", d.centrifuge_radius)});
    check_size(engine, case_path, sets);
  }
}

// Run one case for `seconds` of wall time, stop it (SIGTERM: it checkpoints and writes its
// summary) and return its particle-steps per second.
double timed_sample(const std::string& engine, const std::string& case_text, const std::string& dir,
                    double seconds) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  { std::ofstream(dir + "/case.yaml") << case_text; }
  const pid_t pid =
      spawn({engine, "run", dir + "/case.yaml", "--out", dir, "--threads", "1", "--quiet"},
            dir + "/log.txt");
  const auto t0 = std::chrono::steady_clock::now();
  int status = 0;
  bool ended = false;
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < seconds) {
    if (waitpid(pid, &status, WNOHANG) == pid) {
      ended = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (!ended) {
    kill(pid, SIGTERM);
    waitpid(pid, &status, 0);
  }
  try {  // the run's summary.json (JSON is YAML)
    const YAML::Node j = YAML::LoadFile(dir + "/summary.json");
    if (j["particle_steps_per_second"] && !j["particle_steps_per_second"].IsNull())
      return j["particle_steps_per_second"].as<double>();
  } catch (const YAML::Exception&) {
  }
  return 0.0;
}

std::string duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  if (s >= 3600) return fmt::format("{:.1f} h", s / 3600);
  if (s >= 60) return fmt::format("{:.1f} min", s / 60);
  return fmt::format("{:.0f} s", s);
}

int dry_run(const StudyDef& d, const std::string& engine, const std::string& case_path,
            const std::string& out, int workers, int ranks, double sample_seconds) {
  std::printf("study %s: %zu levels, case %s\n", d.file.c_str(), d.levels.size(),
              case_path.c_str());
  std::vector<CaseSize> sizes;
  for (double G : d.levels) {
    std::vector<Override> sets = d.set;
    sets.push_back({d.level_key, fmt::format("{:.6g}", G)});
    sets.push_back({d.seed_key, std::to_string(d.seed)});
    sizes.push_back(check_size(engine, case_path, sets));
  }
  int law_runs = 0;
  for (const LawDef& law : d.laws) law_runs += static_cast<int>(law.values.size()) * law.seeds;
  std::vector<Override> first = d.set;
  first.push_back({d.level_key, fmt::format("{:.6g}", d.levels.back())});
  first.push_back({d.seed_key, std::to_string(d.seed)});
  std::printf("timed sample: the run at G = %.4g for %.0f s of wall time...\n", d.levels.back(),
              sample_seconds);
  std::fflush(stdout);
  const double pps = timed_sample(engine, expand_case(engine, case_path, first),
                                  out + "/dry-run-sample", sample_seconds);
  std::printf("  %.4g particle-steps per second on one thread\n\n", pps);
  std::printf("%-10s %10s %12s %12s %s\n", "G", "particles", "steps (max)", "est. time",
              "runs (at most)");
  int per_level = d.sweep_seeds + (d.validation ? 1 : 0) + law_runs;
  for (const CalibrationStage& s : d.stages) per_level += s.max_runs + 1;
  double total = 0.0;
  int nruns = 0;
  for (size_t k = 0; k < d.levels.size(); ++k) {
    const double t = pps > 0 ? static_cast<double>(sizes[k].particles) *
                                   static_cast<double>(sizes[k].steps) / pps
                             : NAN;
    int n = per_level;
    if (d.centrifuge && std::fabs(d.levels[k] - d.centrifuge_level) < 1e-9) n += 2;
    total += t * n;
    nruns += n;
    std::printf("%-10.4g %10ld %12lld %12s %d\n", d.levels[k], sizes[k].particles, sizes[k].steps,
                duration(t).c_str(), n);
  }
  std::printf(
      "\nat most %d runs (sweep %d, calibration up to %d per level and stage, validation "
      "%d, centrifuge %d, laws %d, static tests %d, not in the cost below); fewer when the "
      "calibration converges early\n",
      nruns, static_cast<int>(d.levels.size()) * d.sweep_seeds,
      d.stages.empty() ? 0 : d.stages[0].max_runs + 1,
      d.validation ? static_cast<int>(d.levels.size()) : 0, d.centrifuge ? 2 : 0,
      law_runs * static_cast<int>(d.levels.size()),
      static_cast<int>(d.statics.size() * (d.laws.size() + 1)));
  std::printf(
      "estimated cost: %s of single-thread CPU time at most; %s of wall time on %d "
      "worker(s) x %d rank(s) (steps are an upper bound where a phase ends early)\n",
      duration(total).c_str(), duration(total / (workers * ranks)).c_str(), workers, ranks);
  return 0;
}

// A kind's body with its errors turned into the command's messages and exit codes: bad input
// (restated in the study file's terms by restate) 2, a stop by a signal 128 + signal, else 1.
template <class Body, class Restate>
int guarded(const StudyCommand& cmd, Body body, Restate restate) {
  try {
    return body();
  } catch (const InputError& e) {
    const InputError said = restate(e);
    std::fprintf(stderr, "error: %s\n", said.what());
    if (cmd.error) *cmd.error = said.what();
    return 2;
  } catch (const StudyInterrupted& e) {
    std::fprintf(stderr, "sandglass study: %s\n", e.what());
    return cmd.stop && *cmd.stop ? 128 + static_cast<int>(*cmd.stop) : 130;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    if (cmd.error) *cmd.error = e.what();
    return 1;
  }
}

// The gravity study (kind: gravity, the default): the reference's Section 4.
// The executor's options for a study command's runs on this rank (both kinds).
ProcessOptions process_options(const StudyCommand& cmd, const std::string& engine,
                               const std::string& case_path, const std::string& out, int workers,
                               int rank, int ranks) {
  ProcessOptions po;
  po.engine = engine;
  po.case_path = case_path;
  po.out_dir = out;
  po.workers = workers;
  po.stop = cmd.stop;
  po.live = isatty(2) && rank == 0;
  po.quiet = cmd.quiet || rank != 0;
  po.rank = rank;
  po.nranks = ranks;
  return po;
}

int gravity_command(const StudyCommand& cmd, int rank, int ranks) {
  StudyDef d;  // outside the body: an engine's error about an override is restated in its terms
  return guarded(
      cmd,
      [&]() -> int {
        d = cmd.study_file.empty() ? load_study_text(default_study_text(), kBuiltInStudyName, ".")
                                   : load_study_file(cmd.study_file);
        const std::string out = cmd.out_dir.empty() ? "out/study" : cmd.out_dir;
        const std::string engine = cmd.engine.empty() ? self_executable() : cmd.engine;
        std::string case_path;
        if (cmd.study_file.empty() && d.case_path == "hourglass.yaml") {
          fs::create_directories(out + "/inputs");
          case_path = out + "/inputs/case.yaml";  // the built-in study's built-in case
          if (rank == 0) std::ofstream(case_path) << default_study_case_text();
        } else {
          const auto at = d.lines.find(d.case_path.empty() ? "(top level)" : "case");
          const int line = at == d.lines.end() ? 0 : at->second;
          if (d.case_path.empty())
            throw InputError(d.file, line, "case", "missing required key (the scenario case file)");
          case_path = fs::path(d.case_path).is_absolute()
                          ? d.case_path
                          : (fs::path(d.base_dir) / d.case_path).lexically_normal().string();
          if (!fs::is_regular_file(case_path))
            throw InputError(d.file, line, "case", "no such file: " + case_path);
          check_overrides(d, engine, case_path);  // before the output directory is made
          fs::create_directories(out + "/inputs");
          if (rank == 0)
            fs::copy_file(case_path, out + "/inputs/case.yaml",
                          fs::copy_options::overwrite_existing);
        }
        {
          std::ifstream in(case_path);
          std::stringstream ss;
          ss << in.rdbuf();
          d.case_text = cmd.study_file.empty() && d.case_path == "hourglass.yaml"
                            ? default_study_case_text()
                            : ss.str();
        }
        if (rank == 0)
          std::ofstream(out + "/inputs/study.yaml")
              << (cmd.study_file.empty() ? default_study_text() : [&] {
                   std::ifstream in(cmd.study_file);
                   std::stringstream ss;
                   ss << in.rdbuf();
                   return ss.str();
                 }());
        const unsigned hw = std::thread::hardware_concurrency();
        const int workers = cmd.workers > 0 ? cmd.workers : static_cast<int>(hw > 0 ? hw : 1);
        if (cmd.dry_run)
          return rank == 0 ? dry_run(d, engine, case_path, out, workers, ranks, cmd.sample_seconds)
                           : 0;
        ProcessOptions po = process_options(cmd, engine, case_path, out, workers, rank, ranks);
        po.base_sets = d.set;
        if (rank == 0)
          std::fprintf(stderr, "sandglass study: %s: %zu levels, %d worker(s)%s, output in %s\n",
                       d.file.c_str(), d.levels.size(), workers,
                       ranks > 1 ? fmt::format(" x {} MPI ranks", ranks).c_str() : "", out.c_str());
        auto ex = make_process_executor(po);
        StudyResults r = run_study(d, *ex);
        r.workers = workers;
        r.ranks = ranks;
        if (rank == 0) {
          const ReportFiles rf = write_report(r, out);
          if (!rf.figures)
            std::fprintf(stderr, "sandglass study: figures not drawn: %s\n",
                         rf.figure_message.c_str());
          std::printf("%s", summary_text(r, out).c_str());
        }
        return 0;
      },
      [&](const InputError& e) { return in_study_terms(d, e); });
}

// A sweep (kind: sweep): a grid of --set values times seeds (sweep.hpp).
int sweep_command(const StudyCommand& cmd, const YAML::Node& root, int rank, int ranks) {
  SweepDef d;  // outside the body: an engine's error about an override is restated in its terms
  return guarded(
      cmd,
      [&]() -> int {
        const std::string base_dir = fs::path(cmd.study_file).parent_path().empty()
                                         ? "."
                                         : fs::path(cmd.study_file).parent_path().string();
        d = parse_sweep(root, cmd.study_file, base_dir);
        const std::string out = cmd.out_dir.empty() ? "out/study" : cmd.out_dir;
        const std::string case_path =
            fs::path(d.case_path).is_absolute()
                ? d.case_path
                : (fs::path(d.base_dir) / d.case_path).lexically_normal().string();
        if (!fs::exists(case_path))
          throw InputError(d.file, root["case"].Mark().line + 1, "case",
                           "no such file: " + case_path);
        const unsigned hw = std::thread::hardware_concurrency();
        const int workers = cmd.workers > 0 ? cmd.workers : static_cast<int>(hw > 0 ? hw : 1);
        const std::string engine = cmd.engine.empty() ? self_executable() : cmd.engine;
        const auto points = grid_points(d);
        auto sets_of = [&](const std::vector<size_t>& pt) {
          std::vector<Override> sets = d.set;
          for (size_t a = 0; a < d.grid.size(); ++a)
            sets.push_back({d.grid[a].path, d.grid[a].values[pt[a]]});
          sets.push_back({d.seed_key, std::to_string(d.seed)});
          return sets;
        };
        // every value of every axis checked by the engine before anything is written or run: a bad
        // one is named at its line of the sweep file
        for (size_t a = 0; a < d.grid.size(); ++a)
          for (size_t v = 0; v < d.grid[a].values.size(); ++v) {
            std::vector<size_t> pt(d.grid.size(), 0);
            pt[a] = v;
            if (v > 0 || a == 0) check_size(engine, case_path, sets_of(pt));
          }
        fs::create_directories(out + "/inputs");
        if (rank == 0) {
          fs::copy_file(case_path, out + "/inputs/case.yaml", fs::copy_options::overwrite_existing);
          fs::copy_file(cmd.study_file, out + "/inputs/study.yaml",
                        fs::copy_options::overwrite_existing);
        }
        if (cmd.dry_run) {
          if (rank != 0) return 0;
          std::printf("sweep %s: %zu points x %d seed(s) = %zu runs, case %s\n", d.file.c_str(),
                      points.size(), d.seeds, points.size() * static_cast<size_t>(d.seeds),
                      case_path.c_str());
          std::vector<CaseSize> sizes;
          for (const auto& pt : points) sizes.push_back(check_size(engine, case_path, sets_of(pt)));
          std::printf("timed sample: the first point for %.0f s of wall time...\n",
                      cmd.sample_seconds);
          std::fflush(stdout);
          const double pps =
              timed_sample(engine, expand_case(engine, case_path, sets_of(points[0])),
                           out + "/dry-run-sample", cmd.sample_seconds);
          std::printf("  %.4g particle-steps per second on one thread\n\n", pps);
          double total = 0.0;
          for (size_t q = 0; q < points.size(); ++q) {
            std::string line;
            for (size_t a = 0; a < d.grid.size(); ++a)
              line += (a ? ", " : "") + d.grid[a].path + "=" + d.grid[a].values[points[q][a]];
            const double t = pps > 0 ? static_cast<double>(sizes[q].particles) *
                                           static_cast<double>(sizes[q].steps) / pps
                                     : NAN;
            total += t * d.seeds;
            std::printf("  %s: %ld particles, %lld steps at most, %s a run\n", line.c_str(),
                        sizes[q].particles, sizes[q].steps, duration(t).c_str());
          }
          std::printf(
              "\nestimated cost: %.3g core-hours (%s of single-thread CPU time at most); %s of "
              "wall "
              "time on %d worker(s) x %d rank(s)\n",
              total / 3600.0, duration(total).c_str(), duration(total / (workers * ranks)).c_str(),
              workers, ranks);
          return 0;
        }
        ProcessOptions po = process_options(cmd, engine, case_path, out, workers, rank, ranks);
        if (rank == 0)
          std::fprintf(stderr,
                       "sandglass study: %s: sweep of %zu points x %d seed(s), %d worker(s)%s, "
                       "output in %s\n",
                       d.file.c_str(), points.size(), d.seeds, workers,
                       ranks > 1 ? fmt::format(" x {} MPI ranks", ranks).c_str() : "", out.c_str());
        auto ex = make_process_executor(po);
        const SweepResults r = run_sweep(d, *ex);
        if (rank == 0) std::printf("%s", write_sweep_outputs(r, out, true).c_str());
        return 0;
      },
      [&](const InputError& e) { return in_sweep_terms(d, e); });
}

// The study kinds: `kind:` in a study file picks one (gravity when absent). A new kind is a
// command function and a row here.
struct StudyKind {
  const char* name;
  int (*command)(const StudyCommand& cmd, const YAML::Node& root, int rank, int ranks);
};
const StudyKind kKinds[] = {
    {"gravity", [](const StudyCommand& c, const YAML::Node&, int rank,
                   int ranks) { return gravity_command(c, rank, ranks); }},
    {"sweep", sweep_command},
};

}  // namespace

int study_command(const StudyCommand& cmd) {
  const bool mpi = init_mpi_if_launched();
  const int rank = mpi_rank(), ranks = mpi_size();
  struct Fin {
    ~Fin() { finalize_mpi(); }
  } fin;
  if (!mpi && std::getenv("OMPI_COMM_WORLD_SIZE") &&
      std::atoi(std::getenv("OMPI_COMM_WORLD_SIZE")) > 1) {
    std::fprintf(stderr,
                 "error: started by mpirun, but this sandglass was built without MPI "
                 "(install libopenmpi-dev and rebuild)\n");
    return 2;
  }
  YAML::Node root;
  std::string kind = "gravity";
  try {
    if (!cmd.study_file.empty()) {
      std::ifstream in(cmd.study_file);
      if (!in) throw InputError(cmd.study_file, 0, "(file)", "cannot open the study file");
      std::stringstream ss;
      ss << in.rdbuf();
      try {
        root = YAML::Load(ss.str());
      } catch (const YAML::ParserException& e) {
        throw InputError(cmd.study_file, e.mark.line + 1, "(yaml)", e.msg);
      }
      if (root.IsMap() && root["kind"]) {
        const YAML::Node k = root["kind"];
        std::string known;
        for (const StudyKind& sk : kKinds)
          known += std::string(known.empty() ? "" : ", ") + sk.name;
        if (!k.IsScalar())
          throw InputError(cmd.study_file, k.Mark().line + 1, "kind", "expected one of: " + known);
        kind = k.Scalar();
        if (std::none_of(std::begin(kKinds), std::end(kKinds),
                         [&](const StudyKind& sk) { return kind == sk.name; }))
          throw InputError(cmd.study_file, k.Mark().line + 1, "kind",
                           "unknown study kind '" + kind + "' (known: " + known + ")");
      }
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    if (cmd.error) *cmd.error = e.what();
    return 2;
  }
  for (const StudyKind& sk : kKinds)
    if (kind == sk.name) return sk.command(cmd, root, rank, ranks);
  return 2;
}

}  // namespace sg::study
