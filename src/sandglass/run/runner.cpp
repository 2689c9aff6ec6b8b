#include "sandglass/run/runner.hpp"

#include <filesystem>
#include <limits>

#include "sandglass/run/simulation.hpp"

namespace sg {

std::string output_directory(const Case& c, const RunOptions& options) {
  if (!options.out_dir.empty()) return options.out_dir;
  return results_directory(c.output.directory, c.base_dir);
}

namespace {

RunSummary drive(Simulation& sim) {
  sim.advance(std::numeric_limits<int64_t>::max());
  if (sim.interrupted()) return sim.summary();
  return sim.finish();
}

}  // namespace

RunSummary run_case(Case& c, const RunOptions& options) {
  Simulation sim(c, options);
  return drive(sim);
}

RunSummary resume_run(const std::string& dir, const std::string& case_file,
                      const RunOptions& options, const std::vector<Override>& overrides) {
  const std::unique_ptr<Simulation> sim = Simulation::resume(dir, case_file, options, overrides);
  return drive(*sim);
}

}  // namespace sg
