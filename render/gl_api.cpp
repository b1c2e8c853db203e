#include "render/gl_api.h"

#include <string>

#include "io/errors.h"

namespace talus::render {

GlApi::GlApi(const GlContext& ctx) {
#define TALUS_GL_LOAD(type, name)                                                           \
  name = reinterpret_cast<type>(ctx.proc("gl" #name));                                      \
  if (!name) throw Error(ctx.kind() + ": OpenGL entry point gl" #name " is not available");
  TALUS_GL_FUNCTIONS(TALUS_GL_LOAD)
#undef TALUS_GL_LOAD
}

std::unique_ptr<GlContext> make_gl_context(const std::string& kind) {
  if (kind == "osmesa") return make_osmesa_context();
  if (kind == "egl") return make_egl_context();
  throw UsageError("--gl: expected osmesa or egl, got " + kind);
}

}  // namespace talus::render
