# Helpers shared by the tests, one static library per layer of src/ that they need, so that a
# test linking a helper gets only the libraries it tests (each library below links its layer).
# Tests include them as "support/<file>.hpp" (namespace flowsculpt::test).

# Core-level: folders and files, running programs, reader-test text, Command builders, pixels.
add_library(flowsculpt_test_support STATIC files.cpp process.cpp text.cpp commands.cpp pixels.cpp)
target_include_directories(flowsculpt_test_support PUBLIC ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(flowsculpt_test_support PUBLIC flowsculpt_core GTest::gtest)
target_compile_definitions(flowsculpt_test_support PRIVATE
  FLOWSCULPT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  FLOWSCULPT_CLI="$<TARGET_FILE:flowsculpt>")

# io: golden images (PNG) of the render tests.
add_library(flowsculpt_test_support_io STATIC golden.cpp)
target_link_libraries(flowsculpt_test_support_io PUBLIC flowsculpt_test_support flowsculpt_io)
target_compile_definitions(flowsculpt_test_support_io PRIVATE
  FLOWSCULPT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# sph2d: the weightless box and canvas scenes.
add_library(flowsculpt_test_support_sph2d STATIC canvas.cpp)
target_link_libraries(flowsculpt_test_support_sph2d PUBLIC flowsculpt_test_support flowsculpt_sph2d)

# sketch3d: small sketches and straight brush strokes.
add_library(flowsculpt_test_support_sketch3d STATIC sketch.cpp)
target_link_libraries(flowsculpt_test_support_sketch3d PUBLIC flowsculpt_test_support
                      flowsculpt_sketch3d)

# session: playing a stream into the shape engine.
add_library(flowsculpt_test_support_session STATIC play.cpp)
target_link_libraries(flowsculpt_test_support_session PUBLIC flowsculpt_test_support
                      flowsculpt_session flowsculpt_sph2d)

# input/leap: synthetic Leap frames from hand poses; agreement with the recordings' labels.
add_library(flowsculpt_test_support_leap STATIC leap_poses.cpp leap_agreement.cpp)
target_link_libraries(flowsculpt_test_support_leap PUBLIC flowsculpt_test_support flowsculpt_leap)
