// OSMesa back end (Mesa 22.3 llvmpipe). The only file of talus that includes GL/osmesa.h.
// The context renders into FBOs; the tiny OSMesa colour buffer is only there to make it current.
// Determinism: llvmpipe bins each frame into 64x64 tiles and every tile is rasterized by one
// thread in submission order, so the pixels do not depend on LP_NUM_THREADS (the tests compare a
// one-thread process with the default); we leave LP_NUM_THREADS alone, as it only sets speed.
#include <GL/osmesa.h>

#include <array>
#include <string>

#include "io/errors.h"
#include "render/gl_context.h"

namespace talus::render {
namespace {

class OsmesaContext final : public GlContext {
 public:
  OsmesaContext() {
    for (auto [major, minor] : {std::pair{4, 5}, std::pair{3, 3}}) {
      const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                             OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                             OSMESA_CONTEXT_MAJOR_VERSION, major, OSMESA_CONTEXT_MINOR_VERSION, minor, 0};
      ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
      if (ctx_) break;
    }
    if (!ctx_) throw Error("OSMesa: cannot create an OpenGL 4.5 or 3.3 core context (OSMesaCreateContextAttribs)");
    make_current();
  }
  ~OsmesaContext() override { OSMesaDestroyContext(ctx_); }
  const std::string& kind() const override { return kind_; }
  GlProc proc(const char* name) const override { return reinterpret_cast<GlProc>(OSMesaGetProcAddress(name)); }
  void make_current() override {
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, 4, 4))
      throw Error("OSMesa: OSMesaMakeCurrent failed");
  }

 private:
  OSMesaContext ctx_ = nullptr;
  std::array<unsigned char, 4 * 4 * 4> buffer_{};
  std::string kind_ = "osmesa";
};

}  // namespace

std::unique_ptr<GlContext> make_osmesa_context() { return std::make_unique<OsmesaContext>(); }

}  // namespace talus::render
