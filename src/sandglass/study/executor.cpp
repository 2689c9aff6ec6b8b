#include "sandglass/study/executor.hpp"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "sandglass/core/error.hpp"
#include "sandglass/core/hash.hpp"
#include "sandglass/io/output.hpp"
#include "sandglass/run/child.hpp"
#include "sandglass/run/reanalyse.hpp"
#include "sandglass/run/runner.hpp"
#include "sandglass/scenario/scenario.hpp"

namespace fs = std::filesystem;

namespace sg::study {

std::optional<double> RunResult::get(const std::string& k) const {
  const auto it = values.find(k);
  if (it == values.end() || !std::isfinite(it->second)) return std::nullopt;
  return it->second;
}

std::string run_key(const std::string& text) {
  uint64_t h = kFnvOffset;
  fnv1a(h, text.data(), text.size());
  return fmt::format("{:016x}", h);
}

std::string self_executable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("sandglass") : p.string();
}

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> cli_args(const std::string& engine, const std::string& verb,
                                  const std::string& case_path, const std::vector<Override>& sets) {
  std::vector<std::string> a{engine, verb, case_path};
  for (const Override& o : sets) {
    a.push_back("--set");
    a.push_back(o.path + "=" + o.value);
  }
  return a;
}

std::string format_duration(double s) {
  if (!(s >= 0.0) || !std::isfinite(s)) return "?";
  const long t = std::lround(s);
  if (t >= 3600) return fmt::format("{}h{:02d}m", t / 3600, static_cast<int>((t % 3600) / 60));
  if (t >= 60) return fmt::format("{}m{:02d}s", t / 60, static_cast<int>(t % 60));
  return fmt::format("{}s", t);
}

