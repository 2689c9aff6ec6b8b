#include "sandglass/run/run_file.hpp"

#include <cstdio>

#include "sandglass/run/load_case.hpp"
#include "sandglass/scenario/multi_run.hpp"

namespace sg {

FileRunResult run_file(const std::string& path, const std::vector<Override>& overrides,
                       RunOptions options, bool announce) {
  FileRunResult r;
  // a multi-run scenario (direct_shear): its driver runs the sub-cases (scenario/multi_run.hpp)
  const auto multi = path.empty() ? std::nullopt : scenario::open_multi_run(path, overrides);
  if (multi) {
    const scenario::MultiRun& m = *multi->type->multi_run;
    r.directory =
        options.out_dir.empty() ? m.out_dir(multi->root, multi->base_dir) : options.out_dir;
    const scenario::MultiRunOutcome o = m.run(multi->rd, multi->root, multi->base_dir,
                                              r.directory, options);
    if (announce)
      std::fprintf(stderr, "sandglass: %s %s in %.1f s; summary in %s/summary.json\n",
                   multi->type->name, o.status.c_str(), o.wall_seconds, r.directory.c_str());
    r.status = o.status;
    r.summary.status = o.status;
    r.summary.wall_seconds = o.wall_seconds;
    r.multi = true;
    return r;
  }
  Case c = path.empty()
               ? load_case_text(default_case_text(), "<built-in default case>", ".", overrides)
               : load_case_file(path, overrides);
  if (path.empty() && options.out_dir.empty()) options.out_dir = "out/default";
  r.directory = output_directory(c, options);
  if (announce) {
    std::fprintf(stderr, "sandglass: %s: %zu particles, %zu walls, dt = %.4g s, to t = %.4g s\n",
                 c.file.c_str(), c.state.particles.size(), c.model.walls.size(), c.model.dt,
                 c.model.t_end);
    std::fputs(scenario::inserted_report(c).c_str(), stderr);
  }
  r.summary = run_case(c, options);
  r.status = r.summary.status;
  return r;
}

}  // namespace sg
