// Triangle-mesh walls against the analytic plane they stand for.
//
// A mesh wall (Wall::mesh >= 0) selects the distinct contacts of a sphere among its candidate
// triangles (geometry/mesh_contact.hpp) and evaluates, for each, the same law as a plane through
// wall_contact_geometry (integrate/step.cpp), with the normal (c - p) / |c - p| and the overlap
// R - |c - p|. So wherever a mesh is flat, or a sphere touches one convex edge or vertex, or the
// faces of a concave corner, the mesh must give the result of the analytic plane(s) tangent at the
// contact point(s), up to rounding. Every test here runs the same scene twice, once with the mesh
// and once with the analytic plane(s), side by side step by step, and compares them.
//
// Why rounding only. On a flat mesh at z = 0 every closest point (face, edge or vertex region)
// has z = 0 exactly, and its x, y equal the centre's up to ~1e-16 of the mesh coordinates, so
// |c - p| = sqrt(z^2 + O(1e-38 m^2)) = |z| and the overlap equals the plane's R - z bit for bit;
// the normal is tilted by ~1e-16 rad. Tolerances are therefore 1e-12 (a direct comparison) or
// 1e-10 (long runs, where 1e-16 differences in the normal feed back through the dynamics, and
// scenes whose forces are summed in a different order), relative to the stated scales.
//
// Scenes: alumina spheres (Table 1 of the reference paper: rho = 3827 kg/m^3, E = 20 MPa,
// nu = 0.3), R = 1 mm, dt = 0.2 T_R (Sim default, 15.1 us), gravity 9.81 m/s^2 where needed.
// Measured values (Release, this engine) are quoted as "measured".
//
// TranslatingMeshFloorSlidesUnderFrictionlessSphereLikePlane guards the rebuild trigger of a
// moving mesh: needs_rebuild (neighbor/neighbor_list.cpp) takes the mesh's largest material
// displacement since the build (translation plus rotation angle times the largest vertex distance
// from the pivot). Measured only along Wall::normal (the nominal (0, 0, 1) of a mesh), a
// mesh moving sideways never triggered a rebuild, and a frictionless sphere at rest on a floor
// sliding under it lost its candidate triangles after ~3 mm of floor motion (2.5 mm cells) and
// sank through the mesh (overlap guard at 20 % at t = 32.5 ms).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "sandglass/core/error.hpp"
#include "sandglass/geometry/mesh_query.hpp"
#include "sandglass/geometry/primitives.hpp"
#include "sandglass/geometry/triangle_mesh.hpp"
#include "sandglass/io/output.hpp"
#include "sandglass/run/load_case.hpp"
#include "support/scene.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sg::test {
namespace {

namespace fs = std::filesystem;
using geometry::TriangleMesh;

constexpr double kR = 1.0e-3;  // sphere radius (m)
constexpr double kG = 9.81;    // gravity (m/s^2)
constexpr double kPi = std::numbers::pi;
constexpr double kMm = 1.0e-3;

void single_thread() {
#ifdef _OPENMP
  omp_set_num_threads(1);  // one particle: threads only add fork/join waits
#endif
}

double sphere_mass() { return 4.0 / 3.0 * kPi * kR * kR * kR * alumina().density; }

double alumina_E_star() {
  const Material a = alumina();
  return a.youngs_modulus / (2.0 * (1.0 - a.poisson_ratio * a.poisson_ratio));
}

// Overlap at which the Hertz force (4/3) E* sqrt(R) delta^1.5 equals F.
double hertz_overlap(double F) {
  return std::pow(F / ((4.0 / 3.0) * alumina_E_star() * std::sqrt(kR)), 2.0 / 3.0);
}

// ---------------------------------------------------------------------------------------------
// Meshes

// Flat grid at z = 0 over [x0, x1] x [y0, y1]: nx * ny cells, each cut into two triangles along
// a diagonal that alternates with the parity of i + j (so in a 2 x 2 grid all four diagonals meet
// at the centre, which 8 triangles share). Normals +z.
TriangleMesh flat_grid(double x0, double x1, double y0, double y1, int nx, int ny) {
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> t;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      v.push_back({i == nx ? x1 : x0 + (x1 - x0) * i / nx, j == ny ? y1 : y0 + (y1 - y0) * j / ny,
                   0.0});
  const auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if ((i + j) % 2 == 0) {
        t.push_back({a, b, c});
        t.push_back({a, c, d});
      } else {
        t.push_back({a, b, d});
        t.push_back({b, c, d});
      }
    }
  return geometry::build_mesh(v, t);
}

// The 20 mm square [-10, 10]^2 mm in 2 n^2 triangles.
TriangleMesh square(int n) { return flat_grid(-10 * kMm, 10 * kMm, -10 * kMm, 10 * kMm, n, n); }

// Irregular fan: the 20 mm square as 13 triangles of very different shapes around an
// off-centre hub, with boundary points at irregular spacing.
const Vec3 kFanHub{1.3 * kMm, -0.9 * kMm, 0.0};
const std::vector<Vec3> kFanRim = {
    {-10 * kMm, -10 * kMm, 0}, {-4.1 * kMm, -10 * kMm, 0}, {2.7 * kMm, -10 * kMm, 0},
    {10 * kMm, -10 * kMm, 0},  {10 * kMm, -6.3 * kMm, 0},  {10 * kMm, 1.9 * kMm, 0},
    {10 * kMm, 7.7 * kMm, 0},  {10 * kMm, 10 * kMm, 0},    {5.5 * kMm, 10 * kMm, 0},
    {-3.3 * kMm, 10 * kMm, 0}, {-10 * kMm, 10 * kMm, 0},   {-10 * kMm, 4.4 * kMm, 0},
    {-10 * kMm, -2.2 * kMm, 0}};
TriangleMesh irregular_fan() {
  std::vector<Vec3> v = {kFanHub};
  v.insert(v.end(), kFanRim.begin(), kFanRim.end());
  std::vector<std::array<int, 3>> t;
  const int n = static_cast<int>(kFanRim.size());
  for (int k = 0; k < n; ++k) t.push_back({0, 1 + k, 1 + (k + 1) % n});
  return geometry::build_mesh(v, t);
}

// Roof: two planar faces meeting at the ridge x = z = 0 (along y) at an interior angle of 120
// degrees (each face falls at 30 degrees), x in [-W, W], y in [-L, L], 4 segments along the ridge
// (ridge vertices at y = -10, -5, 0, 5, 10 mm). Normals up.
TriangleMesh roof() {
  const double W = 10 * kMm, L = 10 * kMm, s = std::tan(kPi / 6.0);
  const int ny = 4;
  std::vector<Vec3> v;
  const double xs[3] = {-W, 0.0, W};
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i < 3; ++i)
      v.push_back({xs[i], -L + 2.0 * L * j / ny, -s * std::fabs(xs[i])});
  std::vector<std::array<int, 3>> t;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < 2; ++i) {
      const int a = 3 * j + i, b = a + 1, c = b + 3, d = a + 3;
      t.push_back({a, b, c});
      t.push_back({a, c, d});
    }
  return geometry::build_mesh(v, t);
}

