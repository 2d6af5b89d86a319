// Sanitizer builds only (cmake/TakoModules.cmake adds this file to every test program when
// TAKO_SANITIZE is on): keeps Mesa's GL libraries loaded for the whole process.
//
// SDL loads the GL driver when a test opens a window and unloads it when the test closes
// it. Mesa allocates process-lifetime state (driconf strings, the llvmpipe screen) that it
// holds in the driver's own globals; once the driver is unloaded those pointers are gone,
// and LeakSanitizer's exit check reports every such block as a direct leak from an
// "<unknown module>", about 2300 of them a GL test, none with a Tako frame on its stack.
// Loading the libraries here first with RTLD_NODELETE keeps them, and their globals, in
// memory, so the check sees that memory as reachable and still reports every leak of ours
// (and any the driver makes while it is loaded and no longer points to).

#include <dlfcn.h>

#include <initializer_list>

namespace {

struct GlDriverResident {
  GlDriverResident() {
    // The GL vendor-neutral front ends, Mesa's GLX/EGL back ends and its software driver
    // (Debian 12's paths). A library that is absent is simply not kept.
    for (const char* library : {"libGLdispatch.so.0", "libGL.so.1", "libGLX.so.0", "libEGL.so.1", "libGLX_mesa.so.0",
                                "libEGL_mesa.so.0", "libglapi.so.0", "libgbm.so.1", "libLLVM-15.so.1",
                                "/usr/lib/x86_64-linux-gnu/dri/swrast_dri.so"})
      dlopen(library, RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
  }
};

const GlDriverResident kGlDriverResident;

}  // namespace
