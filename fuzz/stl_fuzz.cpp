// libFuzzer target: the STL reader must either return a mesh or throw InputError, for any bytes;
// the mesh it returns must answer a contact query without faults.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "sandglass/core/error.hpp"
#include "sandglass/geometry/mesh_query.hpp"
#include "sandglass/geometry/stl_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const sg::geometry::TriangleMesh mesh = sg::geometry::parse_stl(text, "fuzz.stl", 1.0);
    const sg::geometry::Aabb box = mesh.bounds();
    const sg::Vec3 c = 0.5 * (box.lo + box.hi);
    (void)sg::geometry::sphere_mesh_contacts(mesh, c, 0.1 * norm(box.hi - box.lo) + 1e-9, 0.0);
  } catch (const sg::InputError&) {
  } catch (const std::bad_alloc&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "non-InputError exception: %s\n", e.what());
    std::abort();
  }
  return 0;
}