// ---------------------------------------------------------------------------------------------
// Scenes

struct SceneDef {
  double e = 0.5;
  double mu = 0.0;
  contact::RollingModel rolling = contact::RollingModel::none;
  double mu_r = 0.0;
  Vec3 gravity{0.0, 0.0, -kG};
  Vec3 x, v, w;  // the sphere
};

// A scene with the walls added by add_walls(sim, material); one sphere of radius kR.
Sim make_sim(const SceneDef& d, const std::function<void(Sim&, int)>& add_walls) {
  Sim sim;
  const int mat = sim.add_material(alumina());
  sim.model.gravity = d.gravity;
  InteractionDef it = interaction(mat, mat, d.e, d.mu);
  it.rolling = d.rolling;
  it.rolling_coefficient = d.mu_r;
  sim.set_interactions({it});
  add_walls(sim, mat);
  sim.add_particle(mat, kR, d.x, d.v, d.w);
  sim.init();
  return sim;
}

// A mesh wall: the mesh goes to Model::meshes, the wall refers to it (normal as the case reader
// sets it for meshes).
int add_mesh_wall(Sim& sim, int mat, TriangleMesh mesh, const motion::Schedule& schedule = {}) {
  sim.model.meshes.push_back(std::move(mesh));
  Wall w;
  w.material = mat;
  w.mesh = static_cast<int>(sim.model.meshes.size()) - 1;
  w.normal = {0.0, 0.0, 1.0};
  w.motion = schedule;
  sim.model.walls.push_back(w);
  return static_cast<int>(sim.model.walls.size()) - 1;
}

int add_plane_wall(Sim& sim, int mat, Vec3 point, Vec3 normal,
                   const motion::Schedule& schedule = {}) {
  Wall w;
  w.material = mat;
  w.point = point;
  w.normal = normal / norm(normal);
  w.motion = schedule;
  sim.model.walls.push_back(w);
  return static_cast<int>(sim.model.walls.size()) - 1;
}

// Contact entry of particle 0 with wall w, or -1.
int entry_of(const State& s, int w) {
  for (size_t k = 0; k < s.contacts.size(); ++k)
    if (s.contacts.i[k] == 0 && s.contacts.j[k] == -(w + 1)) return static_cast<int>(k);
  return -1;
}

// The mesh contacts of particle 0 with mesh wall w (n = 0 when it has no entry).
MeshSlots slots_of(const State& s, int w) {
  const int k = entry_of(s, w);
  if (k < 0 || s.contacts.mesh_set[k] < 0) return {};
  return s.mesh_slots[s.contacts.mesh_set[k]];
}

// Overlap and signed normal force of the plane contact of particle 0 with wall w (0 when absent
// or not touching).
struct PlaneContact {
  double delta = 0.0, F_normal = 0.0;
  contact::ContactHistory history;
  bool is_touching = false;
};
PlaneContact plane_contact(const State& s, int w) {
  PlaneContact c;
  const int k = entry_of(s, w);
  if (k < 0) return c;
  c.delta = s.contacts.delta[k];
  c.F_normal = s.contacts.F_normal[k];
  c.history = s.contacts.history[k];
  c.is_touching = c.delta > 0.0;
  return c;
}

// Largest difference between the spheres of two scenes: position / L, velocity / V, spin R / V.
struct StateError {
  double x = 0.0, v = 0.0, w = 0.0;
  double worst() const { return std::max({x, v, w}); }
};
StateError state_error(const Sim& a, const Sim& b, double L, double V) {
  const Particles& p = a.state.particles;
  const Particles& q = b.state.particles;
  return {norm(p.x[0] - q.x[0]) / L, norm(p.v[0] - q.v[0]) / V, norm(p.w[0] - q.w[0]) * kR / V};
}

// Running maximum with the step where it was reached.
struct Worst {
  double value = 0.0;
  int64_t step = -1;
  void add(double e, int64_t s) {
    if (e > value || !(e == e)) {
      value = e == e ? e : 1e300;
      step = s;
    }
  }
};

// A fresh, empty directory for output files of one test.
std::string scratch_dir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) /
                     ("sandglass_mesh_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

// Rows of contacts.csv per time (string as written), from a writer that recorded every step.
std::map<std::string, int> contact_rows_per_time(const std::string& dir) {
  std::ifstream in(dir + "/contacts.csv");
  std::string line;
  std::getline(in, line);  // header
  std::map<std::string, int> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    ++rows[line.substr(0, line.find(','))];
  }
  return rows;
}

OutputDef contacts_only() {
  OutputDef d;
  d.particles_csv = false;
  d.walls_csv = false;
  d.vtk = false;
  d.checkpoint = false;
  d.contacts_csv = true;
  return d;
}

