# The desktop studio: one GLFW window, OpenGL 3.3 core (libepoxy), Dear ImGui (Debian's
# libimgui-dev 1.86 ships the GLFW and OpenGL3 backends inside libimgui.a). Thin: input →
# Commands, panels, drawing; the engines run on their own threads (sim_runner).
find_package(Threads REQUIRED)
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
# imgui.pc brings libstb (its font rasterizer and rect packer) along.
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
# Pen pressure: XInput 2 raw events on the studio's own X connection (pen_tablet.cpp).
pkg_check_modules(XI REQUIRED IMPORTED_TARGET xi x11)
find_path(IMGUI_BACKENDS_DIR imgui_impl_glfw.h PATH_SUFFIXES imgui/backends REQUIRED)

# The panel's view of the parameter tables without ImGui (param_panel.hpp), for test_params.
add_library(flowsculpt_studio_params STATIC param_spec.cpp)
target_include_directories(flowsculpt_studio_params PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(flowsculpt_studio_params PUBLIC flowsculpt_core)

# The tiny runs behind the visual tooltips (tip_runs.hpp), without GL or ImGui, for test_tip_runs.
add_library(flowsculpt_studio_tips STATIC tip_runs.cpp)
target_include_directories(flowsculpt_studio_tips PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(flowsculpt_studio_tips PUBLIC flowsculpt_session flowsculpt_sketch3d flowsculpt_sph2d flowsculpt_core)

set(FLOWSCULPT_STUDIO_SOURCES main.cpp studio.cpp app_modes.cpp app_input.cpp app_ui.cpp window.cpp param_panel.cpp shape_mode.cpp
    sketch_mode.cpp pie_menu.cpp export.cpp hands.cpp pen_tablet.cpp controls.cpp settings.cpp app_settings.cpp
    symmetry_ui.cpp modulation_panel.cpp colour_panel.cpp palette.cpp tip_preview.cpp)
add_executable(flowsculpt-studio ${FLOWSCULPT_STUDIO_SOURCES})
target_include_directories(flowsculpt-studio PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${IMGUI_BACKENDS_DIR})
target_link_libraries(flowsculpt-studio PRIVATE flowsculpt_studio_params flowsculpt_studio_tips flowsculpt_session flowsculpt_audio flowsculpt_leap flowsculpt_leap_ws flowsculpt_input flowsculpt_sketch3d flowsculpt_io flowsculpt_render
                      flowsculpt_sph2d flowsculpt_core PkgConfig::IMGUI PkgConfig::GLFW PkgConfig::EPOXY PkgConfig::XI
                      CLI11::CLI11 Threads::Threads ${CMAKE_DL_LIBS})
target_compile_definitions(flowsculpt-studio PRIVATE FLOWSCULPT_VERSION="${PROJECT_VERSION}")

# The same studio built with AddressSanitizer + UBSan (its own code instrumented, the libraries
# as they are): test_studio runs a scripted session in it and checks a clean, leak-free exit.
option(FLOWSCULPT_STUDIO_ASAN "also build flowsculpt-studio-asan for the leak test" ON)
if(FLOWSCULPT_STUDIO_ASAN AND NOT FLOWSCULPT_SANITIZE)
  add_executable(flowsculpt-studio-asan ${FLOWSCULPT_STUDIO_SOURCES})
  get_target_property(_studio_includes flowsculpt-studio INCLUDE_DIRECTORIES)
  get_target_property(_studio_libs flowsculpt-studio LINK_LIBRARIES)
  get_target_property(_studio_defs flowsculpt-studio COMPILE_DEFINITIONS)
  target_include_directories(flowsculpt-studio-asan PRIVATE ${_studio_includes})
  target_link_libraries(flowsculpt-studio-asan PRIVATE ${_studio_libs})
  target_compile_definitions(flowsculpt-studio-asan PRIVATE ${_studio_defs})
  target_compile_options(flowsculpt-studio-asan PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer -O1 -g)
  target_link_options(flowsculpt-studio-asan PRIVATE -fsanitize=address,undefined)
endif()
