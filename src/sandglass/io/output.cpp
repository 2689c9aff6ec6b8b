#include "sandglass/io/output.hpp"

#include <fmt/format.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <utility>
#include <vector>

#include "sandglass/core/constants.hpp"
#include "sandglass/core/error.hpp"
#include "sandglass/io/json.hpp"
#include "sandglass/neighbor/neighbor_list.hpp"

namespace sg {
namespace fs = std::filesystem;

namespace {

std::FILE* open_csv(const std::string& path, const char* header, const uint64_t* resume_bytes) {
  if (resume_bytes) {
    std::error_code ec;
    if (!fs::exists(path)) throw RunError("cannot resume: " + path + " is missing");
    fs::resize_file(path, *resume_bytes, ec);
    if (ec) throw RunError("cannot resume: " + path + ": " + ec.message());
    std::FILE* f = std::fopen(path.c_str(), "ab");
    if (!f) throw RunError("cannot append to " + path);
    return f;
  }
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw RunError("cannot write " + path);
  std::fputs(header, f);
  return f;
}

// The particles' indices in increasing id: the order of the output files (the engine keeps its
// own order in memory, neighbor/neighbor_list.hpp).
std::vector<int> by_id(const Particles& p) {
  std::vector<int> order(p.size());
  for (size_t q = 0; q < order.size(); ++q) order[q] = static_cast<int>(q);
  if (!std::is_sorted(p.id.begin(), p.id.end()))
    std::sort(order.begin(), order.end(), [&](int a, int b) { return p.id[a] < p.id[b]; });
  return order;
}

}  // namespace

OutputWriter::OutputWriter(std::string directory, const OutputDef& def,
                           const OutputPosition* resume)
    : dir_(std::move(directory)), def_(def) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw RunError("cannot create output directory " + dir_ + ": " + ec.message());
  if (def_.particles_csv)
    particles_ =
        open_csv(dir_ + "/particles.csv.part", "time,id,x,y,z,vx,vy,vz,wx,wy,wz,radius,material\n",
                 resume ? &resume->particles_csv_bytes : nullptr);
  if (def_.contacts_csv)
    contacts_ =
        open_csv(dir_ + "/contacts.csv.part", "time,i,j,overlap,normal_force,tangential_force\n",
                 resume ? &resume->contacts_csv_bytes : nullptr);
  if (def_.walls_csv)
    walls_ = open_csv(dir_ + "/walls.csv.part", "time,wall,fx,fy,fz,tx,ty,tz,x,y,z\n",
                      resume ? &resume->walls_csv_bytes : nullptr);
  if (def_.energy_csv)
    energy_ = open_csv(dir_ + "/energy.csv.part",
                       "time,kinetic,gravitational,elastic,dissipated,external_work,balance\n",
                       resume ? &resume->energy_csv_bytes : nullptr);
  if (def_.probes_csv)
    probes_ = open_csv(dir_ + "/probes.csv.part", "time,probe,value\n",
                       resume ? &resume->probes_csv_bytes : nullptr);
  if (def_.vtk) fs::create_directories(dir_ + "/vtk", ec);
  if (resume) {
    n_records_ = resume->n_records;
    vtu_files_ = resume->vtu_files;
    wall_files_ = resume->wall_files;
  }
}

OutputWriter::~OutputWriter() {
  if (particles_) std::fclose(particles_);
  if (contacts_) std::fclose(contacts_);
  if (walls_) std::fclose(walls_);
  if (energy_) std::fclose(energy_);
  if (probes_) std::fclose(probes_);
}

OutputPosition OutputWriter::position() const {
  OutputPosition pos;
  pos.n_records = n_records_;
  if (particles_) pos.particles_csv_bytes = static_cast<uint64_t>(std::ftell(particles_));
  if (contacts_) pos.contacts_csv_bytes = static_cast<uint64_t>(std::ftell(contacts_));
  if (walls_) pos.walls_csv_bytes = static_cast<uint64_t>(std::ftell(walls_));
  if (energy_) pos.energy_csv_bytes = static_cast<uint64_t>(std::ftell(energy_));
  if (probes_) pos.probes_csv_bytes = static_cast<uint64_t>(std::ftell(probes_));
  pos.vtu_files = vtu_files_;
  pos.wall_files = wall_files_;
  return pos;
}