// ---------------------------------------------------------------------------------------------
// (1) A sphere resting on a flat 20 mm square made of 2, 8 or 32 triangles, or an irregular fan
// of 13, at points in a triangle, exactly on a shared edge and exactly on a shared vertex. It
// starts at rest at half the static overlap delta_0 (so it stays in contact from the first step),
// oscillates and settles (e = 0.5, 20 ms = 17 contact periods).
//   - every step: one mesh contact; overlap, normal force and height equal to the plane's within
//     1e-12 delta_0, 1e-12 m g and 1e-12 delta_0 (equal bit for bit, see the header; measured 0),
//     lateral position within 1e-12 R (the normal's ~1e-16 rad tilt; measured 2.3e-15);
//   - contacts.csv: exactly one row per step;
//   - at the end: the Hertz static overlap within 1e-6 delta_0, the weight within 1e-9 m g (the
//     oscillation has decayed by 0.5^34 ~ 6e-11; measured 3.0e-12 and 3.9e-12).
TEST(MeshWall, RestingSphereFeelsExactlyThePlaneOnAnyTriangulation) {
  single_thread();
  const double m = sphere_mass();
  const double delta0 = hertz_overlap(m * kG);
  struct MeshCase {
    std::string name;
    TriangleMesh mesh;
  };
  const std::vector<MeshCase> meshes = {
      {"square2", square(1)}, {"square8", square(2)}, {"square32", square(4)}, {"fan13", irregular_fan()}};
  ASSERT_EQ(meshes[0].mesh.n_triangles(), 2);
  ASSERT_EQ(meshes[1].mesh.n_triangles(), 8);
  ASSERT_EQ(meshes[2].mesh.n_triangles(), 32);
  ASSERT_EQ(meshes[3].mesh.n_triangles(), 13);
  // (x, y) of the sphere: vertex (0, 0) of the grids (on the diagonal of the 2-triangle square),
  // on the diagonal y = x, on the grid line x = 5 mm (an edge of the 32-triangle square), a
  // generic point, the hub of the fan and a rim vertex's spoke direction
  const std::vector<Vec3> spots = {{0, 0, 0},
                                   {3 * kMm, 3 * kMm, 0},
                                   {5 * kMm, 0.7 * kMm, 0},
                                   {3.3 * kMm, -1.1 * kMm, 0},
                                   kFanHub,
                                   {kFanHub.x + 0.5 * (kFanRim[5].x - kFanHub.x),
                                    kFanHub.y + 0.5 * (kFanRim[5].y - kFanHub.y), 0}};
  const int n_steps = 1320;  // 20 ms
  int n_face = 0, n_edge = 0, n_vertex = 0;
  double worst_delta = 0.0, worst_force = 0.0, worst_z = 0.0, worst_xy = 0.0, worst_static = 0.0,
         worst_weight = 0.0;
  for (const MeshCase& mc : meshes)
    for (size_t s = 0; s < spots.size(); ++s) {
      SCOPED_TRACE(mc.name + ", spot " + std::to_string(s));
      SceneDef d;
      d.x = {spots[s].x, spots[s].y, kR - 0.5 * delta0};
      Sim a = make_sim(d, [&](Sim& sim, int mat) { add_mesh_wall(sim, mat, mc.mesh); });
      Sim b = make_sim(d, [&](Sim& sim, int mat) {
        add_plane_wall(sim, mat, {0, 0, 0}, {0, 0, 1});
      });
      // region of the contact point (brute force over all triangles)
      const geometry::MeshContacts mcs =
          geometry::sphere_mesh_contacts(mc.mesh, a.state.particles.x[0], kR, 0.0);
      ASSERT_EQ(mcs.n, 1);
      if (geometry::is_vertex(mcs.item[0].region))
        ++n_vertex;
      else if (geometry::is_edge(mcs.item[0].region))
        ++n_edge;
      else
        ++n_face;
      const std::string dir = scratch_dir("rest_" + mc.name + "_" + std::to_string(s));
      {
        OutputWriter out(dir, contacts_only(), nullptr);
        int n_not_one = 0;
        for (int step = 0; step < n_steps; ++step) {
          a.run(1);
          b.run(1);
          const MeshSlots ms = slots_of(a.state, 0);
          const PlaneContact pc = plane_contact(b.state, 0);
          if (ms.n != 1 || !pc.is_touching) {
            ++n_not_one;
            continue;
          }
          worst_delta = std::max(worst_delta, std::fabs(ms.delta[0] - pc.delta) / delta0);
          worst_force = std::max(worst_force, std::fabs(ms.F_normal[0] - pc.F_normal) / (m * kG));
          const Vec3 dx = a.state.particles.x[0] - b.state.particles.x[0];
          worst_z = std::max(worst_z, std::fabs(dx.z) / delta0);
          worst_xy = std::max(worst_xy, std::hypot(dx.x, dx.y) / kR);
          out.record(a.model, a.state, wall_loads(a.model, a.state, a.ws));
        }
        out.finish();
        EXPECT_EQ(n_not_one, 0) << "steps without exactly one mesh contact";
      }
      const std::map<std::string, int> rows = contact_rows_per_time(dir);
      EXPECT_EQ(rows.size(), static_cast<size_t>(n_steps));
      int n_bad_rows = 0;
      for (const auto& [t, n] : rows) n_bad_rows += n != 1;
      EXPECT_EQ(n_bad_rows, 0) << "times with other than one contact row";
      fs::remove_all(dir);
      const MeshSlots ms = slots_of(a.state, 0);
      worst_static = std::max(worst_static, std::fabs(ms.delta[0] - delta0) / delta0);
      worst_weight = std::max(worst_weight, std::fabs(ms.F_normal[0] - m * kG) / (m * kG));
    }
  // every kind of contact point was visited
  EXPECT_GE(n_face, 1);
  EXPECT_GE(n_edge, 1);
  EXPECT_GE(n_vertex, 1);
  std::printf("[resting] %d face, %d edge, %d vertex spots; |d delta|/delta0 = %.3g, |dF|/mg = %.3g, "
              "|dz|/delta0 = %.3g, |d(x, y)|/R = %.3g; static overlap err %.3g, weight err %.3g\n",
              n_face, n_edge, n_vertex, worst_delta, worst_force, worst_z, worst_xy, worst_static,
              worst_weight);
  EXPECT_LE(worst_delta, 1e-12);
  EXPECT_LE(worst_force, 1e-12);
  EXPECT_LE(worst_z, 1e-12);
  // lateral drift from the ~1e-16 rad tilt of the mesh normal; relative to R, not delta_0: one
  // rounding step of x = 5 mm is already 1.8e-12 delta_0
  EXPECT_LE(worst_xy, 1e-12);
  EXPECT_LE(worst_static, 1e-6);
  EXPECT_LE(worst_weight, 1e-9);
}

