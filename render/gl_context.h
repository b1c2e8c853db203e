// An off-screen OpenGL context behind one interface; the back ends live in gl_osmesa.cpp (the only
// file that includes GL/osmesa.h) and gl_egl.cpp (the only file that includes EGL).
#pragma once
#include <memory>
#include <string>

namespace talus::render {

using GlProc = void (*)();

class GlContext {
 public:
  virtual ~GlContext() = default;
  virtual const std::string& kind() const = 0;             // "osmesa" | "egl"
  virtual GlProc proc(const char* name) const = 0;           // any GL entry point, core ones included
  virtual void make_current() = 0;
};

// kind: "osmesa" | "egl"; asks for a 4.5 core context, then 3.3 core. Throws talus::Error on failure.
std::unique_ptr<GlContext> make_osmesa_context();
std::unique_ptr<GlContext> make_egl_context();
std::unique_ptr<GlContext> make_gl_context(const std::string& kind);

}  // namespace talus::render