// One line per result, fields separated by \x1f, summary values by \x1e (MPI exchange).
std::string serialize(const std::vector<std::pair<size_t, RunResult>>& rs) {
  std::string o;
  for (const auto& [i, r] : rs) {
    std::string vals;
    for (const auto& [k, v] : r.values) vals += fmt::format("{}={:.17g}\x1e", k, v);
    std::string msg = r.message;
    std::replace(msg.begin(), msg.end(), '\n', ' ');
    o += fmt::format("{}\x1f{}\x1f{}\x1f{}\x1f{}\x1f{:.17g}\x1f{}\x1f{}\n", i, r.key, r.dir,
                     r.status, msg, r.wall_seconds, r.reused ? 1 : 0, vals);
  }
  return o;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : s) {
    if (ch == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

void deserialize(const std::string& text, std::vector<RunResult>& into) {
  for (const std::string& line : split(text, '\n')) {
    const auto f = split(line, '\x1f');
    if (f.size() < 7) continue;
    const size_t i = std::stoul(f[0]);
    if (i >= into.size()) continue;
    RunResult r;
    r.key = f[1];
    r.dir = f[2];
    r.status = f[3];
    r.message = f[4];
    r.wall_seconds = std::stod(f[5]);
    r.reused = f[6] == "1";
    if (f.size() > 7)
      for (const std::string& kv : split(f[7], '\x1e')) {
        const size_t eq = kv.find('=');
        if (eq != std::string::npos) r.values[kv.substr(0, eq)] = std::stod(kv.substr(eq + 1));
      }
    into[i] = r;
  }
}

}  // namespace

namespace {

// args run to their end: their stdout returned, their stderr in messages, the exit code in code.
std::string run_child_apart(const std::vector<std::string>& args, int& code,
                            std::string& messages) {
  int fds[2];
  if (pipe(fds) != 0) throw RunError("pipe failed");
  const std::string err = (fs::temp_directory_path() /
                           fmt::format("sandglass-child-{}.log", static_cast<long>(getpid())))
                              .string();
  const pid_t pid = spawn(args, err, fds[1]);
  close(fds[1]);
  std::string out;
  char buf[65536];
  for (;;) {
    const ssize_t n = read(fds[0], buf, sizeof buf);
    if (n > 0) {
      out.append(buf, static_cast<size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  close(fds[0]);
  code = wait_child(pid);
  messages = read_text(err);
  fs::remove(err);
  return out;
}

}  // namespace

std::string run_child(const std::vector<std::string>& args, int& code) {
  std::string messages;
  const std::string out = run_child_apart(args, code, messages);
  return out + messages;
}

std::optional<RunResult> read_finished_run(const std::string& dir) {
  const std::string path = dir + "/summary.json";
  if (!fs::exists(path)) return std::nullopt;
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception&) {
    return std::nullopt;
  }
  if (!root.IsMap() || !root["status"]) return std::nullopt;
  RunResult r;
  r.dir = dir;
  r.key = fs::path(dir).filename().string();
  r.status = root["status"].as<std::string>("");
  if (r.status != "completed" && r.status != "failed") return std::nullopt;
  if (root["message"] && root["message"].IsScalar()) r.message = root["message"].Scalar();
  for (const auto& kv : root) {
    if (!kv.first.IsScalar() || !kv.second.IsScalar()) continue;
    try {
      const double v = kv.second.as<double>();
      r.values[kv.first.Scalar()] = v;
    } catch (const YAML::Exception&) {
    }
  }
  r.wall_seconds = r.get("wall_seconds").value_or(0.0);
  return r;
}

bool refresh_analysis(RunResult& r, bool& stale) {
  stale = false;
  if (!r.ok()) return false;
  std::string type;  // the scenario whose analysis made the results (a text key)
  try {
    const YAML::Node root = YAML::LoadFile(r.dir + "/summary.json");
    if (root["scenario"] && root["scenario"].IsScalar()) type = root["scenario"].Scalar();
  } catch (const YAML::Exception&) {
    return false;
  }
  const scenario::ScenarioType* t = scenario::find_type(type);
  if (!t || !t->analyze) return false;
  if (r.get("analysis_version").value_or(0.0) >= t->analysis_version) return false;
  if (!fs::exists(r.dir + "/" + kCheckpointFile)) {
    stale = true;
    return false;
  }
  try {
    reanalyse_run(r.dir);
  } catch (const RunError&) {
    // a checkpoint this engine cannot read (another format version, damaged): like none
    stale = true;
    return false;
  }
  const std::optional<RunResult> fresh = read_finished_run(r.dir);
  if (!fresh) throw RunError(r.dir + "/summary.json: unreadable after its re-analysis");
  const bool reused = r.reused;
  r = *fresh;
  r.reused = reused;
  return true;
}

std::string expand_case(const std::string& engine, const std::string& case_path,
                        const std::vector<Override>& sets) {
  int code = 0;
  std::string messages;
  const std::string out =
      run_child_apart(cli_args(engine, "expand", case_path, sets), code, messages);
  if (code != 0) engine_failed(engine, "expand", case_path, sets, code, messages);
  return out;
}

std::optional<InputError> parse_engine_error(const std::string& output) {
  // FILE is "--set PATH" (no line) or a file name (with one); KEY holds no "': "
  static const std::regex form(R"(^error: (.+?)(?::(\d+))?: key '(.*?)': (.*)$)");
  std::optional<InputError> found;
  std::istringstream in(output);
  std::string line;
  std::smatch m;
  while (std::getline(in, line))
    if (std::regex_match(line, m, form))
      found.emplace(m[1].str(), m[2].matched ? std::stoi(m[2].str()) : 0, m[3].str(), m[4].str());
  return found;
}

void engine_failed(const std::string& engine, const std::string& verb, const std::string& case_path,
                   const std::vector<Override>& sets, int code, const std::string& output) {
  std::string with;
  for (const Override& o : sets)
    with += (with.empty() ? "--set " : " --set ") + o.path + "=" + o.value;
  const std::string what = with.empty() ? case_path : case_path + " " + with;
  std::string why;  // the last error line, whole
  {
    std::istringstream in(output);
    std::string line;
    while (std::getline(in, line))
      if (line.rfind("error: ", 0) == 0) why = line.substr(7);
    if (why.empty()) why = output.empty() ? "no message" : output;
  }
  if (code == 2) {
    if (std::optional<InputError> e = parse_engine_error(output)) {
      if (e->file().rfind("--set ", 0) == 0) throw *e;  // about one override: it says which
      throw InputError(e->file(), e->line(), e->key(),
                       with.empty() ? e->reason() : e->reason() + " (with " + with + ")");
    }
    throw InputError(case_path, 0, "(" + verb + ")", why + " [" + verb + " " + what + "]");
  }
  throw RunError(fmt::format("`{} {} {}` failed (exit {}): {}", engine, verb, what, code, why));
}

namespace {

class ProcessExecutor final : public Executor {
 public:
  explicit ProcessExecutor(const ProcessOptions& o) : opt_(o) {
    if (opt_.engine.empty()) opt_.engine = self_executable();
    opt_.workers = std::max(1, opt_.workers);
    fs::create_directories(opt_.out_dir + "/runs");
  }

  void set_expected_total(int total) override { expected_total_ = total; }
  int runs_made() const override { return made_; }
  int runs_reused() const override { return reused_; }
  int runs_reanalysed() const override { return reanalysed_; }
  int runs_stale() const override { return stale_; }

  std::vector<RunResult> execute(const std::vector<RunRequest>& batch) override {
    std::vector<RunResult> results(batch.size());
    std::vector<std::pair<size_t, RunResult>> mine;
    // identical requests (same key) run once: the first owner runs, the rest copy
    std::vector<std::string> keys(batch.size()), texts(batch.size());
    std::vector<std::vector<std::string>> wholes(batch.size());
    for (size_t i = 0; i < batch.size(); ++i) {
      const bool own = batch[i].case_path.empty();
      const std::string& case_path = own ? opt_.case_path : batch[i].case_path;
      std::vector<Override> sets = own ? opt_.base_sets : std::vector<Override>{};
      sets.insert(sets.end(), batch[i].sets.begin(), batch[i].sets.end());
      std::string id = own ? "" : "case=" + case_path + "\n";
      for (const Override& o : sets) id += o.path + "=" + o.value + "\n";
      auto it = expanded_.find(id);
      if (it == expanded_.end()) {
        Expanded e;
        e.text = expand_case(opt_.engine, case_path, sets);
        if (YAML::LoadAll(e.text).size() > 1) {
          // a multi-run scenario (direct_shear): its expansion is a stream of sub-cases, which
          // `run` refuses; the run is the case file itself with its overrides, run whole, and
          // its case.yaml the stream for the record
          e.whole = cli_args(opt_.engine, "run", case_path, sets);
          e.text = "# a multi-run case: its sub-cases as `sandglass expand` prints them. It runs "
                   "whole, as\n#   sandglass run " +
                   case_path + (sets.empty() ? "" : " --set ...") + " --out DIR\n" + e.text;
        }
        e.key = run_key(e.text);
        it = expanded_.emplace(id, std::move(e)).first;
      }
      keys[i] = it->second.key;
      texts[i] = it->second.text;
      wholes[i] = it->second.whole;
    }
    // costliest first (stable: equal or unknown costs keep the batch's order), the same order on
    // every rank
    std::vector<size_t> order(batch.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return batch[a].cost > batch[b].cost; });
    std::vector<size_t> todo;  // one index of each distinct key that is this rank's
    std::set<std::string> seen;
    size_t distinct = 0;
    for (size_t i : order) {
      if (!seen.insert(keys[i]).second) continue;
      if (static_cast<int>(distinct++ % static_cast<size_t>(opt_.nranks)) == opt_.rank)
        todo.push_back(i);
    }
    run_local(batch, keys, texts, wholes, todo, mine);
    std::vector<RunResult> first(batch.size());
    if (opt_.nranks > 1) {
      for (const std::string& s : allgather_strings(serialize(mine))) deserialize(s, first);
    } else {
      for (auto& [i, r] : mine) first[i] = r;
    }
    std::map<std::string, RunResult> by_key;
    for (size_t i = 0; i < batch.size(); ++i)
      if (!first[i].key.empty()) by_key[first[i].key] = first[i];
    for (size_t i = 0; i < batch.size(); ++i) {
      const auto it = by_key.find(keys[i]);
      if (it == by_key.end()) throw RunError("internal: no result for run " + keys[i]);
      results[i] = it->second;
    }
    return results;
  }

 private:
  struct Job {
    size_t index = 0;
    std::string key, dir, label;
    pid_t pid = -1;
    bool resumed = false;
    std::vector<std::string> whole;  // a multi-run case: `run CASE --set ...` (no --out yet)
    std::chrono::steady_clock::time_point start;
  };

  void run_local(const std::vector<RunRequest>& batch, const std::vector<std::string>& keys,
                 const std::vector<std::string>& texts,
                 const std::vector<std::vector<std::string>>& wholes,
                 const std::vector<size_t>& todo, std::vector<std::pair<size_t, RunResult>>& mine) {
    std::vector<Job> queue;
    for (size_t i : todo) {
      const std::string dir = opt_.out_dir + "/runs/" + keys[i];
      if (auto r = read_finished_run(dir)) {
        r->reused = true;
        bool stale = false;
        if (refresh_analysis(*r, stale)) ++reanalysed_;
        if (stale) ++stale_;
        mine.emplace_back(i, *r);
        ++reused_;
        ++done_;
        continue;
      }
      fs::create_directories(dir);
      if (!fs::exists(dir + "/case.yaml") || read_text(dir + "/case.yaml") != texts[i])
        write_file_atomic(dir + "/case.yaml", texts[i]);
      Job j;
      j.index = i;
      j.key = keys[i];
      j.dir = dir;
      j.label = batch[i].label;
      j.whole = wholes[i];
      queue.push_back(j);
    }
    size_t next = 0;
    std::vector<Job> running;
    bool stopping = false;
    // (once stopping, the runs not started stay queued: the loop ends with the last in flight)
    while ((!stopping && next < queue.size()) || !running.empty()) {
      const bool stop_now = opt_.stop && *opt_.stop;
      if (stop_now && !stopping) {
        stopping = true;
        for (const Job& j : running) kill(j.pid, SIGTERM);  // each writes its checkpoint
      }
      while (!stopping && next < queue.size() && static_cast<int>(running.size()) < opt_.workers) {
        Job j = queue[next++];
        launch(j);
        running.push_back(j);
        show(running);
      }
      int status = 0;
      const pid_t pid = waitpid(-1, &status, WNOHANG);
      if (pid <= 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        if (opt_.live && ++ticks_ % 20 == 0) show(running);
        continue;
      }
      auto it =
          std::find_if(running.begin(), running.end(), [&](const Job& j) { return j.pid == pid; });
      if (it == running.end()) continue;
      Job j = *it;
      running.erase(it);
      const int code = exit_code(status);
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - j.start).count();
      if (stopping || code == 130 || code == 143) {
        if (!stopping) {  // stopped from outside: leave it resumable, stop the study too
          stopping = true;
          for (const Job& o : running) kill(o.pid, SIGTERM);
        }
        continue;
      }
      if (j.resumed && code == 2) {  // checkpoint unusable: start the run afresh
        fs::remove(j.dir + "/checkpoint.bin");
        queue.push_back(j);
        continue;
      }
      std::optional<RunResult> r = read_finished_run(j.dir);
      if (!r) {
        RunResult f;
        f.key = j.key;
        f.dir = j.dir;
        f.status = "failed";
        f.message = fmt::format("exit code {}: {}", code, last_line(j.dir + "/log.txt"));
        f.wall_seconds = wall;
        RunSummary s;  // the run's own summary, where it died before writing one
        s.status = "failed";
        s.message = f.message;
        s.wall_seconds = wall;
        write_summary(j.dir, s);
        r = f;
      }
      r->key = j.key;
      r->dir = j.dir;
      ++made_;
      ++done_;
      wall_sum_ += wall;
      mine.emplace_back(j.index, *r);
      report(j, *r, wall, running);
    }
    if (stopping) {
      if (opt_.live) std::fprintf(stderr, "\n");
      throw StudyInterrupted(
          "study interrupted; finished runs are kept, runs in flight checkpointed: rerun the "
          "same command to resume");
    }
  }

  void launch(Job& j) {
    // (a multi-run case keeps no checkpoint of its own: a stopped one starts again)
    const bool resume = j.whole.empty() && fs::exists(j.dir + "/checkpoint.bin");
    std::vector<std::string> args;
    if (!j.whole.empty()) {
      args = j.whole;
      args.insert(args.end(), {"--out", j.dir, "--threads", "1", "--quiet"});
    } else if (resume)
      args = {opt_.engine, "run", "--resume", j.dir, "--threads", "1", "--quiet"};
    else
      args = {opt_.engine, "run",    j.dir + "/case.yaml", "--out", j.dir, "--threads",
              "1",         "--quiet"};
    j.resumed = resume;
    j.start = std::chrono::steady_clock::now();
    j.pid = spawn(args, j.dir + "/log.txt", -1);
  }

  std::string eta() const {
    if (made_ == 0 || expected_total_ <= 0) return "?";
    const double mean = wall_sum_ / made_;
    const int left = std::max(0, expected_total_ - done_);
    return format_duration(mean * left / (opt_.workers * opt_.nranks));
  }

  void show(const std::vector<Job>& running) {
    if (!opt_.live || opt_.quiet) return;
    std::string names;
    for (const Job& j : running) names += (names.empty() ? "" : ", ") + j.label;
    if (names.size() > 70) names = names.substr(0, 67) + "...";
    std::fprintf(stderr, "\r\033[K[study] %d/%s done, %zu running: %s | ETA %s", done_,
                 expected_total_ > 0 ? std::to_string(expected_total_).c_str() : "?",
                 running.size(), names.c_str(), eta().c_str());
    std::fflush(stderr);
  }

  void report(const Job& j, const RunResult& r, double wall, const std::vector<Job>& running) {
    if (opt_.quiet) return;
    if (opt_.live) {
      if (!r.ok())
        std::fprintf(stderr, "\r\033[K[study] %s failed: %s\n", j.label.c_str(), r.message.c_str());
      show(running);
      return;
    }
    std::fprintf(stderr, "[study] %d/%s done: %s (%s) %s in %.1f s%s%s | ETA %s\n", done_,
                 expected_total_ > 0 ? std::to_string(expected_total_).c_str() : "?",
                 j.label.c_str(), j.key.c_str(), r.status.c_str(), wall, r.ok() ? "" : ": ",
                 r.ok() ? "" : r.message.c_str(), eta().c_str());
  }

  ProcessOptions opt_;
  struct Expanded {
    std::string key, text;
    std::vector<std::string> whole;  // a multi-run case's `run` (Job::whole), empty otherwise
  };
  std::map<std::string, Expanded> expanded_;  // by case and sets
  int expected_total_ = 0, done_ = 0, made_ = 0, reused_ = 0, reanalysed_ = 0, stale_ = 0;
  double wall_sum_ = 0.0;
  long ticks_ = 0;
};

}  // namespace

std::unique_ptr<Executor> make_process_executor(const ProcessOptions& options) {
  return std::make_unique<ProcessExecutor>(options);
}

}  // namespace sg::study