// ---------------------------------------------------------------------------------------------
// (2) Normal impacts at 0.5 m/s (e = 0.5, no gravity) on the 8-triangle square at a triangle
// interior, exactly on a shared diagonal, exactly on a shared axis-parallel edge, exactly on the
// vertex shared by 8 triangles, and on the hub of the irregular fan (13 triangles). Every step the
// trajectory equals the plane's within 1e-12 (position / R, velocity / V); there is never more
// than one mesh contact and the peak force equals the plane's within 1e-12; the rebound velocity
// equals the plane's within 1e-12 V, stays normal (lateral < 1e-12 V), and gives e = 0.5 within
// 0.01 (ARCHITECTURE.md: |e - e_input| <= 0.01 at 12-20 steps per contact; here 16).
TEST(MeshWall, NormalImpactOnFaceEdgeAndVertexEqualsPlane) {
  single_thread();
  const double V = 0.5;
  struct Spot {
    const char* name;
    Vec3 xy;
    bool is_fan;
    int kind;  // 0 face, 1 edge, 2 vertex
  };
  const std::vector<Spot> spots = {{"interior", {3 * kMm, 7 * kMm, 0}, false, 0},
                                   {"diagonal", {3 * kMm, 3 * kMm, 0}, false, 1},
                                   {"grid line", {0, 6 * kMm, 0}, false, 1},
                                   {"vertex of 8", {0, 0, 0}, false, 2},
                                   {"fan hub", kFanHub, true, 2}};
  const TriangleMesh sq8 = square(2), fan = irregular_fan();
  for (const Spot& sp : spots) {
    SCOPED_TRACE(sp.name);
    const TriangleMesh& mesh = sp.is_fan ? fan : sq8;
    SceneDef d;
    d.gravity = {0, 0, 0};
    d.x = {sp.xy.x, sp.xy.y, 1.1 * kR};
    d.v = {0, 0, -V};
    Sim a = make_sim(d, [&](Sim& sim, int mat) { add_mesh_wall(sim, mat, mesh); });
    Sim b = make_sim(d, [&](Sim& sim, int mat) { add_plane_wall(sim, mat, {0, 0, 0}, {0, 0, 1}); });
    Worst err;
    int max_slots = 0, n_steps_in_contact = 0, region_kind = -1;
    double peak_a = 0.0, peak_b = 0.0;
    const int n_steps = 100;  // 1.5 ms: 0.2 ms of approach, 0.24 ms of contact, then away
    for (int s = 0; s < n_steps; ++s) {
      a.run(1);
      b.run(1);
      err.add(state_error(a, b, kR, V).worst(), s);
      const MeshSlots ms = slots_of(a.state, 0);
      max_slots = std::max(max_slots, ms.n);
      if (ms.n > 0) {
        ++n_steps_in_contact;
        peak_a = std::max(peak_a, ms.F_normal[0]);
        if (region_kind < 0) {
          const geometry::MeshContacts mcs =
              geometry::sphere_mesh_contacts(mesh, a.state.particles.x[0], kR, 0.0);
          const geometry::TriRegion r = mcs.item[0].region;
          region_kind = geometry::is_vertex(r) ? 2 : geometry::is_edge(r) ? 1 : 0;
        }
      }
      peak_b = std::max(peak_b, plane_contact(b.state, 0).F_normal);
    }
    const Vec3 va = a.state.particles.v[0], vb = b.state.particles.v[0];
    std::printf("[impact %s] trajectory err %.3g (step %lld), contact steps %d, peak F rel diff %.3g, "
                "e = %.6f, rebound diff %.3g V, lateral %.3g V\n",
                sp.name, err.value, static_cast<long long>(err.step), n_steps_in_contact,
                std::fabs(peak_a - peak_b) / peak_b, va.z / V, std::fabs(va.z - vb.z) / V,
                std::hypot(va.x, va.y) / V);
    EXPECT_EQ(region_kind, sp.kind) << "the contact point is not of the intended kind";
    EXPECT_LE(err.value, 1e-12) << "at step " << err.step;
    EXPECT_EQ(max_slots, 1) << "a double contact";
    EXPECT_GE(n_steps_in_contact, 12);
    EXPECT_EQ(slots_of(a.state, 0).n, 0) << "the sphere should have left";
    EXPECT_LE(std::fabs(peak_a - peak_b), 1e-12 * peak_b);
    EXPECT_LE(std::fabs(va.z - vb.z), 1e-12 * V);
    EXPECT_LE(std::hypot(va.x, va.y), 1e-12 * V);
    EXPECT_NEAR(va.z / V, 0.5, 0.01);
  }
}

// ---------------------------------------------------------------------------------------------
// (3) A sphere launched at 0.3 m/s along 20 degrees to the x axis on a flat mesh of 1.25 mm
// cells (1024 triangles), mu = 0.5: it slides (17 ms), then rolls, crossing edges and vertices of
// dozens of triangles. With Type C rolling resistance (0.13) it decelerates to rest after ~25 mm;
// without, it rolls on at 5/7 of the launch speed. Against the plane, over the whole run:
//   - position / R, velocity / V, spin R / V within 1e-10 (normals tilted by ~1e-16 feed back
//     through 10^4 steps of friction);
//   - one contact every step (MeshSlots::n == 1), and the stored histories, the tangential spring
//     xi and the Type C rolling torque, equal the plane contact's within 1e-10 of their largest
//     value: the history is carried across triangles, never reset at an edge (a reset would show
//     as an error of order 1).
void rolling_across_edges(contact::RollingModel rolling, double mu_r, int n_steps,
                          const char* label, double angle_deg = 20.0, int min_edge_steps = 0) {
  single_thread();
  const double V = 0.3, angle = angle_deg * kPi / 180.0;
  const double delta0 = hertz_overlap(sphere_mass() * kG);
  const TriangleMesh mesh = flat_grid(-5 * kMm, 35 * kMm, -5 * kMm, 15 * kMm, 32, 16);
  ASSERT_EQ(mesh.n_triangles(), 1024);
  SceneDef d;
  d.mu = 0.5;
  d.rolling = rolling;
  d.mu_r = mu_r;
  d.x = {0, 0, kR - delta0};
  d.v = {V * std::cos(angle), V * std::sin(angle), 0};
  Sim a = make_sim(d, [&](Sim& sim, int mat) { add_mesh_wall(sim, mat, mesh); });
  Sim b = make_sim(d, [&](Sim& sim, int mat) { add_plane_wall(sim, mat, {0, 0, 0}, {0, 0, 1}); });
  Worst err, err_xi, err_roll;
  double xi_max = 0.0, roll_max = 0.0;
  int n_not_one = 0, n_triangle_changes = 0, n_edge_or_vertex = 0, last_triangle = -1;
  std::vector<int> visited;
  std::vector<Vec3> xi_a, xi_b, roll_a, roll_b;
  for (int s = 0; s < n_steps; ++s) {
    a.run(1);
    b.run(1);
    err.add(state_error(a, b, kR, V).worst(), s);
    const MeshSlots ms = slots_of(a.state, 0);
    const PlaneContact pc = plane_contact(b.state, 0);
    if (ms.n != 1 || !pc.is_touching) {
      ++n_not_one;
      continue;
    }
    xi_a.push_back(ms.history[0].xi);
    xi_b.push_back(pc.history.xi);
    roll_a.push_back(ms.history[0].m_roll);
    roll_b.push_back(pc.history.m_roll);
    xi_max = std::max(xi_max, norm(pc.history.xi));
    roll_max = std::max(roll_max, norm(pc.history.m_roll));
    const geometry::MeshContacts mcs =
        geometry::sphere_mesh_contacts(mesh, a.state.particles.x[0], kR, 0.0);
    if (mcs.n == 1) {
      if (mcs.item[0].triangle != last_triangle) {
        if (last_triangle >= 0) ++n_triangle_changes;
        last_triangle = mcs.item[0].triangle;
        if (std::find(visited.begin(), visited.end(), last_triangle) == visited.end())
          visited.push_back(last_triangle);
      }
      n_edge_or_vertex += mcs.item[0].region != geometry::TriRegion::face;
    }
  }
  for (size_t q = 0; q < xi_a.size(); ++q) {
    err_xi.add(norm(xi_a[q] - xi_b[q]) / xi_max, static_cast<int64_t>(q));
    if (roll_max > 0.0) err_roll.add(norm(roll_a[q] - roll_b[q]) / roll_max, static_cast<int64_t>(q));
  }
  const Particles& p = a.state.particles;
  std::printf("[rolling %s] %d steps, travelled %.2f mm, %zu triangles visited, %d triangle changes, "
              "%d steps at an edge/vertex; state err %.3g (step %lld), xi err %.3g, m_roll err %.3g "
              "(|xi|max %.3g m, |M|max %.3g N m); final |v| %.4g m/s\n",
              label, n_steps, norm(p.x[0] - d.x) / kMm, visited.size(), n_triangle_changes,
              n_edge_or_vertex, err.value, static_cast<long long>(err.step), err_xi.value,
              err_roll.value, xi_max, roll_max, norm(p.v[0]));
  EXPECT_EQ(n_not_one, 0) << "steps without exactly one contact";
  EXPECT_GE(static_cast<int>(visited.size()), 20) << "the scene crossed too few triangles";
  EXPECT_GE(n_edge_or_vertex, min_edge_steps) << "the contact point left the grid line";
  EXPECT_LE(err.value, 1e-10) << "at step " << err.step;
  EXPECT_GT(xi_max, 0.0);
  EXPECT_LE(err_xi.value, 1e-10);
  if (rolling == contact::RollingModel::type_c) {
    EXPECT_GT(roll_max, 0.0);
    EXPECT_LE(err_roll.value, 1e-10);
  }
}

