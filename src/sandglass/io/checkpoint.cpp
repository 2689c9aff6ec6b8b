#include "sandglass/io/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <type_traits>

#include "sandglass/core/error.hpp"
#include "sandglass/core/file.hpp"
#include "sandglass/core/hash.hpp"

namespace sg {
namespace {

constexpr char kMagic[8] = {'S', 'G', 'C', 'K', 'P', 'T', '0', '1'};

uint64_t checksum(const std::string& s) {
  uint64_t h = kFnvOffset;
  fnv1a(h, s.data(), s.size());
  return h;
}

struct Out {
  std::string buf;
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    buf.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T, class A>
  void vec(const std::vector<T, A>& v) {
    pod<uint64_t>(v.size());
    if (!v.empty()) buf.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void str(const std::string& s) {
    pod<uint64_t>(s.size());
    buf.append(s);
  }
  void files(const std::vector<std::pair<double, std::string>>& list) {
    pod<uint64_t>(list.size());
    for (const auto& [t, name] : list) {
      pod(t);
      str(name);
    }
  }
};

struct In {
  const std::string& buf;
  size_t at = 0;
  const std::string& file;
  void need(size_t n) {
    if (buf.size() - at < n) throw RunError(file + ": checkpoint is truncated or corrupt");
  }
  template <class T>
  T pod() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, buf.data() + at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  template <class T, class A>
  void vec(std::vector<T, A>& v) {
    const uint64_t n = pod<uint64_t>();
    if (n > (buf.size() - at) / sizeof(T)) throw RunError(file + ": checkpoint is corrupt");
    v.resize(n);
    if (n > 0) std::memcpy(v.data(), buf.data() + at, n * sizeof(T));
    at += n * sizeof(T);
  }
  std::string str() {
    const uint64_t n = pod<uint64_t>();
    need(n);
    std::string s = buf.substr(at, n);
    at += n;
    return s;
  }
  std::vector<std::pair<double, std::string>> files() {
    std::vector<std::pair<double, std::string>> list;
    const uint64_t n = pod<uint64_t>();
    for (uint64_t q = 0; q < n; ++q) {  // a count past the data ends in need()'s error
      const double t = pod<double>();
      list.emplace_back(t, str());
    }
    return list;
  }
};

}  // namespace

void write_checkpoint(const std::string& path, const Checkpoint& c) {
  Out o;
  o.str(c.case_text);
  o.str(c.case_name);
  o.str(c.base_dir);
  const State& s = c.state;
  o.pod(s.time);
  o.pod(s.step);
  Particles::each_array(s.particles, [&](const auto& v) { o.vec(v); });
  o.pod(s.n_removed);
  o.pod(s.energy);
  o.vec(s.inserts);
  o.pod(s.n_mesh_truncated);
  Contacts::each_array(s.contacts, [&](const auto& v) { o.vec(v); });
  o.vec(s.mesh_slots);
  o.vec(s.wall_offset);
  o.vec(s.wall_offset_rate);
  o.vec(c.x_at_build);
  o.vec(c.walls_build);
  o.pod(c.geometry_hash);
  o.pod(c.build_time);
  o.pod(c.n_rebuilds);
  o.pod(c.output.n_records);
  o.pod(c.output.particles_csv_bytes);
  o.pod(c.output.contacts_csv_bytes);
  o.pod(c.output.walls_csv_bytes);
  o.pod(c.output.energy_csv_bytes);
  o.files(c.output.wall_files);
  o.files(c.output.vtu_files);
  o.pod(c.output.probes_csv_bytes);
  o.pod(c.phases.index);
  o.pod(c.phases.since_step);
  o.pod(c.phases.reference);
  o.pod<uint64_t>(c.phases.spans.size());
  for (const phase::Span& sp : c.phases.spans) {  // field by field: no padding bytes in the file
    o.pod(sp.start_step);
    o.pod(sp.end_step);
    o.pod(sp.start_s);
    o.pod(sp.end_s);
    o.pod(static_cast<int32_t>(sp.reason));
  }

  std::string file(kMagic, sizeof(kMagic));
  const uint32_t version = kCheckpointVersion;
  file.append(reinterpret_cast<const char*>(&version), sizeof(version));
  const uint64_t n = o.buf.size();
  file.append(reinterpret_cast<const char*>(&n), sizeof(n));
  file += o.buf;
  const uint64_t sum = checksum(o.buf);
  file.append(reinterpret_cast<const char*>(&sum), sizeof(sum));

  write_file_atomic(path, file);
}

Checkpoint read_checkpoint(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw RunError(path + ": no checkpoint to resume from");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string data = ss.str();
  const size_t head = sizeof(kMagic) + sizeof(uint32_t) + sizeof(uint64_t);
  if (data.size() < head || std::memcmp(data.data(), kMagic, sizeof(kMagic)) != 0)
    throw RunError(path + ": not a sandglass checkpoint");
  uint32_t version;
  std::memcpy(&version, data.data() + sizeof(kMagic), sizeof(version));
  if (version != kCheckpointVersion && version != kOldestCheckpointVersion)
    throw RunError(path + ": checkpoint format version " + std::to_string(version) +
                   ", this sandglass reads versions " + std::to_string(kOldestCheckpointVersion) +
                   " to " + std::to_string(kCheckpointVersion));
  uint64_t n;
  std::memcpy(&n, data.data() + sizeof(kMagic) + sizeof(version), sizeof(n));
  if (data.size() != head + n + sizeof(uint64_t))
    throw RunError(path + ": checkpoint is truncated or corrupt (size mismatch)");
  const std::string payload = data.substr(head, n);
  uint64_t sum;
  std::memcpy(&sum, data.data() + head + n, sizeof(sum));
  if (sum != checksum(payload))
    throw RunError(path + ": checkpoint is corrupt (checksum mismatch)");

  Checkpoint c;
  In in{payload, 0, path};
  c.case_text = in.str();
  c.case_name = in.str();
  c.base_dir = in.str();
  State& s = c.state;
  s.time = in.pod<double>();
  s.step = in.pod<int64_t>();
  Particles& p = s.particles;
  Particles::each_array(p, [&](auto& v) { in.vec(v); });
  s.n_removed = in.pod<int64_t>();
  s.energy = in.pod<EnergyLedger>();
  in.vec(s.inserts);
  s.n_mesh_truncated = in.pod<int64_t>();
  Contacts& k = s.contacts;
  Contacts::each_array(k, [&](auto& v) { in.vec(v); });
  in.vec(s.mesh_slots);
  in.vec(s.wall_offset);
  in.vec(s.wall_offset_rate);
  in.vec(c.x_at_build);
  in.vec(c.walls_build);
  c.geometry_hash = in.pod<uint64_t>();
  c.build_time = in.pod<double>();
  c.n_rebuilds = in.pod<int64_t>();
  c.output.n_records = in.pod<uint64_t>();
  c.output.particles_csv_bytes = in.pod<uint64_t>();
  c.output.contacts_csv_bytes = in.pod<uint64_t>();
  c.output.walls_csv_bytes = in.pod<uint64_t>();
  c.output.energy_csv_bytes = in.pod<uint64_t>();
  c.output.wall_files = in.files();
  c.output.vtu_files = in.files();
  c.output.probes_csv_bytes = in.pod<uint64_t>();
  c.phases.index = in.pod<int32_t>();
  c.phases.since_step = in.pod<int64_t>();
  c.phases.reference = in.pod<double>();
  const uint64_t n_spans = in.pod<uint64_t>();
  for (uint64_t q = 0; q < n_spans; ++q) {  // a count past the data ends in need()'s error
    phase::Span sp;
    sp.start_step = in.pod<int64_t>();
    sp.end_step = in.pod<int64_t>();
    sp.start_s = in.pod<double>();
    sp.end_s = in.pod<double>();
    sp.reason = static_cast<phase::EndReason>(in.pod<int32_t>());
    c.phases.spans.push_back(sp);
  }
  if (version == 5) {
    // version 5 had no contact memory: its bytes where delta_max now lies were padding
    for (contact::ContactHistory& h : k.history) h.delta_max = 0.0f;
    for (MeshSlots& m : s.mesh_slots)
      for (contact::ContactHistory& h : m.history) h.delta_max = 0.0f;
  }
  const size_t np = p.x.size(), nc = k.i.size();
  bool same = c.x_at_build.size() == np;
  Particles::each_array(p, [&](const auto& v) { same = same && v.size() == np; });
  Contacts::each_array(k, [&](const auto& v) { same = same && v.size() == nc; });
  if (!same) throw RunError(path + ": checkpoint is inconsistent (array sizes differ)");
  return c;
}

}  // namespace sg
