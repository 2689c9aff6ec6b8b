#pragma once
// Run outputs: particles.csv, contacts.csv, walls.csv, energy.csv, a .vtu per record with a
// particles.pvd series, walls.vtp, and summary.json. Written into one directory.
#include <cstdio>
#include <string>
#include <vector>

#include "sandglass/core/file.hpp"  // write_file_atomic
#include "sandglass/integrate/step.hpp"
#include "sandglass/io/case_file.hpp"
#include "sandglass/io/checkpoint.hpp"
#include "sandglass/probe/probe.hpp"

namespace sg {

// One phase of the run as summary.json and phases.csv give it.
struct PhaseRecord {
  std::string name;
  double start_s = 0.0;
  double end_s = 0.0;
  bool ended = false;  // false: the run stopped during the phase
  std::string end_reason;
};

struct RunSummary {
  size_t n_particles = 0;
  int64_t steps = 0;
  double time_step = 0.0;
  double impact_speed = 0.0;       // time.impact_speed (m/s); 0: not stated
  double steps_per_contact = 0.0;  // Hertz contact time at impact_speed / time_step; 0: none
  double simulated_time = 0.0;
  double wall_seconds = 0.0;
  double particle_steps_per_second = 0.0;
  int threads = 1;
  std::string simd;  // vector level of the batch kernels (core/simd.hpp); empty: not a run's
  int64_t n_rebuilds = 0;
  size_t n_records = 0;
  double kinetic_energy = 0.0;
  double max_overlap_fraction = 0.0;
  size_t n_active_contacts = 0;
  int64_t n_removed = 0;
  std::vector<std::string> warnings;
  std::string status = "completed";
  std::string message;
  std::vector<PhaseRecord> phases;  // -> "phases": [...] and phases.csv
  // named results of an analysis (scenario/), written as top-level keys of summary.json; units
  // go in the names (mass_flow_rate_g_per_s). A non-finite number is written as null.
  std::vector<std::pair<std::string, double>> results;
  std::vector<std::pair<std::string, std::string>> result_texts;
  // named tables of an analysis over several sub-runs (direct_shear's "runs"), written after the
  // results as "name": [{...}, ...]: each row's fields in order, their values JSON text
  // (io/json.hpp's json_number, json_string)
  using JsonFields = std::vector<std::pair<std::string, std::string>>;
  std::vector<std::pair<std::string, std::vector<JsonFields>>> tables;
};

// summary.json (and phases.csv when the run has phases) in dir, written atomically: also for a
// caller that adds results after the run and writes the summary again.
void write_summary(const std::string& dir, const RunSummary& s);

// The summary.json in dir read back (what write_summary wrote: the top-level keys after those of
// RunSummary's fields are the results, numbers or texts, in file order; null reads as NaN).
// Throws RunError naming the file when it is missing or not such a summary.
RunSummary read_summary(const std::string& dir);

// CSV files grow as NAME.csv.part during a run and are renamed to NAME.csv when it ends (or stops
// with a diagnosis), so a file under its final name is always complete. On resume the .part
// files are cut back to where the checkpoint saw them and continued.
class OutputWriter {
 public:
  OutputWriter(std::string directory, const OutputDef& def, const OutputPosition* resume);
  ~OutputWriter();
  OutputWriter(const OutputWriter&) = delete;
  OutputWriter& operator=(const OutputWriter&) = delete;

  void record(const Model& model, const State& state, const std::vector<WallLoad>& loads);
  // rows "time,probe,value" of probes.csv (def.probes_csv)
  void record_probes(double time, const std::vector<probe::Row>& rows);
  void write_summary(const RunSummary& s) const;
  OutputPosition position() const;
  // Close the CSV files and give them their final names.
  void finish();
  size_t n_records() const { return n_records_; }
  const std::string& directory() const { return dir_; }

 private:
  void write_vtu(const Model& model, const State& state);
  static void write_pvd(const std::string& path,
                        const std::vector<std::pair<double, std::string>>& files);
  void write_walls(const Model& model, const State& state, bool series);

  std::string dir_;
  OutputDef def_;
  std::FILE* particles_ = nullptr;
  std::FILE* contacts_ = nullptr;
  std::FILE* walls_ = nullptr;
  std::FILE* energy_ = nullptr;
  std::FILE* probes_ = nullptr;
  std::vector<std::pair<double, std::string>> wall_files_;
  std::vector<std::pair<double, std::string>> vtu_files_;
  size_t n_records_ = 0;
};

// The walls as polygons (planes: a square patch around the particles or the domain; meshes: their
// triangles), at state.time: corners of polygon q are points[offsets[q-1] .. offsets[q]).
struct WallPolygons {
  std::vector<Vec3> points;
  std::vector<size_t> offsets;
  std::vector<size_t> owner;  // wall of each polygon
};
WallPolygons wall_polygons(const Model& model, const State& state);

// Each wall as an ASCII STL file dir/wall_K.stl (K in case-file order), for inspection.
void write_walls_stl(const Model& model, const State& state, const std::string& dir);

}  // namespace sg
