// Mesh loading time against the face count (README "Benchmarks"): for n faces, a binary STL of a
// closed surface (a latitude-longitude sphere, what real bones look like to the loader) and one
// of n co-located triangles (one triangle n times: the worst case of a position index).
// Prints one line per file: faces, wall time, and the outcome (vertices kept, or the loader's
// error); then fans of 1000 faces around shared vertices (the worst the loader accepts). Usage: mesh_bench [MAX_FACES] (default 100000).
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include "io/errors.h"
#include "render/mesh.h"

namespace {

std::string stl(const std::vector<float>& tri) {  // 9 floats per face
  const auto n = static_cast<std::uint32_t>(tri.size() / 9);
  std::string b(84 + 50ull * n, '\0');
  std::memcpy(b.data() + 80, &n, 4);
  for (std::uint32_t f = 0; f < n; ++f) std::memcpy(b.data() + 84 + 50ull * f + 12, &tri[9ull * f], 36);
  return b;
}

std::vector<float> sphere(std::uint32_t faces) {
  const int rings = std::max(2, static_cast<int>(std::sqrt(faces / 2.0)));
  const int segs = std::max(3, static_cast<int>(faces / (2 * rings)));
  auto p = [&](int i, int j, std::vector<float>& out) {
    const double th = std::numbers::pi * i / rings, ph = 2 * std::numbers::pi * (j % segs) / segs;
    out.insert(out.end(), {static_cast<float>(0.05 * std::sin(th) * std::cos(ph)), static_cast<float>(0.05 * std::sin(th) * std::sin(ph)),
                           static_cast<float>(0.05 * std::cos(th))});
  };
  std::vector<float> t;
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segs; ++j) {
      p(i, j, t), p(i + 1, j, t), p(i + 1, j + 1, t);
      p(i, j, t), p(i + 1, j + 1, t), p(i, j + 1, t);
    }
  return t;
}

void run(const char* kind, const std::vector<float>& tri) {
  const std::string bytes = stl(tri);
  const auto t0 = std::chrono::steady_clock::now();
  std::string outcome;
  try {
    const talus::render::Mesh m = talus::render::load_mesh_from_memory(bytes, kind);
    outcome = std::to_string(m.positions.size() / 3) + " vertices";
  } catch (const talus::Error& e) {
    outcome = std::string("refused: ") + e.what();
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%-12s %8zu faces %9.3f s  %s\n", kind, tri.size() / 9, s, outcome.c_str());
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const long max_faces = argc > 1 ? std::atol(argv[1]) : 100000;
  for (long n = 12500; n <= max_faces; n *= 2) {
    run("sphere", sphere(static_cast<std::uint32_t>(n)));
    std::vector<float> same;  // one triangle, n times
    for (long k = 0; k < n; ++k) same.insert(same.end(), {0.f, 0.f, 0.f, 0.01f, 0.f, 0.f, 0.f, 0.01f, 0.f});
    run("co-located", same);
    // the worst accepted: fans of 1000 faces around one shared vertex each
    std::vector<float> fans;
    for (long k = 0; k < n; ++k) {
      const float cx = 0.001f * static_cast<float>(k / 1000), a = 6.2831853f * static_cast<float>(k % 1000) / 1000.f;
      const float b = a + 6.2831853f / 1000.f;
      fans.insert(fans.end(), {cx, 0.f, 0.f, cx + 0.01f * std::cos(a), 0.01f * std::sin(a), 0.f,
                               cx + 0.01f * std::cos(b), 0.01f * std::sin(b), 0.f});
    }
    run("fans-1000", fans);
  }
  return 0;
}
