#include "sandglass/run/start_check.hpp"

#include <sstream>

#include "sandglass/core/error.hpp"
#include "sandglass/integrate/step.hpp"
#include "sandglass/state/workspace.hpp"

namespace sg {

void check_start_overlaps(const Case& c) {
  if (c.state.particles.size() == 0) return;
  State s = c.state;
  Workspace ws;
  const OverlapReport r = start_overlap(c.model, s, ws);  // the run's own first force pass
  if (r.ratio <= c.model.max_overlap_fraction) return;
  const char* key = r.is_wall ? "walls" : c.lines.particles > 0 ? "particles" : "fill";
  const int line = r.is_wall               ? c.lines.walls
                   : c.lines.particles > 0 ? c.lines.particles
                                           : c.lines.fill;
  std::ostringstream os;
  os.precision(6);
  os << r.pair << " start overlapping by " << 100.0 * r.ratio
     << " % of the smaller radius (guards.max_overlap_fraction is "
     << 100.0 * c.model.max_overlap_fraction << " %)";
  throw InputError(c.file, line, key, os.str());
}

}  // namespace sg
