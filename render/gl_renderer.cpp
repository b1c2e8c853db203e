#include "render/gl_renderer.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "io/errors.h"
#include "render/overlay.h"
#include "render/primitives.h"

namespace talus::render {
namespace {

const char* kVertex = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_mvp;
uniform mat4 u_model;
uniform mat4 u_normal;
out vec3 v_world;
out vec3 v_normal;
void main() {
  v_world = (u_model * vec4(a_pos, 1.0)).xyz;
  v_normal = mat3(u_normal) * a_normal;
  gl_Position = u_mvp * vec4(a_pos, 1.0);
}
)";

// two directional lights and a little specular; unlit = flat colour (lines, id renders)
const char* kFragment = R"(#version 330 core
in vec3 v_world;
in vec3 v_normal;
uniform vec4 u_colour;
uniform int u_unlit;
uniform vec3 u_eye;
out vec4 o_colour;
void main() {
  if (u_unlit != 0) { o_colour = u_colour; return; }
  vec3 n = normalize(v_normal);
  vec3 v = normalize(u_eye - v_world);
  if (dot(n, v) < 0.0) n = -n;
  vec3 l1 = normalize(vec3(0.4, -0.6, 0.9));
  vec3 l2 = normalize(vec3(-0.5, 0.7, 0.3));
  float d = 0.60 * max(dot(n, l1), 0.0) + 0.25 * max(dot(n, l2), 0.0);
  float s = pow(max(dot(n, normalize(l1 + v)), 0.0), 32.0) * 0.18;
  vec3 c = u_colour.rgb * (0.28 + d) + vec3(s);
  o_colour = vec4(min(c, vec3(1.0)), u_colour.a);
}
)";

unsigned compile(const GlApi& gl, GLenum type, const char* src) {
  const unsigned s = gl.CreateShader(type);
  gl.ShaderSource(s, 1, &src, nullptr);
  gl.CompileShader(s);
  GLint ok = 0;
  gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    gl.GetShaderInfoLog(s, sizeof log, nullptr, log);
    throw Error(std::string("renderer: shader does not compile: ") + log);
  }
  return s;
}

}  // namespace

unsigned link_program(const GlApi& gl, const char* vs, const char* fs) {
  const unsigned v = compile(gl, GL_VERTEX_SHADER, vs), f = compile(gl, GL_FRAGMENT_SHADER, fs);
  const unsigned p = gl.CreateProgram();
  gl.AttachShader(p, v);
  gl.AttachShader(p, f);
  gl.LinkProgram(p);
  gl.DeleteShader(v);
  gl.DeleteShader(f);
  GLint ok = 0;
  gl.GetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    gl.GetProgramInfoLog(p, sizeof log, nullptr, log);
    throw Error(std::string("renderer: shader program does not link: ") + log);
  }
  return p;
}

Renderer::Renderer(GlContext& ctx) : ctx_(ctx), gl_(ctx) {
  ctx_.make_current();
  auto s = [&](GLenum e) {
    const auto* p = reinterpret_cast<const char*>(gl_.GetString(e));
    return std::string(p ? p : "");
  };
  vendor_ = s(GL_VENDOR);
  renderer_ = s(GL_RENDERER);
  version_ = s(GL_VERSION);
  program_ = link_program(gl_, kVertex, kFragment);
  u_mvp_ = gl_.GetUniformLocation(program_, "u_mvp");
  u_model_ = gl_.GetUniformLocation(program_, "u_model");
  u_normal_ = gl_.GetUniformLocation(program_, "u_normal");
  u_colour_ = gl_.GetUniformLocation(program_, "u_colour");
  u_unlit_ = gl_.GetUniformLocation(program_, "u_unlit");
  u_eye_ = gl_.GetUniformLocation(program_, "u_eye");
  std::vector<float> p, n;
  std::vector<std::uint32_t> idx;
  unit_sphere(p, n, idx);
  sphere_ = upload(p, n, idx);
  p.clear(), n.clear(), idx.clear();
  unit_cylinder(p, n, idx);
  cylinder_ = upload(p, n, idx);
  p.clear(), n.clear(), idx.clear();
  unit_box(p, n, idx);
  box_ = upload(p, n, idx);
  gl_.GenVertexArrays(1, &lines_vao_);
  gl_.GenBuffers(1, &lines_vbo_);
  gl_.BindVertexArray(lines_vao_);
  gl_.BindBuffer(GL_ARRAY_BUFFER, lines_vbo_);
  gl_.EnableVertexAttribArray(0);
  gl_.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  gl_.BindVertexArray(0);
  overlay_ = std::make_unique<Overlay>(gl_);
  check("initialization");
}

Renderer::~Renderer() {
  overlay_.reset();
  free_targets();
  auto del = [&](Geometry& g) {
    gl_.DeleteVertexArrays(1, &g.vao);
    gl_.DeleteBuffers(1, &g.vbo);
    gl_.DeleteBuffers(1, &g.ibo);
  };
  for (auto& g : meshes_) del(g);
  del(sphere_);
  del(cylinder_);
  del(box_);
  gl_.DeleteVertexArrays(1, &lines_vao_);
  gl_.DeleteBuffers(1, &lines_vbo_);
  gl_.DeleteProgram(program_);
}

