#include "sandglass/run/plot.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>

#include "sandglass/run/child.hpp"
#include "sandglass/run/plot_scripts.hpp"  // generated

namespace sg {

namespace fs = std::filesystem;

namespace {

constexpr const char* kModule = "sandglass_plot.py";  // what every script imports

std::string getenv_text(const char* name) {
  const char* v = std::getenv(name);
  return v ? std::string(v) : std::string();
}

// name as execvp would find it on PATH (a name with a slash is itself); empty if nowhere
std::string on_path(const std::string& name) {
  if (name.find('/') != std::string::npos) return name;
  const std::string path = getenv_text("PATH");
  size_t a = 0;
  for (;;) {
    const size_t b = path.find(':', a);
    const std::string d = path.substr(a, b == std::string::npos ? std::string::npos : b - a);
    const std::string p = (d.empty() ? std::string(".") : d) + "/" + name;
    if (access(p.c_str(), X_OK) == 0) return p;
    if (b == std::string::npos) return {};
    a = b + 1;
  }
}

// the python3s to try, in order, as paths (those that do not exist left out); tried: their names
std::vector<std::string> pythons(std::string& tried) {
  std::vector<std::string> names;
  const std::string env = getenv_text("SANDGLASS_PYTHON");
  if (!env.empty()) {
    names.push_back(env);  // only this one
  } else {
    names.push_back("/usr/bin/python3");
    names.push_back("python3");
  }
  std::vector<std::string> out;
  for (const std::string& n : names) {
    tried += (tried.empty() ? "" : ", ") + n;
    const std::string p = on_path(n);
    if (p.empty() || access(p.c_str(), X_OK) != 0) continue;
    std::error_code ec;
    bool seen = false;  // python3 on PATH may be /usr/bin/python3 again
    for (const std::string& o : out) seen = seen || fs::equivalent(o, p, ec);
    if (!seen) out.push_back(p);
  }
  return out;
}

bool write_text(const fs::path& path, const char* text) {
  std::ofstream out(path, std::ios::trunc);
  out << text;
  return static_cast<bool>(out);
}

// A private folder (mode 0700) under the temporary directory, removed when this goes away.
struct TempFolder {
  fs::path path;
  TempFolder() {
    std::error_code ec;
    std::string t = (fs::temp_directory_path(ec) / "sandglass-plot-XXXXXX").string();
    if (ec) t = "/tmp/sandglass-plot-XXXXXX";
    if (mkdtemp(t.data())) path = t;
  }
  ~TempFolder() {
    std::error_code ec;
    if (!path.empty()) fs::remove_all(path, ec);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
};

PlotOutcome run_plot_from(const std::string& script_path, const std::string& dir,
                          const std::vector<std::string>& args) {
  std::string tried;
  const std::vector<std::string> pys = pythons(tried);
  const std::string log = dir + "/plot.log";
  std::vector<std::string> without;  // the python3s that said they have no matplotlib
  for (const std::string& py : pys) {
    std::vector<std::string> argv{py, script_path, dir};
    argv.insert(argv.end(), args.begin(), args.end());
    std::fflush(nullptr);
    const int code = wait_child(spawn(argv, log));
    std::error_code ec;
    if (code == 0) {
      fs::remove(log, ec);
      return {true, ""};
    }
    if (code == kNoMatplotlib) {
      without.push_back(py);
      continue;
    }
    if (code == 127) continue;  // could not be started after all
    const std::string why = last_line(log);
    return {false, py + " exited with " + std::to_string(code) + (why.empty() ? "" : ": " + why) +
                       " (see " + log + ")"};
  }
  std::error_code ec;
  fs::remove(log, ec);
  std::string list;
  for (const std::string& w : without) list += (list.empty() ? "" : ", ") + w;
  if (!without.empty())
    return {false,
            "no matplotlib for " + list + " (install python3-matplotlib, or set SANDGLASS_PYTHON)"};
  return {false, "no python3 found (tried " + tried +
                     "; install python3-matplotlib, or set SANDGLASS_PYTHON)"};
}

}  // namespace

const char* plot_script_text(const std::string& name) {
  for (const detail::EmbeddedScript& s : detail::kPlotScripts)
    if (name == s.name) return s.text;
  return nullptr;
}

std::vector<std::string> plot_script_names() {
  std::vector<std::string> names;
  for (const detail::EmbeddedScript& s : detail::kPlotScripts) names.emplace_back(s.name);
  return names;
}

PlotOutcome run_plot(const std::string& script, const std::string& dir,
                     const std::vector<std::string>& args) {
  try {
    const std::string from = getenv_text("SANDGLASS_SCRIPTS_DIR");
    if (!from.empty()) {  // a folder of scripts to work on, the module beside them
      const std::string path = from + "/" + script;
      if (!fs::exists(path))
        return {false, "script not found at " + path + " (SANDGLASS_SCRIPTS_DIR)"};
      return run_plot_from(path, dir, args);
    }
    const char* text = plot_script_text(script);
    const char* module = plot_script_text(kModule);
    if (!text || !module) return {false, "no script " + script + " in this build"};
    TempFolder tmp;
    if (tmp.path.empty()) return {false, "cannot make a temporary folder for the script"};
    if (!write_text(tmp.path / script, text) || !write_text(tmp.path / kModule, module))
      return {false, "cannot write the script to " + tmp.path.string()};
    return run_plot_from((tmp.path / script).string(), dir, args);
  } catch (const std::exception& e) {  // fork failed, say
    return {false, e.what()};
  }
}

}  // namespace sg