TEST(MeshWall, RollingAcrossTriangleEdgesWithTypeCEqualsPlane) {
  rolling_across_edges(contact::RollingModel::type_c, 0.13, 17000, "type C 0.13");  // 0.26 s
}

TEST(MeshWall, RollingAcrossTriangleEdgesWithoutResistanceEqualsPlane) {
  rolling_across_edges(contact::RollingModel::none, 0.0, 8000, "none");  // 0.12 s
}

// Rolling exactly along the grid line y = 0 (launched along x): the contact point runs on shared
// edges and through a shared vertex every 1.25 mm (where 6 or 8 triangles meet), the
// degenerate case for the selection of one contact among equal candidates. Most steps must see
// the point in an edge or vertex region (at least 90%).
TEST(MeshWall, RollingAlongASharedGridLineWithTypeCEqualsPlane) {
  rolling_across_edges(contact::RollingModel::type_c, 0.13, 17000, "type C 0.13, on y = 0", 0.0,
                       15300);
}

// ---------------------------------------------------------------------------------------------
// (4) Impacts on convex edges and a convex vertex, approaching off the symmetry plane (mu = 0,
// e = 0.5, no gravity). The sphere moves towards the edge point p_e along -n_0, with n_0 inside the
// edge's normal cone but not on its bisector, from 0.2 R away, at V = 0.3 m/s:
//   - roof ridge of two faces at 120 degrees (normal cone +-30 degrees about +z), n_0 at
//     20 degrees from +z, at a ridge point between ridge vertices and at a ridge vertex;
//   - the top edge of a box (make_box; cone 0..90 degrees), n_0 at 30 degrees from +z;
//   - the top corner of the box, n_0 along (1, 1, 1.5).
// The centre stays on the line p_e + s n_0, so the closest point stays p_e and the contact is
// that of the analytic plane through p_e with normal n_0: trajectory within 1e-12 of it at every
// step, one contact at a time. The contact normal at first touch is n_0 within 1e-12 rad; the
// rebound velocity is along it within 1e-6 rad, with a tangential part below 1e-12 V (mu = 0:
// only normal forces act, and the normal moves only by rounding).
TEST(MeshWall, ConvexEdgeImpactReboundsAlongCentreToEdgeLine) {
  single_thread();
  const double V = 0.3;
  const TriangleMesh roof_mesh = roof();
  const TriangleMesh box = geometry::make_box({-10 * kMm, -10 * kMm, -10 * kMm}, {10 * kMm, 10 * kMm, 0.0});
  struct Hit {
    const char* name;
    const TriangleMesh* mesh;
    Vec3 p_e;
    Vec3 n0;
    int kind;  // 1 edge, 2 vertex
  };
  const double a20 = 20.0 * kPi / 180.0, a30 = 30.0 * kPi / 180.0;
  const Vec3 corner_dir = Vec3{1, 1, 1.5} / norm(Vec3{1, 1, 1.5});
  const std::vector<Hit> hits = {
      {"roof ridge segment", &roof_mesh, {0, 2.5 * kMm, 0}, {std::sin(a20), 0, std::cos(a20)}, 1},
      {"roof ridge vertex", &roof_mesh, {0, 5 * kMm, 0}, {-std::sin(a20), 0, std::cos(a20)}, -1},
      {"box top edge", &box, {10 * kMm, 3 * kMm, 0}, {std::sin(a30), 0, std::cos(a30)}, 1},
      {"box top corner", &box, {10 * kMm, 10 * kMm, 0}, corner_dir, 2}};
  for (const Hit& h : hits) {
    SCOPED_TRACE(h.name);
    SceneDef d;
    d.gravity = {0, 0, 0};
    d.x = h.p_e + (1.2 * kR) * h.n0;
    d.v = -V * h.n0;
    Sim a = make_sim(d, [&](Sim& sim, int mat) { add_mesh_wall(sim, mat, *h.mesh); });
    Sim b = make_sim(d, [&](Sim& sim, int mat) { add_plane_wall(sim, mat, h.p_e, h.n0); });
    Worst err;
    int max_slots = 0, n_contact_steps = 0, region_kind = -1;
    Vec3 n_first{};
    for (int s = 0; s < 100; ++s) {
      a.run(1);
      b.run(1);
      err.add(state_error(a, b, kR, V).worst(), s);
      const MeshSlots ms = slots_of(a.state, 0);
      max_slots = std::max(max_slots, ms.n);
      if (ms.n > 0) {
        ++n_contact_steps;
        if (region_kind < 0) {
          n_first = ms.normal[0];
          const geometry::MeshContacts mcs =
              geometry::sphere_mesh_contacts(*h.mesh, a.state.particles.x[0], kR, 0.0);
          const geometry::TriRegion r = mcs.item[0].region;
          region_kind = geometry::is_vertex(r) ? 2 : geometry::is_edge(r) ? 1 : 0;
        }
      }
    }
    const Vec3 v = a.state.particles.v[0];
    const auto angle_between = [](Vec3 x, Vec3 y) { return std::atan2(norm(cross(x, y)), dot(x, y)); };
    const double a_first = angle_between(n_first, h.n0);
    const double a_rebound = angle_between(v, n_first);
    const double v_tangential = norm(v - dot(v, n_first) * n_first);
    std::printf("[convex %s] region %d, trajectory err %.3g, n_first vs n0 %.3g rad, rebound vs "
                "n_first %.3g rad, tangential %.3g V, e = %.5f\n",
                h.name, region_kind, err.value, a_first, a_rebound, v_tangential / V,
                dot(v, n_first) / V);
    if (h.kind > 0) {
      EXPECT_EQ(region_kind, h.kind);
    } else {
      EXPECT_GE(region_kind, 1);  // a ridge vertex: region vertex or edge of some triangle
    }
    EXPECT_EQ(max_slots, 1);
    EXPECT_GE(n_contact_steps, 10);
    EXPECT_EQ(slots_of(a.state, 0).n, 0) << "the sphere should have left";
    EXPECT_LE(err.value, 1e-12) << "at step " << err.step;
    EXPECT_LE(a_first, 1e-12);
    EXPECT_LE(a_rebound, 1e-6);
    EXPECT_LE(v_tangential, 1e-12 * V);
    EXPECT_GT(dot(v, n_first), 0.4 * V);  // it did rebound (e = 0.5)
  }
}

