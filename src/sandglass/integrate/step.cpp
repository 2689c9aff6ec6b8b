#include "sandglass/integrate/step.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <utility>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "sandglass/core/error.hpp"
#include "sandglass/geometry/frustum.hpp"
#include "sandglass/geometry/mesh_contact.hpp"
#include "sandglass/integrate/pair_batch.hpp"
#include "sandglass/neighbor/neighbor_list.hpp"
#include "sandglass/wall/servo.hpp"

namespace sg {

double wall_R_star(double R, double kappa) {
  if (kappa == 0.0) return R;
  const double inv = 1.0 / R + kappa;  // 1/R'' across the meridian
  // a sphere as curved as a concave wall (or more) would conform: keep the Hertz form finite
  const double R2 = inv > 1e-3 / R ? 1.0 / inv : 1e3 * R;
  return std::sqrt(R * R2);
}

namespace {

// Geometry and kinematics of one contact.
struct Geometry {
  contact::ContactInput in;
  double r_i = 0.0, r_j = 0.0;  // lever arms (m): centre to contact point along -n / +n
  Vec3 v_wall, w_wall;          // a wall's material velocity at the contact point and its spin, now
};

// Power of a wall on the particle through one contact (W): F . v_wall(x_c) + M_r . omega_wall,
// what the contact passes to the particle beyond what its relative motion takes (energy.csv).
double wall_power(const Geometry& g, const contact::ContactResult& r) {
  return dot(r.force, g.v_wall) + dot(r.torque_roll, g.w_wall);
}

// Particle i against wall w, with normal n (from the wall to the centre) and overlap delta: the
// same for a plane and for each contact of a mesh.
// kappa: the wall's normal curvature across the contact (1/m, > 0 convex, < 0 concave, 0 flat;
// see wall_R_star).
Geometry wall_contact_geometry(const Model& model, const State& state, const Workspace& ws, int i,
                               int w, Vec3 n, double delta, bool springs_move,
                               const contact::PairParams& pp, double kappa = 0.0) {
  const Particles& p = state.particles;
  const double Ri = p.radius[i];
  Geometry g;
  contact::ContactInput& c = g.in;
  c.dt = model.dt;
  c.n = n;
  c.delta = delta;
  c.R_star = wall_R_star(Ri, kappa);
  c.R_roll = Ri;
  c.m_star = p.mass[i];
  c.m_min = p.mass[i];
  if (pp.rolling == contact::RollingModel::type_c) c.I_r = p.inertia[i] + p.mass[i] * Ri * Ri;
  if (pp.rolling == contact::RollingModel::type_a) c.I_s = p.inertia[i];
  g.r_i = Ri - 0.5 * delta;
  // the wall's material velocity at the contact point, mid-step for springs, now for dashpots
  const Vec3 x_c = p.x[i] - g.r_i * n;
  const motion::Twist& tw_now = ws.walls_now[w].twist;
  const motion::Twist& tw_mid = ws.walls_mid[w].twist;
  g.v_wall = motion::velocity_of(tw_now, x_c);
  g.w_wall = tw_now.omega;
  c.v = ws.v_eval[i] - g.v_wall - g.r_i * cross(ws.w_eval[i], n);
  c.w = ws.w_eval[i] - tw_now.omega;
  if (springs_move) {
    // over the step the contact point moved with the particle: take the wall's velocity where
    // it was at mid-step, or a rotating wall shows a spurious slip of omega^2 r dt / 2
    const Vec3 x_mid = x_c - (0.5 * model.dt) * p.v[i];
    c.v_step = p.v[i] - motion::velocity_of(tw_mid, x_mid) - g.r_i * cross(p.w[i], n);
    c.w_step = p.w[i] - tw_mid.omega;
  }
  return g;
}

// kPeriodic: the branch vector is the nearest image (model/periodic.hpp); instantiated apart so
// that a case without periodic axes pays nothing for them.
template <bool kPeriodic>
Geometry pair_geometry(const Model& model, const State& state, const Workspace& ws, int i, int j,
                       bool springs_move, const contact::PairParams& pp);

Geometry contact_geometry(const Model& model, const State& state, const Workspace& ws, int k,
                          bool springs_move, const contact::PairParams& pp) {
  const Particles& p = state.particles;
  const int i = state.contacts.i[k];
  const int j = state.contacts.j[k];
  if (j < 0 && model.walls[-(j + 1)].is_frustum) {
    const Wall& fw = model.walls[-(j + 1)];
    const WallFrame& wall = ws.walls_now[-(j + 1)];
    const geometry::FrustumClosest q =
        geometry::frustum_closest(p.x[i], wall.point, wall.normal, fw.r0, fw.z0, fw.r1, fw.z1);
    return wall_contact_geometry(model, state, ws, i, -(j + 1), q.n, p.radius[i] - q.dist,
                                 springs_move, pp, q.kappa);
  }
  if (j < 0) {
    const WallFrame& wall = ws.walls_now[-(j + 1)];
    return wall_contact_geometry(model, state, ws, i, -(j + 1), wall.normal,
                                 p.radius[i] - dot(p.x[i] - wall.point, wall.normal), springs_move,
                                 pp);
  }
  return model.periodic.any ? pair_geometry<true>(model, state, ws, i, j, springs_move, pp)
                            : pair_geometry<false>(model, state, ws, i, j, springs_move, pp);
}

template <bool kPeriodic>
Geometry pair_geometry(const Model& model, const State& state, const Workspace& ws, int i, int j,
                       bool springs_move, const contact::PairParams& pp) {
  const Particles& p = state.particles;
  Geometry g;
  contact::ContactInput& c = g.in;
  c.dt = model.dt;
  const double Ri = p.radius[i], Rj = p.radius[j];
  Vec3 d = p.x[i] - p.x[j];
  if constexpr (kPeriodic) d = min_image(model.periodic, d);
  const double dist = norm(d);
  c.n = dist > 0.0 ? (1.0 / dist) * d : Vec3{0, 0, 1};
  c.delta = Ri + Rj - dist;
  c.R_star = Ri * Rj / (Ri + Rj);
  c.m_star = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
  c.m_min = std::min(p.mass[i], p.mass[j]);
  // the inertias only for the rolling model that uses them (each costs three divisions)
  if (pp.rolling == contact::RollingModel::type_c) {
    const double a = p.inertia[i] + p.mass[i] * Ri * Ri, b = p.inertia[j] + p.mass[j] * Rj * Rj;
    c.I_r = a * b / (a + b);
  }
  if (pp.rolling == contact::RollingModel::type_a)
    c.I_s = p.inertia[i] * p.inertia[j] / (p.inertia[i] + p.inertia[j]);
  g.r_i = Ri - 0.5 * c.delta;
  g.r_j = Rj - 0.5 * c.delta;
  // v_i + w_i x (-r_i n) - v_j - w_j x (r_j n)
  c.v = ws.v_eval[i] - ws.v_eval[j] - g.r_i * cross(ws.w_eval[i], c.n) -
        g.r_j * cross(ws.w_eval[j], c.n);
  c.w = ws.w_eval[i] - ws.w_eval[j];
  if (springs_move) {
    c.v_step = p.v[i] - p.v[j] - g.r_i * cross(p.w[i], c.n) - g.r_j * cross(p.w[j], c.n);
    c.w_step = p.w[i] - p.w[j];
  }
  return g;
}

// Lab gravity in the simulation's coordinates: in a centrifuge it turns with the frame (constant
// only when it is parallel to the axis).
Vec3 lab_gravity(const Model& model, double t) {
  return model.has_frame ? motion::gravity_in_frame(model.frame, t, model.gravity) : model.gravity;
}

double adhesion_g(const Model& model, const State& state, const contact::PairParams& pp,
                  const Geometry& g, Vec3 x_i) {
  return pp.g_adh_local
             ? motion::artificial_gravity_magnitude(model.frame, state.time, x_i - g.r_i * g.in.n,
                                                    lab_gravity(model, state.time))
             : pp.g_adh;
}

// Fictitious acceleration of the rotating frame at time t; the Euler term uses the rate of
// omega averaged over the step around t, so a spin-up ramp with kinks stays second order.
Vec3 frame_acceleration(const Model& model, double t, Vec3 x, Vec3 v) {
  const motion::RotatingFrame& f = model.frame;
  const Vec3 w = motion::omega_vector_at(f, t);
  const double t0 = std::max(0.0, t - 0.5 * model.dt), t1 = t + 0.5 * model.dt;
  const Vec3 dw = ((motion::omega_at(f, t1) - motion::omega_at(f, t0)) / (t1 - t0)) * f.axis;
  const Vec3 r = x - f.centre;
  return -cross(w, cross(w, r)) - 2.0 * cross(w, v) - cross(dw, r);
}

// What one contact does to its particles: the force on i (j gets -force) and the torques.
struct Shares {
  Vec3 force, torque_i, torque_j;
};

// Contact entry k of particle i with a mesh wall: select the distinct contacts among its
// candidate triangles, carry each one's history by matching normals, and evaluate the law for
// each. Gives the summed force and torque of the entry; returns the largest overlap.
double mesh_entry(const Model& model, State& state, Workspace& ws, int k, bool springs_move,
                  const contact::PairParams& pp, int& n_truncated, EnergyTerms& e, Shares& out) {
  const Particles& p = state.particles;
  Contacts& cs = state.contacts;
  const int i = cs.i[k], w = -(cs.j[k] + 1);
  const geometry::TriangleMesh& mesh = model.meshes[model.walls[w].mesh];
  const std::vector<Vec3>& V = ws.mesh_vertices[w];
  const std::vector<Vec3>& N = ws.mesh_normals[w];
  const int set = cs.mesh_set[k];
  const int t0 = ws.tri_start[set], n_t = ws.tri_start[set + 1] - t0;
  const Vec3 c = p.x[i];
  const auto at = [&](int q) {
    const int t = ws.tri_ids[t0 + q];
    const auto& tri = mesh.triangles[t];
    return geometry::mesh_candidate(c, V[tri[0]], V[tri[1]], V[tri[2]], N[t], t);
  };
  // each candidate's closest point once, keeping those within reach (select_mesh_contacts skips
  // the others with the same test, and takes one pass over the candidates per contact); a
  // triangle whose plane is out of reach is passed over without its closest point
  union Kept {
    geometry::MeshCandidate q;
    Kept() {}  // left uninitialised
  };
  constexpr int kKept = 8;
  Kept kept[kKept];
  int n_kept = 0;
  const double cut = p.radius[i] + pp.delta_adh, cut2 = cut * cut;
  for (int q = 0; q < n_t && n_kept <= kKept; ++q) {
    const int t = ws.tri_ids[t0 + q];
    if (geometry::is_beyond_plane(c, V[mesh.triangles[t][0]], N[t], cut)) continue;
    const geometry::MeshCandidate m = at(q);
    if (!(m.dist2 < cut2)) continue;
    if (n_kept < kKept) kept[n_kept].q = m;
    ++n_kept;
  }
  MeshSlots& slots = state.mesh_slots[set];
  if (n_kept == 0 && slots.n == 0) {  // nothing within reach, before or now
    out = Shares{};
    cs.delta[k] = -1.0;
    cs.F_normal[k] = cs.F_t[k] = 0.0;
    cs.is_active[k] = 0;
    return -1.0;
  }
  const geometry::MeshContacts now =
      n_kept <= kKept ? geometry::select_mesh_contacts(
                            n_kept, [&](int q) { return kept[q].q; }, c, p.radius[i], pp.delta_adh)
                      : geometry::select_mesh_contacts(n_t, at, c, p.radius[i], pp.delta_adh);
  if (now.is_truncated) ++n_truncated;  // a fifth distinct contact was dropped
  int match[geometry::kMaxMeshContacts];
  geometry::match_mesh_contacts(slots.normal, slots.n, now, 0.5, match);  // within 60 degrees

  // the slots are rewritten in place: the earlier histories first
  union Old {
    contact::ContactHistory h;
    Old() {}  // left uninitialised
  };
  Old old[MeshSlots::kMax];
  const int n_before = slots.n;
  Vec3 force{}, torque{};
  double worst = -1e300, F_normal = 0.0, F_t = 0.0, power = 0.0, p_wall = 0.0, released = 0.0;
  for (int q = 0; q < n_before; ++q) {
    old[q].h = slots.history[q];
    released += slots.history[q].e_spring;
  }
  for (int q = 0; q < now.n; ++q) {
    contact::ContactHistory h = match[q] >= 0 ? old[match[q]].h : contact::ContactHistory{};
    Geometry g = wall_contact_geometry(model, state, ws, i, w, now.item[q].n, now.item[q].delta,
                                       springs_move, pp);
    g.in.g_adh = adhesion_g(model, state, pp, g, c);
    const contact::ContactResult r = contact::evaluate_contact(pp, g.in, h);
    force += r.force;
    torque += cross(-g.r_i * g.in.n, r.F_t) + r.torque_roll;
    slots.history[q] = h;
    power += r.power;
    p_wall += wall_power(g, r);
    released -= h.e_spring;
    slots.normal[q] = g.in.n;
    slots.delta[q] = g.in.delta;
    slots.F_normal[q] = r.F_normal;
    slots.F_t[q] = norm(r.F_t);
    worst = std::max(worst, g.in.delta);
    F_normal += r.F_normal;
    F_t += slots.F_t[q];
  }
  // slots past the contacts stay zero (as a default MeshSlots)
  for (int q = now.n; q < n_before; ++q) {
    slots.history[q] = contact::ContactHistory{};
    slots.normal[q] = Vec3{};
    slots.delta[q] = slots.F_normal[q] = slots.F_t[q] = 0.0;
  }
  slots.n = now.n;
  out = {force, torque, {}};
  e.power += power;
  e.power_ext += p_wall;
  e.released += released;
  cs.delta[k] = now.n > 0 ? worst : -1.0;
  cs.F_normal[k] = F_normal;
  cs.F_t[k] = F_t;
  cs.is_active[k] = now.n > 0 && (worst > 0.0 || F_normal != 0.0);
  return cs.delta[k];
}

// Candidate k, a pair of particles i < j within reach: the contact law, inlined with its
// geometry so that the hot loop keeps everything in registers. Returns the overlap.
template <bool kPeriodic>
#if defined(__GNUC__)
[[gnu::flatten]]
#endif
double
pair_entry(const Model& model, State& state, const Workspace& ws, int k, int i, int j,
           bool springs_move, const contact::PairParams& pp, EnergyTerms& e, Shares& out) {
  Contacts& cs = state.contacts;
  const Geometry g = pair_geometry<kPeriodic>(model, state, ws, i, j, springs_move, pp);
  contact::ContactInput in = g.in;
  in.g_adh = adhesion_g(model, state, pp, g, state.particles.x[i]);
  const contact::ContactResult r = contact::evaluate_contact(pp, in, cs.history[k]);
  out.force = r.force;
  out.torque_i = cross(-g.r_i * in.n, r.F_t) + r.torque_roll;
  out.torque_j = cross(g.r_j * in.n, -r.F_t) - r.torque_roll;
  e.power += r.power;
  e.released += r.released;
  cs.delta[k] = in.delta;
  cs.F_normal[k] = r.F_normal;
  cs.F_t[k] = norm(r.F_t);
  cs.is_active[k] = in.delta > 0.0 || r.F_normal != 0.0;
  return in.delta;
}

// The worst overlap of a force pass: overlap / smaller radius, and its contact.
struct Worst : WorstOverlap {
  int n_truncated = 0;  // mesh entries that had more distinct contacts than kMaxMeshContacts
  // the closing kick's checks (compute_forces with a kick): particles whose velocity is not
  // finite, the largest squared speed (m^2/s^2)
  int n_nan = 0;
  double v2_max = 0.0;
};

OverlapReport report(const State& state, Worst w) {
  OverlapReport r;
  r.ratio = w.ratio;
  if (w.k < 0) return r;
  const int64_t i = state.particles.id[state.contacts.i[w.k]];
  const int j = state.contacts.j[w.k];
  r.is_wall = j < 0;
  r.pair = j >= 0
               ? "particles " + std::to_string(i) + " and " + std::to_string(state.particles.id[j])
               : "particle " + std::to_string(i) + " and wall " + std::to_string(-(j + 1));
  return r;
}

[[noreturn]] void fail_overlap(const Model& model, const State& state, Worst w) {
  std::ostringstream os;
  os << "run stopped at step " << state.step << ", t = " << state.time << " s: overlap of "
     << report(state, w).pair << " is " << w.ratio * 100.0 << " % of the smaller radius (limit "
     << model.max_overlap_fraction * 100.0
     << " %). Likely cause: a time step too large for the stiffness, an impact too fast for the "
        "Young's modulus, or particles placed overlapping.";
  throw RunError(os.str());
}

// Pass 1 visits the particles in blocks of ws.block (state/workspace.hpp), a block on one
// thread: each particle's own contacts (those with contacts.i == it, contiguous in the list),
// their force and torque summed on the block's particles as they are evaluated, and the energy
// terms summed per block (account_energy adds the blocks in order). The blocks, and the order in
// which a block is visited, do not depend on the thread count, so neither do the sums.

// The batch of pair contacts that pass 1 collects (integrate/pair_batch.hpp).
struct Batch {
  int k[kLanes];
  int n = 0;
  const contact::PairParams* pp = nullptr;
};

// Evaluate the batch b: pair_batch (kPlane false) or plane_batch, for its parameter set's models.
template <bool kPeriodic, bool kPlane>
void run_batch(const Model& model, State& state, Workspace& ws, Batch& b, bool springs_move,
               EnergyTerms& e, WorstOverlap& worst, BlockSums& sums) {
  if (b.n == 0) return;
  contact::with_models(*b.pp, [&]<contact::RollingModel R, contact::AdhesionModel A>() {
    if constexpr (kPlane)
      plane_batch<R, A>(model, state, ws, b.k, b.n, springs_move, *b.pp, e, worst, sums);
    else
      pair_batch<kPeriodic, R, A>(model, state, ws, b.k, b.n, springs_move, *b.pp, e, worst, sums);
  });
  b.n = 0;
}

// This thread's run of blocks [begin, end) when the blocks of the given costs are cut into one
// run per thread of about equal cost (a block goes where the middle of its cost falls).
std::pair<int, int> share_of_blocks(const std::vector<double>& cost) {
  const int n_blocks = static_cast<int>(cost.size());
#ifdef _OPENMP
  const int T = omp_get_num_threads(), t = omp_get_thread_num();
#else
  const int T = 1, t = 0;
#endif
  if (T == 1) return {0, n_blocks};
  double total = 0.0;
  for (double c : cost) total += c;
  const double lo = total * t / T, hi = total * (t + 1) / T;
  int begin = n_blocks, end = n_blocks;
  double before = 0.0;
  for (int b = 0; b < n_blocks; ++b) {
    const double mid = before + 0.5 * cost[b];
    if (begin == n_blocks && mid >= lo) begin = b;
    if (mid >= hi && t + 1 < T) {
      end = b;
      break;
    }
    before += cost[b];
  }
  return {begin, std::max(begin, end)};
}

// ---- the force pass in stages: per block of particles, body forces, then the candidates sorted
// into batches and single visits, then those run; then, per particle, the partners' shares

// A block's particles: gravity and, in a moving frame, the frame's inertial force (its power
// booked for the energy balance).
void block_body_forces(const Model& model, const State& state, Workspace& ws, Vec3 g_lab,
                       BlockSums& sums) {
  const Particles& p = state.particles;
  for (int i = sums.i0; i < sums.i1; ++i) {
    Vec3 f = p.mass[i] * g_lab;
    if (model.has_frame) {
      // the frame's work: everything beyond the constant model.gravity of the potential energy
      const Vec3 a = frame_acceleration(model, state.time, p.x[i], ws.v_eval[i]);
      ws.power_body[i] = p.mass[i] * dot(g_lab - model.gravity + a, ws.v_eval[i]);
      f += p.mass[i] * a;
    }
    sums.f[i - sums.i0] = f;
    sums.t[i - sums.i0] = Vec3{};
  }
}

// The lists of a block's contacts: the pairs in reach (for the batches), the planar walls (their
// own batches), the others that need work (walls of other kinds, pairs that just went out of
// reach, pairs under a local g); the pairs out of reach that were already inactive (most
// candidates) are in none.
struct BlockLists {
  std::vector<int> to_batch, to_visit, to_plane;
  int n_batch = 0, n_visit = 0, n_plane = 0;
};

template <bool kPeriodic>
void sort_candidates(const Model& model, State& state, const Workspace& ws, bool one_material,
                     int i0, int i1, BlockLists& l) {
  const Particles& p = state.particles;
  Contacts& cs = state.contacts;
  const int k0 = ws.i_start[i0], k1 = ws.i_start[i1];
  if (l.to_batch.size() < static_cast<size_t>(k1 - k0)) {
    l.to_batch.resize(k1 - k0);
    l.to_visit.resize(k1 - k0);
    l.to_plane.resize(k1 - k0);
  }
  int* const batch_out = l.to_batch.data();
  int* const visit_out = l.to_visit.data();
  int* const plane_out = l.to_plane.data();
  int n_batch = 0, n_visit = 0, n_plane = 0;
  for (int i = i0; i < i1; ++i) {
    int k = ws.i_start[i];
    const int k_end = ws.i_start[i + 1];
    // its walls first (j < 0), then its partners j > i (neighbor_list.cpp)
    for (; k < k_end && cs.j[k] < 0; ++k) {
      const Wall& wall = model.walls[-(cs.j[k] + 1)];
      const contact::PairParams& pp =
          one_material ? model.pairs[0] : model.pair(p.material[i], wall.material);
      const bool planar = wall.mesh < 0 && !wall.is_frustum && !pp.g_adh_local;
      plane_out[n_plane] = k;
      n_plane += planar;
      visit_out[n_visit] = k;
      n_visit += !planar;
    }
    const Vec3 x_i = p.x[i];
    const double R_i = p.radius[i];
    const int m_i = p.material[i];
    // (bitwise, not branches: whether a candidate is in reach is a coin toss the branch
    // predictor loses)
    for (; k < k_end; ++k) {
      const int j = cs.j[k];
      const contact::PairParams& pp =
          one_material ? model.pairs[0] : model.pair(m_i, p.material[j]);
      const double reach = R_i + p.radius[j] + pp.delta_adh;
      Vec3 d = x_i - p.x[j];
      if constexpr (kPeriodic) d = min_image(model.periodic, d);
      const int in_reach = !(norm2(d) > reach * reach);
      const int local = pp.g_adh_local != 0, active = cs.is_active[k] != 0;
      // the history of a pair in reach is read and written below: ask for its line now, so
      // that the loads of the batches find it (one in three candidates is in reach, too
      // sparse for the hardware's stream prefetch)
      SG_PREFETCH_W(&cs.history[in_reach ? k : k_end - 1]);
      batch_out[n_batch] = k;
      n_batch += in_reach & (1 - local);
      visit_out[n_visit] = k;
      n_visit += (in_reach & local) | ((1 - in_reach) & active);
    }
  }
  l.n_batch = n_batch;
  l.n_visit = n_visit;
  l.n_plane = n_plane;
}

// The contacts that need work one at a time: a pair that went out of reach (no force, its
// history reset), a pair under a local g, a mesh or frustum wall, a planar wall under a local g.
template <bool kPeriodic>
void visit_contacts(const Model& model, State& state, Workspace& ws, bool one_material,
                    bool springs_move, const BlockLists& l, int& n_truncated, EnergyTerms& e,
                    WorstOverlap& t_worst, BlockSums& sums) {
  Particles& p = state.particles;
  Contacts& cs = state.contacts;
  for (int q = 0; q < l.n_visit; ++q) {
    const int k = l.to_visit[q];
    const int i = cs.i[k], j = cs.j[k];
    // (one material: one parameter set, no lookup)
    const contact::PairParams& pp =
        one_material
            ? model.pairs[0]
            : model.pair(p.material[i], j >= 0 ? p.material[j] : model.walls[-(j + 1)].material);
    if (j >= 0) {
      // a pair out of reach (that was active, or it would not be here): no force, history reset
      const double reach = p.radius[i] + p.radius[j] + pp.delta_adh;
      Vec3 d = p.x[i] - p.x[j];
      if constexpr (kPeriodic) d = min_image(model.periodic, d);
      const double d2 = norm2(d);
      if (d2 > reach * reach) {
        e.released += cs.history[k].e_spring;
        cs.history[k] = contact::ContactHistory{};
        cs.delta[k] = p.radius[i] + p.radius[j] - std::sqrt(d2);
        cs.F_normal[k] = cs.F_t[k] = 0.0;
        cs.is_active[k] = 0;
        sums.put(ws, k, i, j, false, {}, {}, {});
        continue;
      }
    }
    double delta;
    Shares out;
    if (j >= 0) {
      delta = pair_entry<kPeriodic>(model, state, ws, k, i, j, springs_move, pp, e, out);
    } else if (cs.mesh_set[k] >= 0) {
      delta = mesh_entry(model, state, ws, k, springs_move, pp, n_truncated, e, out);
    } else {
      Geometry g = contact_geometry(model, state, ws, k, springs_move, pp);
      g.in.g_adh = adhesion_g(model, state, pp, g, p.x[i]);
      const contact::ContactResult r = contact::evaluate_contact(pp, g.in, cs.history[k]);
      out = {r.force, cross(-g.r_i * g.in.n, r.F_t) + r.torque_roll, {}};
      e.power += r.power;
      e.power_ext += wall_power(g, r);
      e.released += r.released;
      cs.delta[k] = g.in.delta;
      cs.F_normal[k] = r.F_normal;
      cs.F_t[k] = norm(r.F_t);
      cs.is_active[k] = g.in.delta > 0.0 || r.F_normal != 0.0;
      delta = g.in.delta;
    }
    sums.put(ws, k, i, j, cs.is_active[k] != 0, out.force, out.torque_i, out.torque_j);
    const double r_min = j >= 0 ? std::min(p.radius[i], p.radius[j]) : p.radius[i];
    t_worst.see(delta / r_min, k);
  }
}

// The listed contacts in batches of one parameter set each (pairs, or planar walls: kPlane).
template <bool kPeriodic, bool kPlane>
void run_batches(const Model& model, State& state, Workspace& ws, bool one_material,
                 bool springs_move, const std::vector<int>& list, int n_list, Batch& batch,
                 EnergyTerms& e, WorstOverlap& t_worst, BlockSums& sums) {
  const Particles& p = state.particles;
  const Contacts& cs = state.contacts;
  for (int q = 0; q < n_list; ++q) {
    const int k = list[q], j = cs.j[k];
    const contact::PairParams& pp =
        one_material ? model.pairs[0]
                     : model.pair(p.material[cs.i[k]],
                                  j >= 0 ? p.material[j] : model.walls[-(j + 1)].material);
    if (batch.n == kLanes || (batch.n > 0 && batch.pp != &pp))
      run_batch<kPeriodic, kPlane>(model, state, ws, batch, springs_move, e, t_worst, sums);
    batch.pp = &pp;
    batch.k[batch.n++] = k;
  }
  run_batch<kPeriodic, kPlane>(model, state, ws, batch, springs_move, e, t_worst, sums);
}

// Pass 2, per particle: the contacts from earlier blocks where it is the partner, in list order
// (their kept slots; an inactive one holds zeros); then, with a kick, the step's closing
// half-kick of the velocities (one pass over the particles instead of two).
void partner_sums_and_kick(State& state, const Workspace& ws, double kick, Worst& worst) {
  Particles& p = state.particles;
  const int n = static_cast<int>(p.size());
  int n_nan = 0;
  double v2_max = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : n_nan) reduction(max : v2_max) \
    if (n > kMinParallel)
  for (int q = 0; q < n; ++q) {
    Vec3 f = p.f[q], t = p.torque[q];
    if (ws.j_start[q] != ws.j_start[q + 1]) {
      for (int s = ws.j_start[q]; s < ws.j_start[q + 1]; ++s) {
        f -= ws.kept_force[s];
        t += ws.kept_torque[s];
      }
      p.f[q] = f;
      p.torque[q] = t;
    }
    if (kick > 0.0) {
      p.v[q] += (kick / p.mass[q]) * f;
      p.w[q] += (kick / p.inertia[q]) * t;
      const Vec3 v = p.v[q];
      if (!std::isfinite(v.x + v.y + v.z)) ++n_nan;
      v2_max = std::max(v2_max, norm2(v));
    }
  }
  worst.n_nan = n_nan;
  worst.v2_max = v2_max;
}

template <bool kPeriodic>
Worst compute_forces_t(const Model& model, State& state, Workspace& ws, bool springs_move,
                       double kick) {
  Particles& p = state.particles;
  const int n = static_cast<int>(p.size());
  const int n_c = static_cast<int>(state.contacts.size());
  const int B = ws.block;  // as the gather index was built for these n particles
  const int n_blocks = (n + B - 1) / B;
  ws.energy_blocks.resize(n_blocks);
  const Vec3 g_lab = lab_gravity(model, state.time);
  ws.power_body.resize(model.has_frame ? n : 0);

  const bool one_material = model.n_materials() == 1;

  // the blocks' costs for sharing them out: each block's time in the last pass, its candidate
  // count before the first (or when the blocks change)
  if (ws.block_cost.size() != static_cast<size_t>(n_blocks)) {
    ws.block_cost.resize(n_blocks);
    for (int b = 0; b < n_blocks; ++b)
      ws.block_cost[b] = ws.i_start[std::min(n, (b + 1) * B)] - ws.i_start[b * B] + 1.0;
  }
  ws.block_time.resize(n_blocks);

  // pass 1: per block of particles, their own contacts; the partner's share is left in its slot
  // for pass 2. Each thread takes a run of blocks of about equal cost (which thread takes a block
  // changes no result: the sums are per block).
  Worst worst;
  int n_truncated = 0;
#pragma omp parallel if (n_c + n > kMinParallel) reduction(+ : n_truncated)
  {
    WorstOverlap t_worst;
    Batch batch;
    BlockSums sums;
    BlockLists lists;
    const auto [b_begin, b_end] = share_of_blocks(ws.block_cost);
    for (int b = b_begin; b < b_end; ++b) {
      const auto t0 = std::chrono::steady_clock::now();
      EnergyTerms e;
      const int i0 = b * B, i1 = std::min(n, (b + 1) * B);
      sums.i0 = i0;
      sums.i1 = i1;
      block_body_forces(model, state, ws, g_lab, sums);
      sort_candidates<kPeriodic>(model, state, ws, one_material, i0, i1, lists);
      visit_contacts<kPeriodic>(model, state, ws, one_material, springs_move, lists, n_truncated, e,
                                t_worst, sums);
      run_batches<kPeriodic, false>(model, state, ws, one_material, springs_move, lists.to_batch,
                                    lists.n_batch, batch, e, t_worst, sums);
      run_batches<kPeriodic, true>(model, state, ws, one_material, springs_move, lists.to_plane,
                                   lists.n_plane, batch, e, t_worst, sums);
      ws.energy_blocks[b] = e;
      for (int i = i0; i < i1; ++i) {
        p.f[i] = sums.f[i - i0];
        p.torque[i] = sums.t[i - i0];
      }
      ws.block_time[b] =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
#pragma omp critical
    worst.see(t_worst.ratio, t_worst.k);
  }

  partner_sums_and_kick(state, ws, kick, worst);
  ws.block_cost.swap(ws.block_time);
  worst.n_truncated = n_truncated;
  return worst;
}

// The force pass; with kick > 0 (s) it ends with v += kick f/m, w += kick torque/I.
Worst compute_forces(const Model& model, State& state, Workspace& ws, bool springs_move,
                     double kick = 0.0) {
  return model.periodic.any ? compute_forces_t<true>(model, state, ws, springs_move, kick)
                            : compute_forces_t<false>(model, state, ws, springs_move, kick);
}

[[noreturn]] void fail_state(const Model& model, const State& state) {
  const Particles& p = state.particles;
  std::ostringstream os;
  os << "run stopped at step " << state.step << ", t = " << state.time << " s: ";
  // a non-finite state first, in any particle: a finite but huge speed elsewhere is its
  // consequence, not its cause
  for (size_t q = 0; q < p.size(); ++q) {
    const Vec3 x = p.x[q], v = p.v[q];
    if (!std::isfinite(x.x + x.y + x.z + v.x + v.y + v.z)) {
      os << "particle " << p.id[q]
         << " has a non-finite position or velocity. Likely cause: a time "
         << "step too large for the stiffness.";
      throw RunError(os.str());
    }
  }
  for (size_t q = 0; q < p.size(); ++q) {
    const Vec3 x = p.x[q], v = p.v[q];
    if (norm(v) > model.max_speed) {
      os << "particle " << p.id[q] << " reached " << norm(v) << " m/s (guards.max_speed "
         << model.max_speed << " m/s): kinetic energy grew without a source. Likely cause: a "
         << "time step too large for the stiffness, or particles placed overlapping.";
      throw RunError(os.str());
    }
    if (model.has_domain && !model.remove_outside_domain &&
        (x.x < model.domain_min.x || x.y < model.domain_min.y || x.z < model.domain_min.z ||
         x.x > model.domain_max.x || x.y > model.domain_max.y || x.z > model.domain_max.z)) {
      os << "particle " << p.id[q] << " left the domain at (" << x.x << ", " << x.y << ", " << x.z
         << ") m with velocity (" << v.x << ", " << v.y << ", " << v.z
         << ") m/s. Likely cause: a missing or leaky wall, or an unstable contact.";
      throw RunError(os.str());
    }
  }
  throw RunError(os.str() + "state check failed");
}

}  // namespace

namespace {
// The energies of some particles and of their contacts (defined with energies below).
template <class Of>
Energies energies_of(const Model& model, const State& state, Of&& of);

// Sum the per-block and per-particle powers of the last force pass in a fixed order (so the
// ledger does not depend on the thread count) and, when accumulate, advance the ledger over the
// step by the trapezoid rule (the released spring energy is already per step).
void account_energy(const Model& model, State& state, const Workspace& ws, bool accumulate) {
  if (!model.track_energy) return;
  // the force pass's blocks, in order (so the sums do not depend on the thread count)
  double power = 0.0, power_ext = 0.0, released = 0.0;
  for (const EnergyTerms& b : ws.energy_blocks) {
    power += b.power;
    power_ext += b.power_ext;
    released += b.released;
  }
  for (double q : ws.power_body) power_ext += q;
  EnergyLedger& e = state.energy;
  if (accumulate) {
    e.dissipated += 0.5 * model.dt * (e.power + power) + released;
    e.external_work += 0.5 * model.dt * (e.power_ext + power_ext);
  }
  e.power = power;
  e.power_ext = power_ext;
}

Worst prepare(const Model& model, State& state, Workspace& ws) {
  if (model.periodic.any)
    for (Vec3& x : state.particles.x) x += wrap_shift(model.periodic, x);
  state.wall_offset.resize(model.walls.size(), 0.0);
  state.wall_offset_rate.resize(model.walls.size(), 0.0);
  ws.v_eval = state.particles.v;
  ws.w_eval = state.particles.w;
  ws.has_list = false;
  update_wall_frames(model, state, ws);
  rebuild_neighbors(model, state, ws);
  const Worst w = compute_forces(model, state, ws, false);
  account_energy(model, state, ws, false);
  return w;
}
}  // namespace

Vec3 body_acceleration(const Model& model, double t, Vec3 x, Vec3 v) {
  Vec3 a = lab_gravity(model, t);
  if (model.has_frame) a += frame_acceleration(model, t, x, v);
  return a;
}

void initialize(const Model& model, State& state, Workspace& ws) {
  const Worst w = prepare(model, state, ws);
  if (w.ratio > model.max_overlap_fraction) fail_overlap(model, state, w);
  state.energy.balance0 = energies(model, state).total();
}

void reevaluate(const Model& model, State& state, Workspace& ws) {
  const Worst w = prepare(model, state, ws);
  if (w.ratio > model.max_overlap_fraction) fail_overlap(model, state, w);
}

OverlapReport start_overlap(const Model& model, State& state, Workspace& ws) {
  return report(state, prepare(model, state, ws));
}

void step(const Model& model, State& state, Workspace& ws) {
  Particles& p = state.particles;
  const int n = static_cast<int>(p.size());
  const double dt = model.dt;
  const double h = 0.5 * dt;
  ws.v_eval.resize(n);
  ws.w_eval.resize(n);
  const bool check_domain = model.has_domain;
  const Vec3 lo = model.domain_min, hi = model.domain_max;
  // periodic axes: a particle that left through a face re-enters through the opposite one;
  // where gravity has a component along the axis the jump of its potential energy is booked
  const PeriodicBox& box = model.periodic;
  const bool book_wraps =
      box.any && model.track_energy &&
      ((box.axis[0] && model.gravity.x != 0.0) || (box.axis[1] && model.gravity.y != 0.0) ||
       (box.axis[2] && model.gravity.z != 0.0));
  if (book_wraps) {
    ws.wrapped.resize(n, 0);
    ws.wrap_shift.resize(n);
  }
  int n_bad = 0, n_out = 0, n_wrapped = 0;
#pragma omp parallel for reduction(+ : n_bad, n_out, n_wrapped) schedule(static) \
    if (n > kMinParallel)
  for (int q = 0; q < n; ++q) {
    // the half-step changes of velocity, as the closing kick writes them (two divisions, not six)
    const Vec3 dv = (h / p.mass[q]) * p.f[q];
    const Vec3 dw = (h / p.inertia[q]) * p.torque[q];
    p.v[q] += dv;
    p.w[q] += dw;
    p.x[q] += dt * p.v[q];
    ws.v_eval[q] = p.v[q] + dv;
    ws.w_eval[q] = p.w[q] + dw;
    if (box.any) {
      const Vec3 sh = wrap_shift(box, p.x[q]);
      if (sh.x != 0.0 || sh.y != 0.0 || sh.z != 0.0) {
        p.x[q] += sh;
        ++n_wrapped;
        if (book_wraps) {
          ws.wrapped[q] = 1;
          ws.wrap_shift[q] = sh;
        }
      }
    }
    const Vec3 x = p.x[q];
    if (!std::isfinite(x.x + x.y + x.z)) ++n_bad;
    if (check_domain &&
        (x.x < lo.x || x.y < lo.y || x.z < lo.z || x.x > hi.x || x.y > hi.y || x.z > hi.z))
      ++n_out;
  }
  state.time += dt;
  ++state.step;
  if (n_bad > 0 || (n_out > 0 && !model.remove_outside_domain)) fail_state(model, state);
  if (book_wraps && n_wrapped > 0) {
    // in particle order, so the ledger does not depend on the thread count
    double work = 0.0;
    for (int q = 0; q < n; ++q) {
      if (!ws.wrapped[q]) continue;
      work -= p.mass[q] * dot(model.gravity, ws.wrap_shift[q]);
      ws.wrapped[q] = 0;
    }
    state.energy.external_work += work;
  }
  if (n_out > 0) {
    // a sink: particles that left the domain are gone; the neighbour list stays valid
    std::vector<char> keep(n);
    for (int q = 0; q < n; ++q) {
      const Vec3 x = p.x[q];
      keep[q] = !(x.x < lo.x || x.y < lo.y || x.z < lo.z || x.x > hi.x || x.y > hi.y || x.z > hi.z);
    }
    // the energy they and their contacts hold leaves with them: booked as external work, as the
    // ledger last counted it, at the start of the step: v(n) = v(n+1/2) - dt/2 f(n)/m (f is still
    // that force) and x(n) = x(n+1) - dt v(n+1/2) (a wrap is booked above); the contacts'
    // overlaps are still those of the last force pass. The energy at v(n+1/2) and x(n+1) would
    // differ by about -dt/2 f(n).v(n) a particle, a first-order error in the balance
    // (tests/physics/energy_ledger_test.cpp: a free fall through the sink closes to rounding).
    if (model.track_energy) {
      double leaving = energies_of(model, state, [&](size_t q) { return keep[q] == 0; }).total();
      for (int q = 0; q < n; ++q) {
        if (keep[q]) continue;
        const Vec3 v0 = p.v[q] - (h / p.mass[q]) * p.f[q];
        const Vec3 w0 = p.w[q] - (h / p.inertia[q]) * p.torque[q];
        leaving -= 0.5 * p.mass[q] * (norm2(p.v[q]) - norm2(v0)) +
                   0.5 * p.inertia[q] * (norm2(p.w[q]) - norm2(w0)) -
                   p.mass[q] * dot(model.gravity, dt * p.v[q]);
      }
      state.energy.external_work -= leaving;
    }
    remove_keeping_list(state, ws, keep);
    // the predicted velocities follow the compacted arrays (f is still the last step's force)
    const size_t m = p.size();
    ws.v_eval.resize(m);
    ws.w_eval.resize(m);
    for (size_t q = 0; q < m; ++q) {
      ws.v_eval[q] = p.v[q] + (h / p.mass[q]) * p.f[q];
      ws.w_eval[q] = p.w[q] + (h / p.inertia[q]) * p.torque[q];
    }
  }
  update_wall_frames(model, state, ws);
  if (needs_rebuild(model, state, ws)) rebuild_neighbors(model, state, ws);
  // the forces and the closing half-kick (neither the checks below nor the servos read the
  // velocities)
  const Worst worst = compute_forces(model, state, ws, true, h);
  if (worst.ratio > model.max_overlap_fraction) fail_overlap(model, state, worst);
  account_energy(model, state, ws, true);
  state.n_mesh_truncated += worst.n_truncated;
  update_servos(model, state, ws);
  if (worst.n_nan > 0 || worst.v2_max > model.max_speed * model.max_speed) fail_state(model, state);
}

std::vector<WallLoad> wall_loads(const Model& model, const State& state, const Workspace& ws) {
  std::vector<WallLoad> loads(model.walls.size());
  const Contacts& cs = state.contacts;
  const Particles& p = state.particles;
  for (size_t k = 0; k < cs.size() && k < ws.slot.size(); ++k) {
    if (cs.j[k] >= 0) continue;
    const int w = -(cs.j[k] + 1);
    const Vec3 arm = p.x[cs.i[k]] - ws.walls_now[w].point;
    // the reaction of the particle's contact force and torque (torque_i is about its centre)
    const Vec3 f = ws.kept_force[ws.slot[k]];
    loads[w].force -= f;
    loads[w].torque -= cross(arm, f) + ws.kept_torque[ws.slot[k]];
  }
  return loads;
}

namespace {
// The energies of the particles q with of(q) and of the contacts with of(i) or of(j) for a
// particle partner (what leaves with those particles).
template <class Of>
Energies energies_of(const Model& model, const State& state, Of&& of) {
  Energies e;
  const Particles& p = state.particles;
  for (size_t q = 0; q < p.size(); ++q) {
    if (!of(q)) continue;
    e.kinetic += 0.5 * p.mass[q] * norm2(p.v[q]) + 0.5 * p.inertia[q] * norm2(p.w[q]);
    e.potential -= p.mass[q] * dot(model.gravity, p.x[q]);
  }
  const Contacts& cs = state.contacts;
  const Vec3 g_lab = lab_gravity(model, state.time);
  for (size_t k = 0; k < cs.size(); ++k) {
    const int i = cs.i[k], j = cs.j[k];
    if (!of(static_cast<size_t>(i)) && !(j >= 0 && of(static_cast<size_t>(j)))) continue;
    const int mj = j >= 0 ? p.material[j] : model.walls[-(j + 1)].material;
    const contact::PairParams& pp = model.pair(p.material[i], mj);
    // an inactive contact (no overlap, no adhesion force) stores nothing; its delta may be stale
    // (a candidate out of reach is not evaluated, and a new one starts at 0)
    if (!cs.is_active[k]) continue;
    double R = j >= 0 ? p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]) : p.radius[i];
    Vec3 n;
    if (j >= 0) {
      const Vec3 d = min_image(model.periodic, p.x[i] - p.x[j]);
      n = norm(d) > 0.0 ? d / norm(d) : Vec3{0, 0, 1};
    } else if (model.walls[-(j + 1)].is_frustum) {  // the curvature-aware R* of the law
      const Wall& fw = model.walls[-(j + 1)];
      const WallFrame wf =
          wall_frame(fw, state.time, state.wall_offset.empty() ? 0.0 : state.wall_offset[-(j + 1)]);
      const geometry::FrustumClosest q =
          geometry::frustum_closest(p.x[i], wf.point, wf.normal, fw.r0, fw.z0, fw.r1, fw.z1);
      R = wall_R_star(p.radius[i], q.kappa);
      n = q.n;
    } else if (cs.mesh_set[k] < 0) {
      n = wall_frame(model.walls[-(j + 1)], state.time,
                     state.wall_offset.empty() ? 0.0 : state.wall_offset[-(j + 1)])
              .normal;
    }
    // adhesion potential of one contact with overlap delta and this normal (contact/laws.hpp:
    // the law's potential)
    const auto adhesion = [&](double delta, Vec3 normal, const contact::ContactHistory& h) {
      if (pp.adhesion == contact::AdhesionModel::none) return 0.0;
      const double m_min = j >= 0 ? std::min(p.mass[i], p.mass[j]) : p.mass[i];
      const double g = pp.g_adh_local ? motion::artificial_gravity_magnitude(
                                            model.frame, state.time,
                                            p.x[i] - (p.radius[i] - 0.5 * delta) * normal, g_lab)
                                      : pp.g_adh;
      return contact::adhesion_potential(pp.adhesion, pp,
                                         {delta, pp.delta_adh, g, m_min, R, pp.E_star}, h);
    };
    const double E_star = pp.E_star;
    if (cs.mesh_set[k] >= 0) {  // each distinct contact with the mesh
      const MeshSlots& m = state.mesh_slots[cs.mesh_set[k]];
      for (int q = 0; q < m.n; ++q) {
        e.elastic += contact::hertz_energy(E_star, R, m.delta[q]);
        e.spring += m.history[q].e_spring;
        e.adhesion += adhesion(m.delta[q], m.normal[q], m.history[q]);
      }
      continue;
    }
    e.elastic += contact::hertz_energy(E_star, R, cs.delta[k]);
    e.spring += cs.history[k].e_spring;
    e.adhesion += adhesion(cs.delta[k], n, cs.history[k]);
  }
  return e;
}
}  // namespace

Energies energies(const Model& model, const State& state) {
  return energies_of(model, state, [](size_t) { return true; });
}

double energy_balance(const Model& model, const State& state) {
  const EnergyLedger& l = state.energy;
  return energies(model, state).total() + l.dissipated - l.external_work - l.balance0;
}

}  // namespace sg
