// Headless EGL context (egl_context.h).
#include "egl_context.h"

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "clouds/error.h"

namespace cloudgpu {

namespace {

bool hasExtension(const char* list, const char* name) {
  if (!list) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

/// A 4.3 core context on an initialised display, made current; null if the display cannot.
EGLContext makeContext(EGLDisplay dpy) {
  if (!eglBindAPI(EGL_OPENGL_API)) return EGL_NO_CONTEXT;
  const EGLint configAttribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (!eglChooseConfig(dpy, configAttribs, &config, 1, &count) || count < 1) {
    // a display without configs can still make a context where EGL_KHR_no_config_context is
    if (!hasExtension(eglQueryString(dpy, EGL_EXTENSIONS), "EGL_KHR_no_config_context")) return EGL_NO_CONTEXT;
    config = nullptr;
  }
  const EGLint ctxAttribs[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 3,
                               EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  EGLContext ctx = eglCreateContext(dpy, config, EGL_NO_CONTEXT, ctxAttribs);
  if (ctx == EGL_NO_CONTEXT) return EGL_NO_CONTEXT;
  if (!eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
    eglDestroyContext(dpy, ctx);
    return EGL_NO_CONTEXT;
  }
  return ctx;
}

}  // namespace

std::string eglErrorText() {
  char b[32];
  std::snprintf(b, sizeof b, "EGL error 0x%04x", unsigned(eglGetError()));
  return b;
}

EglContext::EglContext(int deviceIndex) {
  std::string tried;
  // CLOUDGPU_EGL_DEBUG=1 prints each attempt (a GPU machine whose driver EGL does not find)
  const bool debug = std::getenv("CLOUDGPU_EGL_DEBUG") != nullptr;
  auto attempt = [&](EGLDisplay dpy, const std::string& name) {
    if (dpy == EGL_NO_DISPLAY) {
      tried += " " + name + " (no display: " + eglErrorText() + ")";
      if (debug) std::fprintf(stderr, "cloudgpu: EGL %s: no display\n", name.c_str());
      return false;
    }
    EGLint major = 0, minor = 0;
    if (!eglInitialize(dpy, &major, &minor)) {
      tried += " " + name + " (no eglInitialize: " + eglErrorText() + ")";
      if (debug) std::fprintf(stderr, "cloudgpu: EGL %s: eglInitialize failed\n", name.c_str());
      return false;
    }
    if (debug)
      std::fprintf(stderr, "cloudgpu: EGL %s: EGL %d.%d, vendor %s\n", name.c_str(), major, minor,
                   eglQueryString(dpy, EGL_VENDOR) ? eglQueryString(dpy, EGL_VENDOR) : "?");
    EGLContext ctx = makeContext(dpy);
    if (ctx == EGL_NO_CONTEXT) {
      tried += " " + name + " (no OpenGL 4.3 core context: " + eglErrorText() + ")";
      if (debug) std::fprintf(stderr, "cloudgpu: EGL %s: no 4.3 core context\n", name.c_str());
      eglTerminate(dpy);
      return false;
    }
    display_ = dpy;
    context_ = ctx;
    platform_ = name;
    return true;
  };
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (debug) std::fprintf(stderr, "cloudgpu: EGL client extensions: %s\n", client ? client : "(none)");
  bool done = false;
  if (hasExtension(client, "EGL_EXT_device_enumeration") && hasExtension(client, "EGL_EXT_platform_device")) {
    EGLint n = 0;
    eglQueryDevicesEXT(0, nullptr, &n);
    std::vector<EGLDeviceEXT> devices(size_t(n > 0 ? n : 0));
    if (n > 0) eglQueryDevicesEXT(n, devices.data(), &n);
    if (debug) std::fprintf(stderr, "cloudgpu: EGL lists %d devices\n", int(n));
    if (deviceIndex >= n) throw clouds::Error("--egl-device " + std::to_string(deviceIndex) + ": EGL lists " + std::to_string(n) + " devices");
    for (EGLint i = 0; i < n && !done; ++i) {
      if (deviceIndex >= 0 && i != deviceIndex) continue;
      done = attempt(eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[size_t(i)], nullptr), "device " + std::to_string(i));
    }
  } else if (deviceIndex >= 0) {
    throw clouds::Error("--egl-device: this EGL has no device enumeration (EGL_EXT_device_enumeration)");
  }
  // (the EXT entry point: libepoxy resolves EGL 1.5's core eglGetPlatformDisplay only once a
  // display tells it the version, which no display has done yet here)
  if (!done && deviceIndex < 0 && hasExtension(client, "EGL_MESA_platform_surfaceless") &&
      hasExtension(client, "EGL_EXT_platform_base"))
    done = attempt(eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr), "surfaceless");
  if (!done && deviceIndex < 0) done = attempt(eglGetDisplay(EGL_DEFAULT_DISPLAY), "default");
  if (!done)
    throw clouds::Error("no headless OpenGL 4.3 core context through EGL (tried:" + (tried.empty() ? std::string(" no display") : tried) +
                        "); install Mesa's EGL (libegl-mesa0, libgl1-mesa-dri) or a GPU driver with EGL");
  const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  description_ = std::string(renderer ? renderer : "?") + " (" + (version ? version : "?") + ")";
}

EglContext::~EglContext() {
  if (display_) {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
    eglTerminate(display_);
  }
}

}  // namespace cloudgpu
