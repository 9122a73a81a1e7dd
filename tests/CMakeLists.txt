find_package(GTest REQUIRED)
include(GoogleTest)

add_subdirectory(support)

# flowsculpt_test(NAME LIBS lib... [RUNS app...]): tests/NAME.cpp as its own test program,
# linked only with the libraries it tests (they bring what they need through their own PUBLIC
# dependencies, so a library that uses another without declaring it fails to link here) and
# the test-support libraries it uses. RUNS names the apps the test starts: they are built first.
set(FLOWSCULPT_DECLARED_TESTS "")
function(flowsculpt_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "LIBS;RUNS")
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${arg_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    FLOWSCULPT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    FLOWSCULPT_SHARED_DATA_DIR="${CMAKE_SOURCE_DIR}/../shared/data"
    FLOWSCULPT_CLI="$<TARGET_FILE:flowsculpt>"
    FLOWSCULPT_STUDIO="$<TARGET_FILE:flowsculpt-studio>"
    FLOWSCULPT_STUDIO_ASAN="$<$<TARGET_EXISTS:flowsculpt-studio-asan>:$<TARGET_FILE:flowsculpt-studio-asan>>")
  foreach(app ${arg_RUNS})
    if(TARGET ${app})
      add_dependencies(${name} ${app})
    endif()
  endforeach()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  set(FLOWSCULPT_DECLARED_TESTS ${FLOWSCULPT_DECLARED_TESTS} ${name} PARENT_SCOPE)
endfunction()

# core
flowsculpt_test(test_triple_buffer LIBS flowsculpt_core)
flowsculpt_test(test_view_frame LIBS flowsculpt_core)
# engines
flowsculpt_test(test_sph2d LIBS flowsculpt_sph2d)
flowsculpt_test(test_shape_metrics LIBS flowsculpt_sph2d)
flowsculpt_test(test_viscosity LIBS flowsculpt_sph2d flowsculpt_io)
flowsculpt_test(test_noise LIBS flowsculpt_sketch3d flowsculpt_test_support)
flowsculpt_test(test_sketch_engine LIBS flowsculpt_sketch3d flowsculpt_test_support)
flowsculpt_test(test_brush LIBS flowsculpt_sketch3d flowsculpt_test_support_sketch3d)
# session
flowsculpt_test(test_command_stream LIBS flowsculpt_io flowsculpt_session flowsculpt_test_support)
flowsculpt_test(test_history LIBS flowsculpt_io flowsculpt_session flowsculpt_sph2d flowsculpt_sketch3d
                flowsculpt_test_support_sph2d flowsculpt_test_support_sketch3d)
flowsculpt_test(test_sketch LIBS flowsculpt_session flowsculpt_sketch3d
                flowsculpt_test_support_sketch3d)
flowsculpt_test(test_sketch_colour LIBS flowsculpt_session flowsculpt_sketch3d
                flowsculpt_test_support_sketch3d)
flowsculpt_test(test_shape LIBS flowsculpt_session flowsculpt_io flowsculpt_sph2d
                flowsculpt_test_support_session flowsculpt_test_support_sph2d)
flowsculpt_test(test_emit LIBS flowsculpt_session flowsculpt_io flowsculpt_sph2d flowsculpt_sketch3d
                flowsculpt_test_support_session flowsculpt_test_support_sph2d)
# input
flowsculpt_test(test_gamepad LIBS flowsculpt_input)
flowsculpt_test(test_gestures LIBS flowsculpt_input flowsculpt_test_support)
flowsculpt_test(test_blow LIBS flowsculpt_audio flowsculpt_io flowsculpt_session flowsculpt_test_support
                RUNS flowsculpt)
flowsculpt_test(test_blow_corpus LIBS flowsculpt_audio flowsculpt_test_support RUNS flowsculpt)
flowsculpt_test(test_leap_ws LIBS flowsculpt_leap_ws)
flowsculpt_test(test_leap LIBS flowsculpt_leap flowsculpt_leap_ws flowsculpt_io
                flowsculpt_test_support flowsculpt_test_support_leap RUNS flowsculpt)
# the thumb rule (issue 18): agreement before / after, rotation, scale and confidence
flowsculpt_test(test_leap_thumb LIBS flowsculpt_leap flowsculpt_test_support_leap RUNS flowsculpt)
flowsculpt_test(test_two_hands LIBS flowsculpt_leap flowsculpt_input flowsculpt_session flowsculpt_io
                flowsculpt_sph2d flowsculpt_sketch3d flowsculpt_test_support_leap
                flowsculpt_test_support_session flowsculpt_test_support_sph2d
                flowsculpt_test_support_sketch3d)
