// EGL back end: Mesa's surfaceless platform (llvmpipe when there is no GPU), or the first EGL
// device (a GPU driver's EGL) when surfaceless is unavailable. No pbuffer: we render into FBOs
// with EGL_KHR_surfaceless_context and EGL_KHR_no_config_context. The only file that includes EGL.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstring>
#include <string>
#include <vector>

#include "io/errors.h"
#include "render/gl_context.h"

namespace talus::render {
namespace {

bool has_ext(const char* list, const char* ext) {
  if (!list) return false;
  const size_t n = std::strlen(ext);
  for (const char* p = list; (p = std::strstr(p, ext)); p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

class EglContext final : public GlContext {
 public:
  EglContext() {
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_display) throw Error("EGL: eglGetPlatformDisplayEXT is not available");
    if (has_ext(client, "EGL_MESA_platform_surfaceless"))
      dpy_ = try_init(get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr));
    if (dpy_ == EGL_NO_DISPLAY && has_ext(client, "EGL_EXT_platform_device")) {
      auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
      EGLint n = 0;
      if (query_devices && query_devices(0, nullptr, &n) && n > 0) {
        std::vector<EGLDeviceEXT> devices(static_cast<size_t>(n));
        query_devices(n, devices.data(), &n);
        for (EGLint i = 0; i < n && dpy_ == EGL_NO_DISPLAY; ++i)
          dpy_ = try_init(get_display(EGL_PLATFORM_DEVICE_EXT, devices[static_cast<size_t>(i)], nullptr));
      }
    }
    if (dpy_ == EGL_NO_DISPLAY) throw Error("EGL: no surfaceless or device display could be initialized");
    const char* ext = eglQueryString(dpy_, EGL_EXTENSIONS);
    if (!has_ext(ext, "EGL_KHR_surfaceless_context"))
      throw Error("EGL: the display lacks EGL_KHR_surfaceless_context");
    if (!eglBindAPI(EGL_OPENGL_API)) throw Error("EGL: eglBindAPI(EGL_OPENGL_API) failed");
    EGLConfig config = nullptr;  // EGL_NO_CONFIG_KHR
    if (!has_ext(ext, "EGL_KHR_no_config_context")) {
      const EGLint want[] = {EGL_SURFACE_TYPE, 0, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
      EGLint n = 0;
      if (!eglChooseConfig(dpy_, want, &config, 1, &n) || n < 1) throw Error("EGL: no OpenGL config");
    }
    for (auto [major, minor] : {std::pair{4, 5}, std::pair{3, 3}}) {
      const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION, major, EGL_CONTEXT_MINOR_VERSION, minor,
                                EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
      ctx_ = eglCreateContext(dpy_, config, EGL_NO_CONTEXT, attribs);
      if (ctx_ != EGL_NO_CONTEXT) break;
    }
    if (ctx_ == EGL_NO_CONTEXT) {
      eglTerminate(dpy_);
      throw Error("EGL: cannot create an OpenGL 4.5 or 3.3 core context");
    }
    make_current();
  }
  ~EglContext() override {
    eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(dpy_, ctx_);
    eglTerminate(dpy_);
  }
  const std::string& kind() const override { return kind_; }
  GlProc proc(const char* name) const override { return reinterpret_cast<GlProc>(eglGetProcAddress(name)); }
  void make_current() override {
    if (!eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx_)) throw Error("EGL: eglMakeCurrent failed");
  }

 private:
  static EGLDisplay try_init(EGLDisplay d) {
    if (d == EGL_NO_DISPLAY) return EGL_NO_DISPLAY;
    EGLint major = 0, minor = 0;
    if (!eglInitialize(d, &major, &minor)) return EGL_NO_DISPLAY;
    return d;
  }
  EGLDisplay dpy_ = EGL_NO_DISPLAY;
  EGLContext ctx_ = EGL_NO_CONTEXT;
  std::string kind_ = "egl";
};

}  // namespace

std::unique_ptr<GlContext> make_egl_context() { return std::make_unique<EglContext>(); }

}  // namespace talus::render
