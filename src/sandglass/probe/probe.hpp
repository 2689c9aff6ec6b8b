#pragma once
// Probes: measurements on a State, during a run (probes.csv, phase conditions) or on a final
// state (a scenario's analysis). Each probe gives named values ("rows"):
//   mass             kg of the particles whose centre is in the region            row NAME
//   bulk_density     kg/m^3: the solid mass inside the region / its volume,       row NAME
//                    and the packing fraction (solid volume inside / volume)     row
//                    NAME.packing_fraction Spheres cut by the region's boundary count with the part
//                    of their volume inside (sphere_volume_inside below)
//   surface_profile  per bin along `axis` over the region: the highest particle top
//                    (centre + radius along `up`) of the particles whose centre is in the region
//                    and in the bin                                               rows NAME[k] (m;
//                    nan for an empty bin) and NAME.x[k] (the bin centre along axis, m)
//   wall_force       N: the particles' load on a wall: `normal` = the push into the wall
//                    (-F . n, n its current normal; > 0 for a bed resting on a floor), or the
//                    world component x, y or z of the force on the wall           row NAME
//   wall_stress      Pa: the normal push / area                                   row NAME
// A region given with attached_to = wall W is in that wall's t = 0 coordinates and moves with it
// (its prescribed pose and servo offset); so are a profile's axis and up, and its values.
#include <string>
#include <vector>

#include "sandglass/core/vec3.hpp"
#include "sandglass/geometry/region.hpp"
#include "sandglass/integrate/step.hpp"
#include "sandglass/io/units.hpp"
#include "sandglass/model/model.hpp"
#include "sandglass/state/state.hpp"

namespace sg::probe {

enum class Kind { mass, bulk_density, surface_profile, wall_force, wall_stress };
enum class Component { normal, x, y, z };

struct ProbeDef {
  std::string name;
  Kind kind = Kind::mass;
  Region region;
  int attached_to = -1;             // wall index, or -1: the region is fixed in world coordinates
  Vec3 axis{1, 0, 0}, up{0, 0, 1};  // surface_profile (unit)
  int bins = 1;
  int wall = -1;  // wall_force, wall_stress
  Component component = Component::normal;
  double area = 0.0;      // wall_stress (m^2)
  double interval = 0.0;  // s between evaluations in a run
};

// The unit of a probe's main value (for the thresholds of phase conditions), and whether it has
// one value (profiles have many).
Dim unit_of(Kind k);
bool is_scalar(Kind k);

// A particle position in the probe's coordinates: world, or the t = 0 coordinates of the wall the
// probe is attached to.
Vec3 to_probe_frame(const Model& model, const State& state, int attached_to, Vec3 world);

double mass_in(const Model& model, const State& state, const Region& region, int attached_to = -1);

struct BulkDensity {
  double density = 0.0;           // kg/m^3
  double packing_fraction = 0.0;  // -
};
BulkDensity bulk_density(const Model& model, const State& state, const Region& region,
                         int attached_to = -1);

struct SurfaceProfile {
  std::vector<double> centre;  // bin centres along axis (m)
  std::vector<double> height;  // highest top along up (m); NaN for an empty bin
};
SurfaceProfile surface_profile(const Model& model, const State& state, const Region& region,
                               Vec3 axis, Vec3 up, int bins, int attached_to = -1);

// loads: wall_loads(model, state, ws) of the same state
double wall_force(const Model& model, const State& state, const std::vector<WallLoad>& loads,
                  int wall, Component component);

struct Row {
  std::string name;
  double value = 0.0;
};
// The rows of one probe (appended to out); loads are needed only for wall probes.
void evaluate(const ProbeDef& def, const Model& model, const State& state,
              const std::vector<WallLoad>& loads, std::vector<Row>& out);
// The main value of a scalar probe (the first row).
double value(const ProbeDef& def, const Model& model, const State& state,
             const std::vector<WallLoad>& loads);

}  // namespace sg::probe
