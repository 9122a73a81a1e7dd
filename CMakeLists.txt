cmake_minimum_required(VERSION 3.25)
project(flowsculpt VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(FLOWSCULPT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FLOWSCULPT_TESTS "Build the tests" ON)
option(FLOWSCULPT_FUZZ "Build the libFuzzer targets (clang: the libraries instrumented for coverage)" OFF)

# Floating point is settled once, here: no fast-math, no contraction into FMA. Together with
# fixed-order reductions this makes runs bit-identical across thread counts and ISA clones.
add_compile_options(-ffp-contract=off -fno-fast-math -fno-math-errno -Wall -Wextra -Wpedantic -Wno-psabi)
if(FLOWSCULPT_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FLOWSCULPT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(OpenMP REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)

add_subdirectory(src/core)
add_subdirectory(src/sph2d)
add_subdirectory(src/io)
# Layers added by later issues; each folder brings its own CMakeLists.txt.
foreach(layer sketch3d session input)
  if(EXISTS ${CMAKE_SOURCE_DIR}/src/${layer}/CMakeLists.txt)
    add_subdirectory(src/${layer})
  endif()
endforeach()
add_subdirectory(src/render)
add_subdirectory(apps/cli)
add_subdirectory(apps/studio)

# cmake --install and the .deb (CPack): programs, data, desktop entry, icon.
include(cmake/install.cmake)

if(FLOWSCULPT_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FLOWSCULPT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
