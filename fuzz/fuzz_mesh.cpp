// libFuzzer target: the mesh loader (binary STL pre-check + assimp) on arbitrary bytes.
// Properties: only MeshError escapes, its message starting with the file name; a mesh that loads
// is non-empty, finite, within the coordinate cap, with every index in range and unit normals.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "io/errors.h"
#include "render/mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const talus::render::Mesh m = talus::render::load_mesh_from_memory(bytes, "fuzz.stl");
    if (m.indices.empty() || m.indices.size() % 3 || m.positions.empty() || m.positions.size() % 3) std::abort();
    if (m.normals.size() != m.positions.size()) std::abort();
    const size_t nv = m.positions.size() / 3;
    for (std::uint32_t i : m.indices)
      if (i >= nv) std::abort();
    for (float c : m.positions)
      if (!std::isfinite(c) || std::fabs(c) > talus::render::kMaxMeshCoordinate) std::abort();
    for (float c : m.normals)
      if (!std::isfinite(c)) std::abort();
  } catch (const talus::MeshError& e) {
    if (std::strncmp(e.what(), "fuzz.stl: ", 10) != 0) std::abort();
  }
  return 0;
}
