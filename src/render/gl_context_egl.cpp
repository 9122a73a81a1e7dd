#include "render/gl_context_egl.hpp"

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <string_view>

namespace flowsculpt::render {

namespace {

constexpr int kMaxSize = 16384;

bool has_extension(const char* list, std::string_view name) {
  if (list == nullptr) {
    return false;
  }
  std::string_view all(list);
  std::size_t pos = 0;
  while (pos < all.size()) {
    std::size_t end = all.find(' ', pos);
    if (end == std::string_view::npos) {
      end = all.size();
    }
    if (all.substr(pos, end - pos) == name) {
      return true;
    }
    pos = end + 1;
  }
  return false;
}

std::string egl_error_name(EGLint e) {
  switch (e) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE:
      return "EGL_BAD_SURFACE";
    default:
      return "EGL error " + std::to_string(e);
  }
}

core::Error size_error(int width, int height) {
  return core::Error{"offscreen GL: framebuffer size " + std::to_string(width) + "x" +
                     std::to_string(height) + " out of range (1.." + std::to_string(kMaxSize) +
                     " per side)"};
}

}  // namespace

struct OffscreenContext::Egl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  EGLSurface surface = EGL_NO_SURFACE;  ///< 1x1 pbuffer, only without surfaceless contexts
  bool terminate = false;               ///< the display is reference counted, so terminate it
};

OffscreenContext::OffscreenContext() : egl_(std::make_unique<Egl>()) {}

