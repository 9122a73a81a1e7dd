add_library(flowsculpt_render STATIC gl_context_egl.cpp splat_renderer.cpp
  orbit_camera.cpp billboard_renderer.cpp gl_program.cpp water_renderer.cpp look_renderer.cpp)
target_link_libraries(flowsculpt_render PUBLIC flowsculpt_core PRIVATE PkgConfig::EPOXY PkgConfig::EGL)