void Renderer::check(const char* where) {
  const GLenum e = gl_.GetError();
  if (e != GL_NO_ERROR) throw Error(ctx_.kind() + ": OpenGL error 0x" + [e] {
    char b[16];
    std::snprintf(b, sizeof b, "%04x", e);
    return std::string(b);
  }() + " during " + where);
}

Renderer::Geometry Renderer::upload(const std::vector<float>& pos, const std::vector<float>& nrm, const std::vector<std::uint32_t>& idx) {
  Geometry g;
  std::vector<float> inter(pos.size() * 2);
  for (size_t i = 0; i < pos.size() / 3; ++i)
    for (int k = 0; k < 3; ++k) {
      inter[6 * i + static_cast<size_t>(k)] = pos[3 * i + static_cast<size_t>(k)];
      inter[6 * i + 3 + static_cast<size_t>(k)] = nrm[3 * i + static_cast<size_t>(k)];
    }
  gl_.GenVertexArrays(1, &g.vao);
  gl_.GenBuffers(1, &g.vbo);
  gl_.GenBuffers(1, &g.ibo);
  gl_.BindVertexArray(g.vao);
  gl_.BindBuffer(GL_ARRAY_BUFFER, g.vbo);
  gl_.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(inter.size() * sizeof(float)), inter.data(), GL_STATIC_DRAW);
  gl_.EnableVertexAttribArray(0);
  gl_.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  gl_.EnableVertexAttribArray(1);
  gl_.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
  gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
  gl_.BufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(idx.size() * sizeof(std::uint32_t)), idx.data(), GL_STATIC_DRAW);
  gl_.BindVertexArray(0);
  g.count = static_cast<int>(idx.size());
  return g;
}

int Renderer::add_mesh(const Mesh& mesh) {
  ctx_.make_current();
  meshes_.push_back(upload(mesh.positions, mesh.normals, mesh.indices));
  check("mesh upload");
  return static_cast<int>(meshes_.size() - 1);
}

void Renderer::free_targets() {
  unsigned fbos[] = {fbo_ms_, fbo_};
  unsigned rbs[] = {rb_ms_colour_, rb_ms_depth_, rb_colour_, rb_depth_};
  gl_.DeleteFramebuffers(2, fbos);
  gl_.DeleteRenderbuffers(4, rbs);
  fbo_ms_ = fbo_ = rb_ms_colour_ = rb_ms_depth_ = rb_colour_ = rb_depth_ = 0;
}

void Renderer::set_target(int width, int height, int msaa) {
  if (width == width_ && height == height_ && msaa == msaa_) return;
  ctx_.make_current();
  GLint max_size = 0, max_samples = 0;
  gl_.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  gl_.GetIntegerv(GL_MAX_SAMPLES, &max_samples);
  if (width < 1 || height < 1 || width > max_size || height > max_size)
    throw ConfigError("render: image size " + std::to_string(width) + "x" + std::to_string(height) + " is outside 1.." + std::to_string(max_size));
  // every value the settings accept (1, 2, 4, 8) works: a renderer with fewer samples draws with
  // its most (with a warning), instead of failing after the simulations
  if (msaa > max_samples) {
    spdlog::warn("render: msaa {} exceeds this renderer's {} samples; drawing with {}", msaa, max_samples, std::max(1, max_samples));
    msaa = std::max(1, max_samples);
  }
  free_targets();
  auto make = [&](unsigned& fbo, unsigned& colour, unsigned& depth, int samples) {
    gl_.GenFramebuffers(1, &fbo);
    gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo);
    gl_.GenRenderbuffers(1, &colour);
    gl_.BindRenderbuffer(GL_RENDERBUFFER, colour);
    gl_.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
    gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour);
    gl_.GenRenderbuffers(1, &depth);
    gl_.BindRenderbuffer(GL_RENDERBUFFER, depth);
    gl_.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH24_STENCIL8, width, height);
    gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depth);
    if (gl_.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) throw Error(ctx_.kind() + ": framebuffer incomplete");
  };
  if (msaa > 1) make(fbo_ms_, rb_ms_colour_, rb_ms_depth_, msaa);
  make(fbo_, rb_colour_, rb_depth_, 0);
  width_ = width, height_ = height, msaa_ = msaa;
  check("framebuffer creation");
}

Overlay::Extent Renderer::legend_extent(const std::vector<LegendEntry>& entries, int height) {
  ctx_.make_current();
  return overlay_->legend_extent(entries, height);
}