core::Result<std::unique_ptr<OffscreenContext>> OffscreenContext::create(int width, int height) {
  if (width < 1 || height < 1 || width > kMaxSize || height > kMaxSize) {
    return size_error(width, height);
  }
  const char* client_ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  const bool platform_base = has_extension(client_ext, "EGL_EXT_platform_base");
  // EGL_KHR_display_reference lets two contexts share a display and terminate it safely;
  // without it the display stays initialized until exit (terminating it would also destroy
  // every other context on the same display).
  const bool display_reference = has_extension(client_ext, "EGL_KHR_display_reference");
  const std::array<EGLint, 3> ref_attribs{EGL_TRACK_REFERENCES_KHR, EGL_TRUE, EGL_NONE};
  const EGLint* platform_attribs = display_reference ? ref_attribs.data() : nullptr;

  std::string last_error;
  bool any_display = false;
  // Tries one display; on failure records why in last_error and returns nullptr.
  auto attempt = [&](EGLDisplay display, const char* name,
                     bool tracked) -> std::unique_ptr<OffscreenContext> {
    if (display == EGL_NO_DISPLAY) {
      return nullptr;
    }
    EGLint major = 0, minor = 0;
    if (eglInitialize(display, &major, &minor) != EGL_TRUE) {
      return nullptr;
    }
    any_display = true;
    const bool terminate = tracked && display_reference;
    auto give_up = [&](const std::string& why) -> std::unique_ptr<OffscreenContext> {
      last_error = std::string("EGL (") + name + " display): " + why;
      if (terminate) {
        eglTerminate(display);
      }
      return nullptr;
    };
    const char* dpy_ext = eglQueryString(display, EGL_EXTENSIONS);
    if ((major == 1 && minor < 5 && !has_extension(dpy_ext, "EGL_KHR_create_context")) ||
        eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
      return give_up("desktop OpenGL API not supported");
    }
    const bool surfaceless = has_extension(dpy_ext, "EGL_KHR_surfaceless_context");
    // Surface type 0 matches every config; a pbuffer is needed only without surfaceless.
    const std::array<EGLint, 13> config_attribs{EGL_RENDERABLE_TYPE,
                                                EGL_OPENGL_BIT,
                                                EGL_SURFACE_TYPE,
                                                surfaceless ? 0 : EGL_PBUFFER_BIT,
                                                EGL_RED_SIZE,
                                                8,
                                                EGL_GREEN_SIZE,
                                                8,
                                                EGL_BLUE_SIZE,
                                                8,
                                                EGL_ALPHA_SIZE,
                                                8,
                                                EGL_NONE};
    EGLConfig config = nullptr;
    EGLint num_configs = 0;
    if (eglChooseConfig(display, config_attribs.data(), &config, 1, &num_configs) != EGL_TRUE ||
        num_configs < 1) {
      if (!surfaceless || !has_extension(dpy_ext, "EGL_KHR_no_config_context")) {
        return give_up("no OpenGL-capable RGBA8 config");
      }
      config = EGL_NO_CONFIG_KHR;
    }
    const std::array<EGLint, 7> context_attribs{EGL_CONTEXT_MAJOR_VERSION,
                                                3,
                                                EGL_CONTEXT_MINOR_VERSION,
                                                3,
                                                EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                                EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                                EGL_NONE};
    EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attribs.data());
    if (context == EGL_NO_CONTEXT) {
      return give_up("cannot create an OpenGL 3.3 core context (" + egl_error_name(eglGetError()) +
                     ")");
    }
    EGLSurface surface = EGL_NO_SURFACE;
    if (!surfaceless && config != EGL_NO_CONFIG_KHR) {
      const std::array<EGLint, 5> pbuffer_attribs{EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
      surface = eglCreatePbufferSurface(display, config, pbuffer_attribs.data());
    }
    if (eglMakeCurrent(display, surface, surface, context) != EGL_TRUE) {
      const std::string why = egl_error_name(eglGetError());
      if (surface != EGL_NO_SURFACE) {
        eglDestroySurface(display, surface);
      }
      eglDestroyContext(display, context);
      return give_up("cannot make the context current (" + why + ")");
    }
    std::unique_ptr<OffscreenContext> ctx(new OffscreenContext());
    ctx->egl_->display = display;
    ctx->egl_->context = context;
    ctx->egl_->surface = surface;
    ctx->egl_->terminate = terminate;
    // From here on the destructor cleans up.
    const int gl_version = epoxy_gl_version();
    if (epoxy_is_desktop_gl() == 0 || gl_version < 33) {
      last_error = std::string("EGL (") + name + " display): got OpenGL " +
                   std::to_string(gl_version / 10) + "." + std::to_string(gl_version % 10) +
                   ", need desktop OpenGL 3.3 core";
      return nullptr;
    }
    return ctx;
  };

  std::unique_ptr<OffscreenContext> ctx;
  // 1. Mesa's surfaceless platform: no X11, Wayland or DRM device needed (llvmpipe works).
  if (platform_base && has_extension(client_ext, "EGL_MESA_platform_surfaceless")) {
    ctx = attempt(eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY,
                                           platform_attribs),
                  "surfaceless", true);
  }
  // 2. A GPU through EGL_EXT_platform_device (e.g. NVIDIA's driver, which has no surfaceless).
  if (!ctx && platform_base && has_extension(client_ext, "EGL_EXT_platform_device") &&
      has_extension(client_ext, "EGL_EXT_device_enumeration")) {
    std::array<EGLDeviceEXT, 8> devices{};
    EGLint n = 0;
    if (eglQueryDevicesEXT(EGLint(devices.size()), devices.data(), &n) == EGL_TRUE) {
      for (EGLint i = 0; i < n && !ctx; ++i) {
        ctx = attempt(eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[std::size_t(i)],
                                               platform_attribs),
                      "device", true);
      }
    }
  }
  // 3. Whatever the implementation calls its default display.
  if (!ctx) {
    ctx = attempt(eglGetDisplay(EGL_DEFAULT_DISPLAY), "default", false);
  }
  if (!ctx) {
    if (!any_display) {
      return core::Error{"EGL: no display available (is Mesa's libegl-mesa0 installed?)"};
    }
    return core::Error{last_error};
  }
  if (core::Status st = ctx->allocate(width, height); !st.ok()) {
    return st.error();
  }
  return ctx;
}

