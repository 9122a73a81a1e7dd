add_library(flowsculpt_render STATIC gl_context_egl.cpp splat_renderer.cpp background.cpp
  orbit_camera.cpp billboard_renderer.cpp billboard_shaders.cpp ground.cpp gl_program.cpp
  water_renderer.cpp look_renderer.cpp)
target_link_libraries(flowsculpt_render PUBLIC flowsculpt_core PRIVATE PkgConfig::EPOXY PkgConfig::EGL)
