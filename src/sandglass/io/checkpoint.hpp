#pragma once
// Checkpoints: the whole State, the neighbour-list reference of the Workspace and the output
// writer's position, in one binary file with a format version and a checksum, written
// atomically (temp file, fsync, rename). A resumed run is bit-identical to an uninterrupted one:
// the contact list is restored as it was, so the neighbour list is not searched anew.
// Layout (little-endian): "SGCKPT01" | u32 version | u64 payload bytes | payload | u64 FNV-1a.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "sandglass/phase/phase.hpp"
#include "sandglass/state/state.hpp"
#include "sandglass/state/workspace.hpp"

namespace sg {

// 2: the energy ledger (State::energy) and the energy.csv position; 3: pouring progress
// (State::inserts); 4: the probes.csv position and the phase progress; 5: the mesh truncation
// count (State::n_mesh_truncated); 6: the largest overlap of a contact
// (ContactHistory::delta_max, overlap_history adhesion)
constexpr uint32_t kCheckpointVersion = 6;
// the oldest version read: 5, whose ContactHistory had padding where delta_max lies (zeroed
// when read: no law of version 5 kept a contact memory), so that a stored study run made
// before version 6 can still be re-analysed or resumed
constexpr uint32_t kOldestCheckpointVersion = 5;

// Where the outputs stood when the checkpoint was taken.
struct OutputPosition {
  uint64_t n_records = 0;
  uint64_t particles_csv_bytes = 0;
  uint64_t contacts_csv_bytes = 0;
  uint64_t walls_csv_bytes = 0;
  uint64_t energy_csv_bytes = 0;
  uint64_t probes_csv_bytes = 0;
  std::vector<std::pair<double, std::string>> wall_files;
  std::vector<std::pair<double, std::string>> vtu_files;
};

struct Checkpoint {
  std::string case_text;  // the case file the run was started from
  std::string case_name;
  std::string base_dir;
  State state;
  std::vector<Vec3> x_at_build;
  std::vector<WallFrame> walls_build;
  uint64_t geometry_hash = 0;  // of the walls, so a changed STL is refused on resume
  double build_time = 0.0;
  int64_t n_rebuilds = 0;
  OutputPosition output;
  phase::Progress phases;  // where the run stands in its phases (none: empty)
};

void write_checkpoint(const std::string& path, const Checkpoint& c);

// Throws RunError naming the file and the reason for a missing, foreign, corrupt or
// other-version checkpoint.
Checkpoint read_checkpoint(const std::string& path);

}  // namespace sg