void OutputWriter::finish() {
  for (auto [file, name] : {std::pair{&particles_, "particles.csv"},
                            {&contacts_, "contacts.csv"},
                            {&walls_, "walls.csv"},
                            {&energy_, "energy.csv"},
                            {&probes_, "probes.csv"}}) {
    if (!*file) continue;
    std::fflush(*file);
    ::fsync(fileno(*file));
    std::fclose(*file);
    *file = nullptr;
    fs::rename(dir_ + "/" + name + ".part", dir_ + "/" + name);
  }
}

void OutputWriter::record(const Model& model, const State& state,
                          const std::vector<WallLoad>& loads) {
  const Particles& p = state.particles;
  const double t = state.time;
  if (particles_) {
    fmt::memory_buffer b;
    for (const int q : by_id(p)) {
      const Vec3 x = p.x[q], v = p.v[q], w = p.w[q];
      fmt::format_to(std::back_inserter(b),
                     "{:.14g},{},{:.14g},{:.14g},{:.14g},{:.14g},{:.14g},{:.14g},{:.14g},{:.14g},"
                     "{:.14g},{:.14g},{}\n",
                     t, p.id[q], x.x, x.y, x.z, v.x, v.y, v.z, w.x, w.y, w.z, p.radius[q],
                     p.material[q]);
    }
    std::fwrite(b.data(), 1, b.size(), particles_);
    std::fflush(particles_);
  }
  if (contacts_) {
    const Contacts& c = state.contacts;
    // the active entries by stable particle ids, the smaller first (a wall stays -(wall + 1)),
    // in (i, j) order: the list's own order follows the particles' order in memory
    struct Row {
      int64_t i, j;
      size_t k;
    };
    std::vector<Row> rows;
    for (size_t k = 0; k < c.size(); ++k) {
      if (!c.is_active[k]) continue;
      int64_t i = p.id[c.i[k]], j = c.j[k] >= 0 ? p.id[c.j[k]] : c.j[k];
      if (j >= 0 && j < i) std::swap(i, j);
      rows.push_back({i, j, k});
    }
    std::sort(rows.begin(), rows.end(),
              [](const Row& a, const Row& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
    fmt::memory_buffer b;
    for (const auto& [i, j, k] : rows) {
      if (c.mesh_set[k] >= 0) {  // one row per distinct contact with the mesh
        const MeshSlots& m = state.mesh_slots[c.mesh_set[k]];
        for (int q = 0; q < m.n; ++q)
          if (m.delta[q] > 0.0 || m.F_normal[q] != 0.0)
            fmt::format_to(std::back_inserter(b), "{:.14g},{},{},{:.14g},{:.14g},{:.14g}\n", t, i,
                           j, m.delta[q], m.F_normal[q], m.F_t[q]);
        continue;
      }
      fmt::format_to(std::back_inserter(b), "{:.14g},{},{},{:.14g},{:.14g},{:.14g}\n", t, i, j,
                     c.delta[k], c.F_normal[k], c.F_t[k]);
    }
    std::fwrite(b.data(), 1, b.size(), contacts_);
    std::fflush(contacts_);
  }
  if (walls_) {
    fmt::memory_buffer b;
    for (size_t w = 0; w < loads.size(); ++w) {
      const Vec3 f = loads[w].force, tq = loads[w].torque;
      const Vec3 o =
          wall_frame(model.walls[w], t, state.wall_offset.size() > w ? state.wall_offset[w] : 0.0)
              .point;
      fmt::format_to(std::back_inserter(b),
                     "{:.14g},{},{:.14g},{:.14g},{:.14g},{:.14g},{:.14g},{:.14g},{:.14g},{:.14g},"
                     "{:.14g}\n",
                     t, w, f.x, f.y, f.z, tq.x, tq.y, tq.z, o.x, o.y, o.z);
    }
    std::fwrite(b.data(), 1, b.size(), walls_);
    std::fflush(walls_);
  }
  if (energy_) {
    const Energies e = energies(model, state);
    const EnergyLedger& l = state.energy;
    const std::string row =
        fmt::format("{:.14g},{:.14g},{:.14g},{:.14g},{:.14g},{:.14g},{:.14g}\n", t, e.kinetic,
                    e.potential, e.stored(), l.dissipated, l.external_work,
                    e.total() + l.dissipated - l.external_work - l.balance0);
    std::fputs(row.c_str(), energy_);
    std::fflush(energy_);
  }
  if (def_.vtk) {
    write_vtu(model, state);
    const bool moving = std::any_of(model.walls.begin(), model.walls.end(),
                                    [](const Wall& w) { return w.is_moving(); });
    if (moving || vtu_files_.size() == 1) write_walls(model, state, moving);
  }
  ++n_records_;
}

void OutputWriter::record_probes(double time, const std::vector<probe::Row>& rows) {
  if (!probes_) return;
  fmt::memory_buffer b;
  for (const probe::Row& r : rows)
    fmt::format_to(std::back_inserter(b), "{:.14g},{},{:.14g}\n", time, r.name,
                   r.value == 0.0 ? 0.0 : r.value);  // no "-0"
  std::fwrite(b.data(), 1, b.size(), probes_);
  std::fflush(probes_);
}

void OutputWriter::write_vtu(const Model& model, const State& state) {
  (void)model;
  const Particles& p = state.particles;
  const size_t n = p.size();
  const std::vector<int> order = by_id(p);  // point k is particle order[k]
  fmt::memory_buffer b;
  auto out = std::back_inserter(b);
  fmt::format_to(out,
                 "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
                 "byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"{}\" "
                 "NumberOfCells=\"{}\">\n<Points>\n<DataArray type=\"Float64\" "
                 "NumberOfComponents=\"3\" format=\"ascii\">\n",
                 n, n);
  for (const int q : order)
    fmt::format_to(out, "{:.10g} {:.10g} {:.10g}\n", p.x[q].x, p.x[q].y, p.x[q].z);
  fmt::format_to(out,
                 "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" "
                 "Name=\"connectivity\" format=\"ascii\">\n");
  for (size_t q = 0; q < n; ++q) fmt::format_to(out, "{}\n", q);
  fmt::format_to(out,
                 "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
  for (size_t q = 0; q < n; ++q) fmt::format_to(out, "{}\n", q + 1);
  fmt::format_to(out, "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
  for (size_t q = 0; q < n; ++q) fmt::format_to(out, "1\n");
  fmt::format_to(out,
                 "</DataArray>\n</Cells>\n<PointData Scalars=\"radius\" Vectors=\"velocity\">\n");
  auto scalar = [&](const char* name, const char* type, auto get) {
    fmt::format_to(out, "<DataArray type=\"{}\" Name=\"{}\" format=\"ascii\">\n", type, name);
    for (const int q : order) fmt::format_to(out, "{:.10g}\n", get(static_cast<size_t>(q)));
    fmt::format_to(out, "</DataArray>\n");
  };
  auto vector = [&](const char* name, const std::vector<Vec3>& v) {
    fmt::format_to(out,
                   "<DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"3\" "
                   "format=\"ascii\">\n",
                   name);
    for (const int q : order)
      fmt::format_to(out, "{:.10g} {:.10g} {:.10g}\n", v[q].x, v[q].y, v[q].z);
    fmt::format_to(out, "</DataArray>\n");
  };
  scalar("id", "Int64", [&](size_t q) { return static_cast<double>(p.id[q]); });
  scalar("radius", "Float64", [&](size_t q) { return p.radius[q]; });
  scalar("material", "Int32", [&](size_t q) { return static_cast<double>(p.material[q]); });
  scalar("speed", "Float64", [&](size_t q) { return norm(p.v[q]); });
  vector("velocity", p.v);
  vector("angular_velocity", p.w);
  vector("force", p.f);
  fmt::format_to(out, "</PointData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
  const std::string name = fmt::format("vtk/particles_{:06d}.vtu", n_records_);
  write_file_atomic(dir_ + "/" + name, std::string(b.data(), b.size()));
  vtu_files_.emplace_back(state.time, name);
  write_pvd(dir_ + "/particles.pvd", vtu_files_);
}

void OutputWriter::write_pvd(const std::string& path,
                             const std::vector<std::pair<double, std::string>>& files) {
  std::string s =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const auto& [t, name] : files)
    s += fmt::format("<DataSet timestep=\"{:.14g}\" part=\"0\" file=\"{}\"/>\n", t, name);
  s += "</Collection>\n</VTKFile>\n";
  write_file_atomic(path, s);
}

// Each plane as a square patch around the particles' extent, for viewing: walls.vtp once, or a
// vtk/walls_NNNNNN.vtp per record with a walls.pvd series when walls move.
WallPolygons wall_polygons(const Model& model, const State& state) {
  WallPolygons out;
  std::vector<Vec3>& points = out.points;
  std::vector<size_t>& offsets = out.offsets;
  std::vector<size_t>& owner = out.owner;
  const Particles& p = state.particles;
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (size_t q = 0; q < p.size(); ++q) {
    lo = {std::min(lo.x, p.x[q].x), std::min(lo.y, p.x[q].y), std::min(lo.z, p.x[q].z)};
    hi = {std::max(hi.x, p.x[q].x), std::max(hi.y, p.x[q].y), std::max(hi.z, p.x[q].z)};
  }
  if (model.has_domain) {
    lo = model.domain_min;
    hi = model.domain_max;
  }
  const double half = p.size() ? 0.6 * norm(hi - lo) + 1e-3 : 1.0;
  const Vec3 centre = p.size() ? 0.5 * (lo + hi) : Vec3{};
  for (size_t w = 0; w < model.walls.size(); ++w) {
    const Wall& wall = model.walls[w];
    const double s = w < state.wall_offset.size() ? state.wall_offset[w] : 0.0;
    const WallFrame f = wall_frame(wall, state.time, s);
    if (wall.is_frustum) {  // drawn as a band of 96 quads
      const Vec3 ax = f.normal;
      const Vec3 ref = std::fabs(ax.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
      const Vec3 u = cross(ax, ref) / norm(cross(ax, ref));
      const Vec3 v = cross(ax, u);
      constexpr int kSeg = 96;
      auto at = [&](int k, double r, double z) {
        const double phi = 2.0 * kPi * k / kSeg;
        return f.point + z * ax + r * (std::cos(phi) * u + std::sin(phi) * v);
      };
      for (int k = 0; k < kSeg; ++k) {
        for (const Vec3 q : {at(k, wall.r0, wall.z0), at(k + 1, wall.r0, wall.z0),
                             at(k + 1, wall.r1, wall.z1), at(k, wall.r1, wall.z1)})
          points.push_back(q);
        offsets.push_back(points.size());
        owner.push_back(w);
      }
      continue;
    }
    if (wall.mesh >= 0) {
      const geometry::TriangleMesh& m = model.meshes[wall.mesh];
      for (const auto& tri : m.triangles) {
        for (int k = 0; k < 3; ++k)
          points.push_back(motion::apply(f.pose, m.vertices[tri[k]]) + s * f.normal);
        offsets.push_back(points.size());
        owner.push_back(w);
      }
      continue;
    }
    // a plane as a square patch around the particles
    const Vec3 n = f.normal;
    const Vec3 c = centre - dot(centre - f.point, n) * n;  // the centre projected on the plane
    const Vec3 ref = std::fabs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    const Vec3 u = cross(n, ref) / norm(cross(n, ref));
    const Vec3 v = cross(n, u);
    for (const Vec3 corner : {c - half * u - half * v, c + half * u - half * v,
                              c + half * u + half * v, c - half * u + half * v})
      points.push_back(corner);
    offsets.push_back(points.size());
    owner.push_back(w);
  }
  return out;
}

void OutputWriter::write_walls(const Model& model, const State& state, bool series) {
  const WallPolygons poly = wall_polygons(model, state);
  const std::vector<Vec3>& points = poly.points;
  const std::vector<size_t>& offsets = poly.offsets;
  const std::vector<size_t>& owner = poly.owner;
  fmt::memory_buffer b;
  auto out = std::back_inserter(b);
  fmt::format_to(
      out,
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\">\n<PolyData>\n"
      "<Piece NumberOfPoints=\"{}\" NumberOfPolys=\"{}\">\n<Points>\n<DataArray "
      "type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n",
      points.size(), offsets.size());
  for (const Vec3& q : points) fmt::format_to(out, "{:.10g} {:.10g} {:.10g}\n", q.x, q.y, q.z);
  fmt::format_to(out,
                 "</DataArray>\n</Points>\n<Polys>\n<DataArray type=\"Int64\" "
                 "Name=\"connectivity\" format=\"ascii\">\n");
  for (size_t q = 0; q < points.size(); ++q) fmt::format_to(out, "{}\n", q);
  fmt::format_to(out,
                 "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
  for (size_t o : offsets) fmt::format_to(out, "{}\n", o);
  fmt::format_to(out,
                 "</DataArray>\n</Polys>\n<CellData>\n<DataArray type=\"Int32\" Name=\"wall\" "
                 "format=\"ascii\">\n");
  for (size_t w : owner) fmt::format_to(out, "{}\n", w);
  fmt::format_to(out, "</DataArray>\n</CellData>\n</Piece>\n</PolyData>\n</VTKFile>\n");
  if (!series) {
    write_file_atomic(dir_ + "/walls.vtp", std::string(b.data(), b.size()));
    return;
  }
  const std::string name = fmt::format("vtk/walls_{:06d}.vtp", wall_files_.size());
  write_file_atomic(dir_ + "/" + name, std::string(b.data(), b.size()));
  wall_files_.emplace_back(state.time, name);
  write_pvd(dir_ + "/walls.pvd", wall_files_);
}

void OutputWriter::write_summary(const RunSummary& s) const {
  sg::write_summary(dir_, s);
}

void write_summary(const std::string& dir, const RunSummary& s) {
  auto esc = [](const std::string& in) {  // io/json.hpp's quoting, without the quotes
    const std::string q = json_string(in);
    return q.substr(1, q.size() - 2);
  };
  auto num = [](double x) { return std::isfinite(x) ? fmt::format("{:.14g}", x) : "null"; };
  std::string json = fmt::format(
      "{{\n  \"status\": \"{}\",\n  \"message\": \"{}\",\n  \"n_particles\": {},\n"
      "  \"steps\": {},\n  \"time_step\": {:.14g},\n  \"impact_speed\": {},\n"
      "  \"steps_per_contact\": {},\n  \"simulated_time\": {:.14g},\n"
      "  \"wall_seconds\": {:.6g},\n  \"particle_steps_per_second\": {:.6g},\n"
      "  \"threads\": {},\n  \"simd\": {},\n  \"neighbor_rebuilds\": {},\n  \"records\": {},\n"
      "  \"kinetic_energy\": {},\n  \"max_overlap_fraction\": {:.6g},\n"
      "  \"active_contacts\": {},\n  \"removed\": {},\n  \"warnings\": [{}]",
      s.status, esc(s.message), s.n_particles, s.steps, s.time_step,
      s.impact_speed > 0.0 ? fmt::format("{:.6g}", s.impact_speed) : std::string("null"),
      s.steps_per_contact > 0.0 ? fmt::format("{:.6g}", s.steps_per_contact) : std::string("null"),
      s.simulated_time, s.wall_seconds, s.particle_steps_per_second, s.threads,
      s.simd.empty() ? std::string("null") : fmt::format("\"{}\"", esc(s.simd)), s.n_rebuilds,
      s.n_records, num(s.kinetic_energy), s.max_overlap_fraction, s.n_active_contacts, s.n_removed,
      [&] {
        std::string w;
        for (const std::string& x : s.warnings) w += (w.empty() ? "\"" : ", \"") + esc(x) + "\"";
        return w;
      }());
  if (!s.phases.empty()) {
    json += ",\n  \"phases\": [";
    std::string csv = "phase,name,start_s,end_s,end_reason\n";
    for (size_t k = 0; k < s.phases.size(); ++k) {
      const PhaseRecord& p = s.phases[k];
      json += fmt::format(
          "{}\n    {{\"name\": \"{}\", \"start_s\": {:.14g}, \"end_s\": {}, \"end_reason\": "
          "\"{}\"}}",
          k ? "," : "", esc(p.name), p.start_s, p.ended ? num(p.end_s) : "null", p.end_reason);
      csv += fmt::format("{},{},{:.14g},{},{}\n", k, p.name, p.start_s,
                         p.ended ? fmt::format("{:.14g}", p.end_s) : "", p.end_reason);
    }
    json += "\n  ]";
    write_file_atomic(dir + "/phases.csv", csv);
  }
  for (const auto& [key, value] : s.results)
    json += fmt::format(",\n  \"{}\": {}", esc(key), num(value));
  for (const auto& [key, text] : s.result_texts)
    json += fmt::format(",\n  \"{}\": \"{}\"", esc(key), esc(text));
  for (const auto& [name, rows] : s.tables) {
    json += fmt::format(",\n  \"{}\": [", esc(name));
    for (size_t r = 0; r < rows.size(); ++r) {
      json += r ? ",\n    {" : "\n    {";
      for (size_t f = 0; f < rows[r].size(); ++f)
        json +=
            fmt::format("{}\"{}\": {}", f ? ", " : "", esc(rows[r][f].first), rows[r][f].second);
      json += "}";
    }
    json += rows.empty() ? "]" : "\n  ]";
  }
  json += "\n}\n";
  write_file_atomic(dir + "/summary.json", json);
}

RunSummary read_summary(const std::string& dir) {
  const std::string path = dir + "/summary.json";
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);  // JSON is YAML
  } catch (const YAML::Exception& e) {
    throw RunError(path + ": cannot read the run's summary (" + e.what() + ")");
  }
  if (!root.IsMap() || !root["status"] || !root["steps"])
    throw RunError(path + ": not a run's summary.json (no status and steps)");
  auto num = [&](const char* k) {
    const YAML::Node n = root[k];
    if (!n || n.IsNull() || n.Scalar() == "null") return std::numeric_limits<double>::quiet_NaN();
    return n.as<double>();
  };
  RunSummary s;
  s.status = root["status"].as<std::string>();
  s.message = root["message"] ? root["message"].as<std::string>() : "";
  s.n_particles = static_cast<size_t>(num("n_particles"));
  s.steps = static_cast<int64_t>(num("steps"));
  s.time_step = num("time_step");
  s.impact_speed = std::isfinite(num("impact_speed")) ? num("impact_speed") : 0.0;
  s.steps_per_contact = std::isfinite(num("steps_per_contact")) ? num("steps_per_contact") : 0.0;
  s.simulated_time = num("simulated_time");
  s.wall_seconds = num("wall_seconds");
  s.particle_steps_per_second = num("particle_steps_per_second");
  s.threads = static_cast<int>(num("threads"));
  if (root["simd"] && !root["simd"].IsNull() && root["simd"].Scalar() != "null")
    s.simd = root["simd"].as<std::string>();
  s.n_rebuilds = static_cast<int64_t>(num("neighbor_rebuilds"));
  s.n_records = static_cast<size_t>(num("records"));
  s.kinetic_energy = num("kinetic_energy");
  s.max_overlap_fraction = num("max_overlap_fraction");
  s.n_active_contacts = static_cast<size_t>(num("active_contacts"));
  s.n_removed = static_cast<int64_t>(num("removed"));
  for (const YAML::Node& w : root["warnings"]) s.warnings.push_back(w.as<std::string>());
  for (const YAML::Node& p : root["phases"]) {
    PhaseRecord r;
    r.name = p["name"].as<std::string>();
    r.start_s = p["start_s"].as<double>();
    r.ended = p["end_s"] && !p["end_s"].IsNull() && p["end_s"].Scalar() != "null";
    r.end_s = r.ended ? p["end_s"].as<double>() : 0.0;
    r.end_reason = p["end_reason"].as<std::string>();
    s.phases.push_back(r);
  }
  // the results: every other top-level key, in file order
  // clang-format off
  static const std::set<std::string> fields = {
      "status", "message", "n_particles", "steps", "time_step", "impact_speed",
      "steps_per_contact", "simulated_time", "wall_seconds", "particle_steps_per_second",
      "threads", "simd", "neighbor_rebuilds", "records", "kinetic_energy",
      "max_overlap_fraction", "active_contacts", "removed", "warnings", "phases"};
  // clang-format on
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>();
    if (fields.count(k)) continue;
    if (kv.second.IsNull() || (kv.second.IsScalar() && kv.second.Tag() != "!" &&
                               kv.second.Scalar() == "null")) {  // a number written as null
      s.results.emplace_back(k, std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    if (kv.second.IsSequence()) {  // a table: rows of fields
      std::vector<RunSummary::JsonFields> rows;
      for (const YAML::Node& row : kv.second) {
        if (!row.IsMap()) break;
        RunSummary::JsonFields f;
        for (const auto& cell : row) {
          const YAML::Node& v = cell.second;
          const bool text = v.IsScalar() && v.Tag() == "!";
          f.emplace_back(cell.first.as<std::string>(), !v.IsScalar() ? "null"
                                                       : text        ? json_string(v.Scalar())
                                                                     : v.Scalar());
        }
        rows.push_back(std::move(f));
      }
      if (rows.size() == kv.second.size()) s.tables.emplace_back(k, std::move(rows));
      continue;
    }
    if (!kv.second.IsScalar()) continue;
    if (kv.second.Tag() == "!") {  // a quoted scalar: a text
      s.result_texts.emplace_back(k, kv.second.Scalar());
      continue;
    }
    try {
      s.results.emplace_back(k, kv.second.as<double>());
    } catch (const YAML::Exception&) {
      s.result_texts.emplace_back(k, kv.second.Scalar());
    }
  }
  return s;
}

}  // namespace sg

namespace sg {

void write_walls_stl(const Model& model, const State& state, const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw RunError("cannot create " + dir + ": " + ec.message());
  const WallPolygons poly = wall_polygons(model, state);
  std::vector<std::string> text(model.walls.size());
  for (size_t w = 0; w < text.size(); ++w) text[w] = fmt::format("solid wall_{}\n", w);
  size_t begin = 0;
  for (size_t q = 0; q < poly.offsets.size(); ++q) {
    const size_t end = poly.offsets[q];
    std::string& t = text[poly.owner[q]];
    for (size_t k = begin + 1; k + 1 < end; ++k) {  // fan of the polygon
      const Vec3 a = poly.points[begin], b = poly.points[k], c = poly.points[k + 1];
      Vec3 n = cross(b - a, c - a);
      n = norm(n) > 0.0 ? n / norm(n) : Vec3{};
      t += fmt::format(
          "facet normal {:.17g} {:.17g} {:.17g}\nouter loop\nvertex {:.17g} {:.17g} {:.17g}\n"
          "vertex {:.17g} {:.17g} {:.17g}\nvertex {:.17g} {:.17g} {:.17g}\nendloop\nendfacet\n",
          n.x, n.y, n.z, a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z);
    }
    begin = end;
  }
  for (size_t w = 0; w < text.size(); ++w)
    write_file_atomic(fmt::format("{}/wall_{}.stl", dir, w),
                      text[w] + fmt::format("endsolid wall_{}\n", w));
}

}  // namespace sg