// ---------------------------------------------------------------------------------------------
// (5) A sphere dropped into the 90 degree concave corner between the floor z = 0 and the side
// x = -10 mm of an open box (make_box, 10 triangles), with gravity tilted 30 degrees towards the
// side, g = 9.81 (-sin 30, 0, -cos 30): it bounces in the corner and settles with two contacts.
// Compared with the same scene on two analytic planes, step by step:
//   - position / R and velocity / V_0 (V_0 = 0.1 m/s) within 1e-10: the forces are the planes'
//     up to rounding but are summed in another order (one mesh entry against two plane entries);
//   - mu = 0: at rest two contacts, each with the plane's overlap and force within 1e-10 (of
//     delta and m g), and the static split N_floor = m g cos 30, N_side = m g sin 30 within
//     1e-6 m g (60 ms = 50 periods of the stiffer contact: the bounces have decayed);
//   - mu = 0.5: the same comparison with the planes (friction history per contact, matched by
//     normal), without the analytic split (friction makes the rest state indeterminate).
void corner_rest(double mu) {
  single_thread();
  const double m = sphere_mass();
  const double tilt = 30.0 * kPi / 180.0;
  const TriangleMesh box = geometry::make_box({-10 * kMm, -10 * kMm, 0.0},
                                              {10 * kMm, 10 * kMm, 20 * kMm}, true);
  ASSERT_EQ(box.n_triangles(), 10);
  SceneDef d;
  d.mu = mu;
  d.gravity = kG * Vec3{-std::sin(tilt), 0.0, -std::cos(tilt)};
  d.x = {-10 * kMm + 1.05 * kR, 0.7 * kMm, 1.05 * kR};
  Sim a = make_sim(d, [&](Sim& sim, int mat) { add_mesh_wall(sim, mat, box); });
  Sim b = make_sim(d, [&](Sim& sim, int mat) {
    add_plane_wall(sim, mat, {0, 0, 0}, {0, 0, 1});           // wall 0: floor
    add_plane_wall(sim, mat, {-10 * kMm, 0, 0}, {1, 0, 0});   // wall 1: side
  });
  const double V0 = 0.1;
  Worst err;
  int max_slots = 0;
  const int n_steps = 4000;  // 60 ms
  for (int s = 0; s < n_steps; ++s) {
    a.run(1);
    b.run(1);
    err.add(state_error(a, b, kR, V0).worst(), s);
    max_slots = std::max(max_slots, slots_of(a.state, 0).n);
  }
  const MeshSlots ms = slots_of(a.state, 0);
  ASSERT_EQ(ms.n, 2) << "two contacts at rest";
  const PlaneContact floor = plane_contact(b.state, 0), side = plane_contact(b.state, 1);
  double worst_delta = 0.0, worst_force = 0.0, worst_split = 0.0;
  for (int q = 0; q < 2; ++q) {
    const bool is_floor = ms.normal[q].z > 0.99;
    EXPECT_TRUE(is_floor || ms.normal[q].x > 0.99) << "normal of contact " << q;
    const PlaneContact& pc = is_floor ? floor : side;
    worst_delta = std::max(worst_delta, std::fabs(ms.delta[q] - pc.delta) / pc.delta);
    worst_force = std::max(worst_force, std::fabs(ms.F_normal[q] - pc.F_normal) / (m * kG));
    const double share = m * kG * (is_floor ? std::cos(tilt) : std::sin(tilt));
    worst_split = std::max(worst_split, std::fabs(ms.F_normal[q] - share) / (m * kG));
  }
  std::printf("[corner mu=%.1f] max contacts %d, trajectory err %.3g (step %lld), overlap err %.3g, "
              "force err %.3g m g, split err %.3g m g (F = %.6g, %.6g x m g)\n",
              mu, max_slots, err.value, static_cast<long long>(err.step), worst_delta, worst_force,
              worst_split, ms.F_normal[0] / (m * kG), ms.F_normal[1] / (m * kG));
  EXPECT_EQ(max_slots, 2);
  EXPECT_LE(err.value, 1e-10) << "at step " << err.step;
  EXPECT_LE(worst_delta, 1e-10);
  EXPECT_LE(worst_force, 1e-10);
  if (mu == 0.0) {
    EXPECT_LE(worst_split, 1e-6);
  }
}

TEST(MeshWall, SphereInConcaveBoxCornerRestsOnTwoContactsFrictionless) { corner_rest(0.0); }
TEST(MeshWall, SphereInConcaveBoxCornerRestsOnTwoContactsWithFriction) { corner_rest(0.5); }

// ---------------------------------------------------------------------------------------------
// (6) Case files. A `{type: mesh, file: floor.stl, scale: 0.001}` wall, the 8-triangle square
// written in mm by TriangleMesh::write_stl (ASCII, shortest round-trip numbers), is read into
// metres and gives the run of the same case with a plane wall (an impact at 0.5 m/s on the shared
// diagonal, gravity 9.81): every step within 1e-12 (position / R, velocity / V). A missing STL
// gives InputError on walls[0].file; a degenerate facet gives InputError naming the STL file and
// the facet.
std::string floor_case(const std::string& wall) {
  return "time: {end: 2.0e-3, step: auto}\n"
         "gravity: [0, 0, -9.81]\n"
         "materials:\n"
         "  alumina: {density: 3827, youngs_modulus: 2.0e7, poisson_ratio: 0.3}\n"
         "interactions:\n"
         "  - materials: [alumina, alumina]\n"
         "    restitution: 0.5\n"
         "    static_friction: 0.5\n"
         "particles:\n"
         "  - {material: alumina, radius: 1.0e-3, position: [0.003, 0.003, 0.0011], "
         "velocity: [0.05, 0, -0.5]}\n"
         "walls:\n"
         "  - " + wall + "\n";
}

