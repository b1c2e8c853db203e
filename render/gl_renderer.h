// Draws a Frame (scene.h) with OpenGL 3.3 core into a multisampled FBO, resolves it to a
// single-sample FBO and reads it back as RGBA rows, top row first.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "render/gl_api.h"
#include "render/mesh.h"
#include "render/overlay.h"
#include "render/scene.h"

namespace talus::render {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // (height x width x 4), top row first
};

class Renderer {
 public:
  explicit Renderer(GlContext& ctx);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  int add_mesh(const Mesh& mesh);                 // uploads; returns the id DrawMesh::mesh refers to
  void set_target(int width, int height, int msaa);  // (re)creates the framebuffers when they change
  Image draw(const Frame& frame);
  // the box of a frame's legend and its margin in an image of `height` rows (Overlay::legend_extent)
  Overlay::Extent legend_extent(const std::vector<LegendEntry>& entries, int height);

  const std::string& vendor() const { return vendor_; }
  const std::string& renderer() const { return renderer_; }
  const std::string& version() const { return version_; }

 private:
  struct Geometry {
    unsigned vao = 0, vbo = 0, ibo = 0;
    int count = 0;
  };
  Geometry upload(const std::vector<float>& pos, const std::vector<float>& nrm, const std::vector<std::uint32_t>& idx);
  void free_targets();
  void check(const char* where);

  GlContext& ctx_;
  GlApi gl_;
  std::string vendor_, renderer_, version_;
  unsigned program_ = 0;
  int u_mvp_ = -1, u_model_ = -1, u_normal_ = -1, u_colour_ = -1, u_unlit_ = -1, u_eye_ = -1;
  std::vector<Geometry> meshes_;
  Geometry sphere_, cylinder_, box_;
  unsigned lines_vao_ = 0, lines_vbo_ = 0;
  int width_ = 0, height_ = 0, msaa_ = 0;
  unsigned fbo_ms_ = 0, rb_ms_colour_ = 0, rb_ms_depth_ = 0, fbo_ = 0, rb_colour_ = 0, rb_depth_ = 0;
  std::unique_ptr<Overlay> overlay_;
};

}  // namespace talus::render
