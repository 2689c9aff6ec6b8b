#include "sandglass/io/lammps_data.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "sandglass/core/error.hpp"

namespace sg {

std::vector<DataParticle> read_lammps_data(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, key, "cannot open the particle data file");
  std::string line;
  int line_no = 0;
  long long n_header = -1;
  bool in_atoms = false;
  bool seen_atoms = false;
  std::vector<DataParticle> out;
  while (std::getline(in, line)) {
    ++line_no;
    const size_t hash = line.find('#');
    const std::string body = line_no == 1 ? std::string() : line.substr(0, hash);
    std::istringstream ss(body);
    std::string first;
    if (!(ss >> first)) continue;  // blank (the first line is a title)
    if (!in_atoms) {
      std::string second;
      if (first == "Atoms") {
        in_atoms = seen_atoms = true;
        continue;
      }
      if ((ss >> second) && second == "atoms") {
        try {
          n_header = std::stoll(first);
        } catch (const std::exception&) {
          throw InputError(path, line_no, key, "bad atom count '" + first + "'");
        }
      }
      continue;
    }
    // a new section ends the Atoms block
    if (!first.empty() && std::isalpha(static_cast<unsigned char>(first[0]))) break;
    DataParticle d;
    long long type = 0;
    double dia = 0.0;
    std::istringstream row(body);
    if (!(row >> d.id >> type >> dia >> d.density >> d.x.x >> d.x.y >> d.x.z))
      throw InputError(path, line_no, key,
                       "an Atoms line needs 'id type diameter density x y z' (atom_style sphere)");
    if (!(dia > 0.0) || !std::isfinite(dia))
      throw InputError(path, line_no, key, "diameter must be > 0");
    if (!(d.density > 0.0) || !std::isfinite(d.density))
      throw InputError(path, line_no, key, "density must be > 0");
    if (!std::isfinite(d.x.x + d.x.y + d.x.z))
      throw InputError(path, line_no, key, "position must be finite");
    d.radius = 0.5 * dia;
    out.push_back(d);
  }
  if (!seen_atoms) throw InputError(path, line_no, key, "no 'Atoms' section in the data file");
  if (n_header >= 0 && static_cast<long long>(out.size()) != n_header)
    throw InputError(path, line_no, key,
                     "the header says " + std::to_string(n_header) +
                         " atoms, the Atoms section has " + std::to_string(out.size()));
  return out;
}

}  // namespace sg
