find_package(GTest REQUIRED)
include(GoogleTest)

# Every tests/test_*.cpp is its own test program, linked against all libraries.
file(GLOB FLOWSCULPT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${FLOWSCULPT_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE $<TARGET_NAME_IF_EXISTS:flowsculpt_audio> $<TARGET_NAME_IF_EXISTS:flowsculpt_input>
                        $<TARGET_NAME_IF_EXISTS:flowsculpt_leap_ws>
                        $<TARGET_NAME_IF_EXISTS:flowsculpt_leap>
                        $<TARGET_NAME_IF_EXISTS:flowsculpt_session>
                        $<TARGET_NAME_IF_EXISTS:flowsculpt_sketch3d> flowsculpt_io flowsculpt_render flowsculpt_sph2d
                        flowsculpt_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    FLOWSCULPT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    FLOWSCULPT_SHARED_DATA_DIR="${CMAKE_SOURCE_DIR}/../shared/data"
    FLOWSCULPT_CLI="$<TARGET_FILE:flowsculpt>"
    FLOWSCULPT_STUDIO="$<TARGET_FILE:flowsculpt-studio>"
    FLOWSCULPT_STUDIO_ASAN="$<$<TARGET_EXISTS:flowsculpt-studio-asan>:$<TARGET_FILE:flowsculpt-studio-asan>>")
  add_dependencies(${name} flowsculpt flowsculpt-studio)
  if(TARGET flowsculpt-studio-asan)
    add_dependencies(${name} flowsculpt-studio-asan)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

# Every equation of both seeds is cited with its token where it is implemented (issue [W2 3/8]).
add_test(NAME Citations.EveryEquationOfBothSeedsIsCited
         COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check_citations.sh)