TEST(MeshWall, CaseFileStlMeshInMillimetresEqualsPlane) {
  single_thread();
  const std::string dir = scratch_dir("case");
  TriangleMesh mm = flat_grid(-10.0, 10.0, -10.0, 10.0, 2, 2);  // in mm
  mm.write_stl(dir + "/floor.stl", geometry::StlFormat::ascii, "floor_mm");
  Case cm = load_case_text(floor_case("{type: mesh, material: alumina, file: floor.stl, scale: 0.001}"),
                           "mesh.yaml", dir);
  Case cp = load_case_text(
      floor_case("{type: plane, material: alumina, point: [0, 0, 0], normal: [0, 0, 1]}"),
      "plane.yaml", dir);
  ASSERT_EQ(cm.model.meshes.size(), 1u);
  ASSERT_EQ(cm.model.walls.size(), 1u);
  EXPECT_EQ(cm.model.walls[0].mesh, 0);
  const TriangleMesh& m = cm.model.meshes[0];
  EXPECT_EQ(m.n_triangles(), 8);
  const geometry::Aabb box = m.bounds();
  // 10 mm * 0.001: within a rounding of 0.01 m
  EXPECT_NEAR(box.lo.x, -0.01, 1e-17);
  EXPECT_NEAR(box.hi.y, 0.01, 1e-17);
  EXPECT_EQ(box.lo.z, 0.0);
  EXPECT_EQ(box.hi.z, 0.0);
  EXPECT_EQ(cm.model.dt, cp.model.dt);
  Workspace wm, wp;
  initialize(cm.model, cm.state, wm);
  initialize(cp.model, cp.state, wp);
  Worst err;
  int max_slots = 0, n_contact_steps = 0;
  const double V = 0.5;
  while (cm.state.time < cm.model.t_end) {
    step(cm.model, cm.state, wm);
    step(cp.model, cp.state, wp);
    const Particles& p = cm.state.particles;
    const Particles& q = cp.state.particles;
    err.add(std::max({norm(p.x[0] - q.x[0]) / kR, norm(p.v[0] - q.v[0]) / V,
                      norm(p.w[0] - q.w[0]) * kR / V}),
            cm.state.step);
    const MeshSlots ms = slots_of(cm.state, 0);
    max_slots = std::max(max_slots, ms.n);
    n_contact_steps += ms.n > 0;
  }
  std::printf("[case file] %lld steps, %d in contact, trajectory err %.3g, e = %.4f\n",
              static_cast<long long>(cm.state.step), n_contact_steps, err.value,
              cm.state.particles.v[0].z / V);
  EXPECT_GE(n_contact_steps, 12);
  EXPECT_EQ(max_slots, 1);
  EXPECT_LE(err.value, 1e-12) << "at step " << err.step;

  // a missing STL: the key walls[0].file
  try {
    (void)load_case_text(floor_case("{type: mesh, material: alumina, file: nothing.stl, scale: 0.001}"),
                         "missing.yaml", dir);
    ADD_FAILURE() << "a missing STL file was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "walls[0].file") << e.what();
    EXPECT_EQ(e.file(), "missing.yaml");
    EXPECT_NE(std::string(e.what()).find("nothing.stl"), std::string::npos) << e.what();
  }

  // a degenerate facet (three collinear corners) as facet 2 of 3
  {
    std::ofstream f(dir + "/bad.stl");
    f << "solid bad\n"
         "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 10 0 0\n  vertex 0 10 0\n"
         " endloop\nendfacet\n"
         "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 5 5 0\n  vertex 10 10 0\n"
         " endloop\nendfacet\n"
         "facet normal 0 0 1\n outer loop\n  vertex 10 0 0\n  vertex 10 10 0\n  vertex 0 10 0\n"
         " endloop\nendfacet\n"
         "endsolid bad\n";
  }
  try {
    (void)load_case_text(floor_case("{type: mesh, material: alumina, file: bad.stl, scale: 0.001}"),
                         "bad.yaml", dir);
    ADD_FAILURE() << "a degenerate facet was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(fs::path(e.file()), fs::path(dir) / "bad.stl") << e.what();
    EXPECT_EQ(e.key(), "facet 2") << e.what();
    EXPECT_GT(e.line(), 0) << e.what();
  }
  fs::remove_all(dir);
}

// ---------------------------------------------------------------------------------------------
// (7) Moving meshes carry a resting sphere as the analytic plane with the same motion does
// (mu = 0.5 unless stated, e = 0.5, the sphere placed at its static overlap). Compared step by
// step within 1e-10 (position / R, velocity / V, spin R / V):
//   - belt: a flat floor of 2.5 mm cells translating along x at V = 0.1 m/s from 1 ms to 51 ms
//     (5 mm, two cells): the sphere slides, then rolls at 2/7 V against the belt;
//   - frictionless sphere on the same belt: it stays where it is while 5 mm of triangulated
//     floor slides under it (the rebuild trigger of a moving mesh: see the header);
//   - turntable: a flat floor of 2.5 mm cells spinning at 20 rad/s about z from t = 0, the sphere
//     5 mm off the axis (2 rad = 10 mm of floor under it over 100 ms).
void moving_floor(const char* label, double mu, const motion::Schedule& schedule, Vec3 x0,
                  double V, int n_steps, double x_lo, double x_hi, double y_lo, double y_hi) {
  single_thread();
  const double delta0 = hertz_overlap(sphere_mass() * kG);
  const int nx = static_cast<int>(std::lround((x_hi - x_lo) / (2.5 * kMm)));
  const int ny = static_cast<int>(std::lround((y_hi - y_lo) / (2.5 * kMm)));
  const TriangleMesh floor = flat_grid(x_lo, x_hi, y_lo, y_hi, nx, ny);
  SceneDef d;
  d.mu = mu;
  d.x = {x0.x, x0.y, kR - delta0};
  Sim a = make_sim(d, [&](Sim& sim, int mat) { add_mesh_wall(sim, mat, floor, schedule); });
  Sim b = make_sim(d, [&](Sim& sim, int mat) {
    add_plane_wall(sim, mat, {0, 0, 0}, {0, 0, 1}, schedule);
  });
  Worst err;
  int n_not_one = 0;
  for (int s = 0; s < n_steps; ++s) {
    try {
      a.run(1);
    } catch (const RunError& e) {
      const Vec3 x = a.state.particles.x[0];
      ADD_FAILURE() << label << ": the mesh run stopped: " << e.what() << "\n  sphere at ("
                    << x.x / kMm << ", " << x.y / kMm << ", " << x.z / kMm << ") mm, plane run at z = "
                    << b.state.particles.x[0].z / kMm << " mm; neighbour-list rebuilds: mesh "
                    << a.ws.n_rebuilds << ", plane " << b.ws.n_rebuilds << "; largest error before "
                    << err.value << " (step " << err.step << ")";
      return;
    }
    b.run(1);
    err.add(state_error(a, b, kR, V).worst(), s);
    n_not_one += slots_of(a.state, 0).n != 1;
  }
  const Particles& p = a.state.particles;
  const Particles& q = b.state.particles;
  const motion::Pose pose = motion::pose_at(schedule, a.state.time);
  std::printf("[moving %s] %d steps, floor origin moved %.3f mm, sphere moved %.3f mm (plane %.3f), "
              "v = (%.5g, %.5g) m/s; err %.3g (step %lld), steps without one contact %d, "
              "rebuilds %lld / %lld\n",
              label, n_steps, norm(motion::apply(pose, Vec3{})) / kMm, norm(p.x[0] - d.x) / kMm,
              norm(q.x[0] - d.x) / kMm, p.v[0].x, p.v[0].y, err.value,
              static_cast<long long>(err.step), n_not_one, static_cast<long long>(a.ws.n_rebuilds),
              static_cast<long long>(b.ws.n_rebuilds));
  EXPECT_EQ(n_not_one, 0) << "steps without exactly one mesh contact";
  EXPECT_LE(err.value, 1e-10) << "at step " << err.step << " of " << label;
}