flowsculpt_test(test_symmetry LIBS flowsculpt_session flowsculpt_io flowsculpt_sph2d flowsculpt_sketch3d
                flowsculpt_test_support_session flowsculpt_test_support_sph2d
                flowsculpt_test_support_sketch3d)
flowsculpt_test(test_leap_gestures LIBS flowsculpt_leap flowsculpt_input flowsculpt_session
                flowsculpt_sph2d flowsculpt_sketch3d flowsculpt_test_support_leap
                flowsculpt_test_support_session flowsculpt_test_support_sph2d)
# io
flowsculpt_test(test_scene_json LIBS flowsculpt_io flowsculpt_test_support)
flowsculpt_test(test_sketch_scene LIBS flowsculpt_io flowsculpt_test_support)
flowsculpt_test(test_preset LIBS flowsculpt_io flowsculpt_sketch3d flowsculpt_test_support
                flowsculpt_test_support_sketch3d)
flowsculpt_test(test_export LIBS flowsculpt_io flowsculpt_sketch3d flowsculpt_test_support)
flowsculpt_test(test_user_export LIBS flowsculpt_io flowsculpt_test_support)
# render (test_render also checks the PNG and MP4 writers of io, and reads ffprobe's JSON)
flowsculpt_test(test_render LIBS flowsculpt_render flowsculpt_io nlohmann_json::nlohmann_json
                flowsculpt_test_support flowsculpt_test_support_io)
flowsculpt_test(test_render3d LIBS flowsculpt_render flowsculpt_test_support
                flowsculpt_test_support_io)
# alpha output and backgrounds: both renderers, io's PNG/image/scene readers, the CLI
flowsculpt_test(test_alpha LIBS flowsculpt_render flowsculpt_io flowsculpt_test_support
                RUNS flowsculpt)
# the 2D looks (stripes, dye, water): goldens through io's PNG, and `render --look`
# (and draws a background of its own with GL: epoxy)
flowsculpt_test(test_render_looks LIBS flowsculpt_render flowsculpt_io flowsculpt_test_support
                flowsculpt_test_support_io PkgConfig::EPOXY RUNS flowsculpt)
# apps
# install: cmake --install and the CPack .deb of the build tree (io: where the data is found)
flowsculpt_test(test_install LIBS flowsculpt_io flowsculpt_test_support RUNS flowsculpt flowsculpt-studio)
target_compile_definitions(test_install PRIVATE FLOWSCULPT_BUILD_DIR="${CMAKE_BINARY_DIR}")
# The parameter tables and every consumer of them (files, "set", --set, the studio's sliders).
flowsculpt_test(test_params LIBS flowsculpt_io flowsculpt_session flowsculpt_sph2d flowsculpt_sketch3d
                flowsculpt_studio_params)
flowsculpt_test(test_cli LIBS flowsculpt_test_support RUNS flowsculpt)
# The studio tooltips' tiny runs (apps/studio/tip_runs.hpp), headless.
flowsculpt_test(test_tip_runs LIBS flowsculpt_studio_tips)
flowsculpt_test(test_studio LIBS flowsculpt_io flowsculpt_leap_ws flowsculpt_session
                flowsculpt_sketch3d flowsculpt_sph2d flowsculpt_test_support
                flowsculpt_test_support_leap
                RUNS flowsculpt-studio flowsculpt-studio-asan)

# Every tests/test_*.cpp is declared above, with the libraries it tests.
file(GLOB FLOWSCULPT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${FLOWSCULPT_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  if(NOT name IN_LIST FLOWSCULPT_DECLARED_TESTS)
    message(FATAL_ERROR "tests/${name}.cpp is not declared in tests/CMakeLists.txt "
                        "(flowsculpt_test(${name} LIBS ...))")
  endif()
endforeach()

# The layers of docs/ARCHITECTURE.md: every include and link under src/ points down (issue
# [W2 3/8]); and no function body outside tests is over 150 lines.
add_test(NAME Layers.EveryIncludeAndLinkPointsDown
         COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check_layers.sh)
add_test(NAME Code.NoFunctionOver150Lines
         COMMAND python3 ${CMAKE_SOURCE_DIR}/scripts/function_lengths.py --limit 150
                 ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/apps)
# Every equation of both seeds is cited with its token where it is implemented (issue [W2 3/8]).
add_test(NAME Citations.EveryEquationOfBothSeedsIsCited
         COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check_citations.sh)
