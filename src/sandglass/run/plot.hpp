#pragma once
// The plotting scripts (scripts/plot_*.py and the module they share, scripts/sandglass_plot.py)
// are compiled into the library, and run_plot is the one way the engine runs one, for the
// scenarios' analyses (scenario::run_plot_script) and the study's reports (study::draw_figures)
// alike: it writes the script and the module into a private temporary folder (mkdtemp, removed
// afterwards) and runs `PYTHON SCRIPT DIR ARGS...` there, so an installed binary needs no
// source tree. SANDGLASS_SCRIPTS_DIR, when set, names a folder to run the scripts from instead
// (for working on them: scripts/ of a checkout). PYTHON is SANDGLASS_PYTHON when set (only
// that one), else /usr/bin/python3 (where Debian's python3-matplotlib is), then python3 on PATH.
#include <string>
#include <vector>

namespace sg {

// A script's exit code when its python3 has no matplotlib (scripts/sandglass_plot.py:
// NO_MATPLOTLIB); run_plot then tries the next python3.
inline constexpr int kNoMatplotlib = 3;

struct PlotOutcome {
  bool drawn = false;   // the script ran to its end (exit code 0)
  std::string message;  // why not, one line, when not
};

// Run scripts/<script> (e.g. "plot_heap.py") on dir with args after it. The script's stdout and
// stderr go to dir/plot.log, which is kept only when the script failed. Never throws: a missing
// python3 or matplotlib or a failing script comes back as a message (callers make it a warning).
PlotOutcome run_plot(const std::string& script, const std::string& dir,
                     const std::vector<std::string>& args = {});

// The compiled-in text of scripts/<name>, or nullptr for a name that is not compiled in.
const char* plot_script_text(const std::string& name);

// The names of the compiled-in files of scripts/, the shared module included.
std::vector<std::string> plot_script_names();

}  // namespace sg