TEST(MeshWall, TranslatingMeshFloorDragsSphereLikePlane) {
  const double V = 0.1;
  moving_floor("belt", 0.5,
               motion::make_schedule(
                   {motion::Segment::translate(1e-3, 51e-3, {V, 0, 0}, motion::Frame::world)}),
               {0, 0, 0}, V, 4000, -20 * kMm, 10 * kMm, -5 * kMm, 5 * kMm);
}

TEST(MeshWall, TranslatingMeshFloorSlidesUnderFrictionlessSphereLikePlane) {
  const double V = 0.1;
  moving_floor("belt, mu = 0", 0.0,
               motion::make_schedule(
                   {motion::Segment::translate(1e-3, 51e-3, {V, 0, 0}, motion::Frame::world)}),
               {0, 0, 0}, V, 4000, -20 * kMm, 10 * kMm, -5 * kMm, 5 * kMm);
}

TEST(MeshWall, SpinningMeshFloorCarriesSphereLikePlane) {
  const double Omega = 20.0, r = 5 * kMm;
  moving_floor("turntable", 0.5,
               motion::make_schedule({motion::Segment::spin(0.0, 1e9, {0, 0, 1}, {0, 0, 0}, Omega,
                                                            motion::Frame::world)}),
               {r, 0, 0}, Omega * r, 6600, -15 * kMm, 15 * kMm, -15 * kMm, 15 * kMm);
}

// ---------------------------------------------------------------------------------------------
// A lid coming down onto a sphere at rest on a floor: a flat mesh of 2.5 mm cells 5 mm above the
// sphere, lowered at 0.2 m/s by 5.02 mm (to press the sphere by 0.02 mm), beside the same lid as
// an analytic plane. A moving mesh needs a new neighbour list only once a particle can touch it
// (neighbor_list.cpp: needs_rebuild): while the lid is far, its ~25 skin/2 strides rebuild
// nothing (the plane's approach test counts each), and the contact, when it comes, is the plane's.
TEST(MeshWall, DescendingMeshLidMeetsSphereLikePlaneWithoutRebuildsOnTheWay) {
  single_thread();
  const double delta0 = hertz_overlap(sphere_mass() * kG);
  const double V = 0.2, gap = 5 * kMm, press = 0.02 * kMm;
  const double z_lid = 2 * kR - delta0 + gap, t0 = 1e-3, t1 = t0 + (gap + press) / V;
  TriangleMesh lid = flat_grid(-5 * kMm, 5 * kMm, -5 * kMm, 5 * kMm, 4, 4);
  for (Vec3& v : lid.vertices) v.z = z_lid;
  const motion::Schedule down =
      motion::make_schedule({motion::Segment::translate(t0, t1, {0, 0, -V}, motion::Frame::world)});
  SceneDef d;
  d.mu = 0.5;
  d.x = {0.3 * kMm, -0.2 * kMm, kR - delta0};
  Sim a = make_sim(d, [&](Sim& sim, int mat) {
    add_plane_wall(sim, mat, {0, 0, 0}, {0, 0, 1});
    add_mesh_wall(sim, mat, lid, down);
  });
  Sim b = make_sim(d, [&](Sim& sim, int mat) {
    add_plane_wall(sim, mat, {0, 0, 0}, {0, 0, 1});
    add_plane_wall(sim, mat, {0, 0, z_lid}, {0, 0, -1}, down);
  });
  ASSERT_EQ(a.model.dt, b.model.dt);
  const int n_steps = static_cast<int>(std::ceil((t1 + 2e-3) / a.model.dt));
  Worst err;
  int64_t rebuilds_before_touch = -1;
  for (int s = 0; s < n_steps; ++s) {
    a.run(1);
    b.run(1);
    err.add(state_error(a, b, kR, V).worst(), s);
    if (rebuilds_before_touch < 0 && slots_of(a.state, 1).n > 0)
      rebuilds_before_touch = a.ws.n_rebuilds;
  }
  const MeshSlots ms = slots_of(a.state, 1);
  const PlaneContact pc = plane_contact(b.state, 1);
  std::printf("[lid] %d steps; err %.3g (step %lld); rebuilds mesh %lld (%lld at first touch), "
              "plane %lld; lid force mesh %.6g N, plane %.6g N\n",
              n_steps, err.value, static_cast<long long>(err.step),
              static_cast<long long>(a.ws.n_rebuilds),
              static_cast<long long>(rebuilds_before_touch),
              static_cast<long long>(b.ws.n_rebuilds), ms.n > 0 ? ms.F_normal[0] : 0.0,
              pc.F_normal);
  ASSERT_EQ(ms.n, 1) << "the lid should press the sphere";
  ASSERT_TRUE(pc.is_touching);
  EXPECT_GT(pc.F_normal, 0.0);
  EXPECT_LE(std::fabs(ms.F_normal[0] - pc.F_normal), 1e-10 * pc.F_normal);
  EXPECT_LE(err.value, 1e-10) << "at step " << err.step;
  // the first build, and the one when the lid came within reach
  EXPECT_LE(rebuilds_before_touch, 2);
  EXPECT_GE(b.ws.n_rebuilds, 20);  // the plane's approach test: one per skin/2 of the 5 mm
}

}  // namespace
}  // namespace sg::test