OffscreenContext::~OffscreenContext() {
  if (egl_->context != EGL_NO_CONTEXT) {
    // Put back another EGL context that the caller had current (e.g. a window's).
    const EGLContext prev_context = eglGetCurrentContext();
    const EGLDisplay prev_display = eglGetCurrentDisplay();
    const EGLSurface prev_draw = eglGetCurrentSurface(EGL_DRAW);
    const EGLSurface prev_read = eglGetCurrentSurface(EGL_READ);
    eglMakeCurrent(egl_->display, egl_->surface, egl_->surface, egl_->context);
    release_framebuffers();
    if (prev_context != EGL_NO_CONTEXT && prev_context != egl_->context) {
      eglMakeCurrent(prev_display, prev_draw, prev_read, prev_context);
    } else {
      eglMakeCurrent(egl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }
    if (egl_->surface != EGL_NO_SURFACE) {
      eglDestroySurface(egl_->display, egl_->surface);
    }
    eglDestroyContext(egl_->display, egl_->context);
  }
  if (egl_->terminate) {
    eglTerminate(egl_->display);
  }
}

void OffscreenContext::bind() {
  if (eglGetCurrentContext() != egl_->context) {
    eglMakeCurrent(egl_->display, egl_->surface, egl_->surface, egl_->context);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
  glViewport(0, 0, width_, height_);
}

core::Status OffscreenContext::resize(int width, int height) {
  if (width < 1 || height < 1 || width > kMaxSize || height > kMaxSize) {
    return size_error(width, height);
  }
  if (eglGetCurrentContext() != egl_->context) {
    eglMakeCurrent(egl_->display, egl_->surface, egl_->surface, egl_->context);
  }
  if (width == width_ && height == height_) {
    bind();
    return {};
  }
  const int old_w = width_, old_h = height_;
  core::Status st = allocate(width, height);
  if (!st.ok() && old_w > 0) {
    (void)allocate(old_w, old_h);  // worked before, so it works again
  }
  return st;
}

void OffscreenContext::release_framebuffers() {
  if (msaa_fbo_ != 0) {
    glDeleteFramebuffers(1, &msaa_fbo_);
  }
  if (resolve_fbo_ != 0) {
    glDeleteFramebuffers(1, &resolve_fbo_);
  }
  if (msaa_rb_ != 0) {
    glDeleteRenderbuffers(1, &msaa_rb_);
  }
  if (resolve_rb_ != 0) {
    glDeleteRenderbuffers(1, &resolve_rb_);
  }
  msaa_fbo_ = resolve_fbo_ = msaa_rb_ = resolve_rb_ = 0;
}

core::Status OffscreenContext::allocate(int width, int height) {
  release_framebuffers();
  while (glGetError() != GL_NO_ERROR) {
  }
  GLint max_rb = 0, max_samples = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_rb);
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  if (width > max_rb || height > max_rb) {
    return core::Error{"offscreen GL: framebuffer " + std::to_string(width) + "x" +
                       std::to_string(height) + " exceeds GL_MAX_RENDERBUFFER_SIZE " +
                       std::to_string(max_rb)};
  }
  samples_ = std::clamp(int(max_samples), 1, kSamples);

  glGenRenderbuffers(1, &msaa_rb_);
  glBindRenderbuffer(GL_RENDERBUFFER, msaa_rb_);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_RGBA8, width, height);
  glGenFramebuffers(1, &msaa_fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa_rb_);
  const GLenum msaa_status = glCheckFramebufferStatus(GL_FRAMEBUFFER);

  glGenRenderbuffers(1, &resolve_rb_);
  glBindRenderbuffer(GL_RENDERBUFFER, resolve_rb_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  glGenFramebuffers(1, &resolve_fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_rb_);
  const GLenum resolve_status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  glBindRenderbuffer(GL_RENDERBUFFER, 0);

  const GLenum err = glGetError();
  if (msaa_status != GL_FRAMEBUFFER_COMPLETE || resolve_status != GL_FRAMEBUFFER_COMPLETE ||
      err != GL_NO_ERROR) {
    release_framebuffers();
    width_ = height_ = 0;
    return core::Error{"offscreen GL: cannot allocate a " + std::to_string(width) + "x" +
                       std::to_string(height) + " framebuffer (status 0x" +
                       std::to_string(msaa_status) + ", GL error " + std::to_string(err) + ")"};
  }
  width_ = width;
  height_ = height;
  glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
  glViewport(0, 0, width_, height_);
  return {};
}

std::string OffscreenContext::renderer_name() const {
  const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return s != nullptr ? std::string(s) : std::string("unknown");
}

void OffscreenContext::read_rgba(std::vector<std::uint8_t>& out) {
  if (eglGetCurrentContext() != egl_->context) {
    eglMakeCurrent(egl_->display, egl_->surface, egl_->surface, egl_->context);
  }
  const std::size_t row = std::size_t(width_) * 4;
  out.resize(row * std::size_t(height_));
  glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo_);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
  glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glPixelStorei(GL_PACK_ROW_LENGTH, 0);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, out.data());
  // GL's origin is the bottom-left corner: flip to top row first.
  row_scratch_.resize(row);
  for (int y = 0; y < height_ / 2; ++y) {
    std::uint8_t* a = out.data() + std::size_t(y) * row;
    std::uint8_t* b = out.data() + std::size_t(height_ - 1 - y) * row;
    std::memcpy(row_scratch_.data(), a, row);
    std::memcpy(a, b, row);
    std::memcpy(b, row_scratch_.data(), row);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
}

}  // namespace flowsculpt::render