Image Renderer::draw(const Frame& f) {
  ctx_.make_current();
  if (width_ == 0) throw Error("renderer: draw before set_target");
  gl_.BindFramebuffer(GL_FRAMEBUFFER, msaa_ > 1 ? fbo_ms_ : fbo_);
  gl_.Viewport(0, 0, width_, height_);
  gl_.ClearColor(static_cast<float>(f.background[0]), static_cast<float>(f.background[1]), static_cast<float>(f.background[2]), 1.0f);
  gl_.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  gl_.Enable(GL_DEPTH_TEST);
  gl_.DepthFunc(GL_LESS);
  gl_.DepthMask(GL_TRUE);
  gl_.Disable(GL_CULL_FACE);
  gl_.Disable(GL_SCISSOR_TEST);
  gl_.Enable(GL_BLEND);
  gl_.BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  gl_.UseProgram(program_);
  const Mat4 VP = projection_matrix(f.camera, static_cast<double>(width_) / height_) * view_matrix(f.camera);
  const Eigen::Vector3f eye = f.camera.eye.cast<float>();
  gl_.Uniform3fv(u_eye_, 1, eye.data());
  auto set = [&](const Mat4& M, const Vec4& colour, bool unlit) {
    const Eigen::Matrix4f mvp = (VP * M).cast<float>(), model = M.cast<float>();
    Eigen::Matrix4f normal = Eigen::Matrix4f::Identity();
    normal.topLeftCorner<3, 3>() = M.topLeftCorner<3, 3>().inverse().transpose().cast<float>();
    const Eigen::Vector4f c = colour.cast<float>();
    gl_.UniformMatrix4fv(u_mvp_, 1, GL_FALSE, mvp.data());
    gl_.UniformMatrix4fv(u_model_, 1, GL_FALSE, model.data());
    gl_.UniformMatrix4fv(u_normal_, 1, GL_FALSE, normal.data());
    gl_.Uniform4fv(u_colour_, 1, c.data());
    gl_.Uniform1i(u_unlit_, unlit ? 1 : 0);
  };
  auto draw_geometry = [&](const Geometry& g) {
    gl_.BindVertexArray(g.vao);
    gl_.DrawElements(GL_TRIANGLES, g.count, GL_UNSIGNED_INT, nullptr);
  };
  // lines first (grid, trail), then bones, then primitives, then markers on top
  std::vector<float> buf;
  auto draw_lines = [&](bool on_top) {
    for (const auto& l : f.lines) {
      if (f.flat_ids || l.points.size() < 2 || l.on_top != on_top) continue;
      buf.clear();
      for (const auto& p : l.points) buf.insert(buf.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
      set(Mat4::Identity(), l.colour, true);
      gl_.BindVertexArray(lines_vao_);
      gl_.BindBuffer(GL_ARRAY_BUFFER, lines_vbo_);
      gl_.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(buf.size() * sizeof(float)), buf.data(), GL_STREAM_DRAW);
      gl_.LineWidth(static_cast<float>(std::max(1.0, l.width_px * height_ / 720.0)));
      gl_.DrawArrays(l.strip ? GL_LINE_STRIP : GL_LINES, 0, static_cast<GLsizei>(l.points.size()));
    }
  };
  draw_lines(false);
  for (const auto& m : f.meshes) {
    if (m.mesh < 0 || static_cast<size_t>(m.mesh) >= meshes_.size()) throw Error("renderer: unknown mesh id");
    set(m.model, m.colour, f.flat_ids);
    draw_geometry(meshes_[static_cast<size_t>(m.mesh)]);
  }
  if (f.flat_ids) {  // silhouettes: the shapes drawn flat (a model's own primitives)
    for (const auto& p : f.prims) {
      set(p.model, p.colour, true);
      draw_geometry(p.prim == Prim::Sphere ? sphere_ : p.prim == Prim::Box ? box_ : cylinder_);
    }
  } else {
    for (int pass = 0; pass < 2; ++pass) {
      if (pass == 1) {
        gl_.Clear(GL_DEPTH_BUFFER_BIT);  // trail and markers on top of everything drawn so far
        draw_lines(true);
      }
      for (const auto& p : f.prims) {
        if (p.on_top != (pass == 1)) continue;
        set(p.model, p.colour, false);
        draw_geometry(p.prim == Prim::Sphere ? sphere_ : p.prim == Prim::Box ? box_ : cylinder_);
      }
      for (const auto& p : f.flat_prims) {  // unlit: their pixels are their colour (force elements)
        if (p.on_top != (pass == 1)) continue;
        set(p.model, p.colour, true);
        draw_geometry(p.prim == Prim::Sphere ? sphere_ : p.prim == Prim::Box ? box_ : cylinder_);
      }
    }
  }
  gl_.BindVertexArray(0);
  if ((!f.overlay.empty() || !f.texts.empty() || !f.legend.empty() || f.scale_bar || f.triad) && !f.flat_ids) overlay_->draw(f, width_, height_);
  if (msaa_ > 1) {
    gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, fbo_ms_);
    gl_.BindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo_);
    gl_.BlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
  Image img;
  img.width = width_;
  img.height = height_;
  std::vector<std::uint8_t> raw(static_cast<size_t>(width_) * height_ * 4);
  gl_.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl_.ReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, raw.data());
  check("drawing");
  img.rgba.resize(raw.size());
  const size_t row = static_cast<size_t>(width_) * 4;
  for (int y = 0; y < height_; ++y)
    std::memcpy(img.rgba.data() + static_cast<size_t>(y) * row, raw.data() + static_cast<size_t>(height_ - 1 - y) * row, row);
  for (size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;  // opaque output
  return img;
}

}  // namespace talus::render
