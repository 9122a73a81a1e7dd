add_library(flowsculpt_io STATIC xdg.cpp user_export.cpp background_json.cpp scene_json.cpp
            sketch_scene.cpp png.cpp video.cpp preset_json.cpp point_export.cpp command_stream.cpp autosave.cpp
            data_dir.cpp)
target_link_libraries(flowsculpt_io PUBLIC flowsculpt_sph2d flowsculpt_sketch3d flowsculpt_session
                      PRIVATE PkgConfig::LIBAV)
target_include_directories(flowsculpt_io PRIVATE ${STB_INCLUDE_DIR})
# data_dir.cpp: the source tree is the shipped data of a program run inside this build tree.
set_source_files_properties(data_dir.cpp PROPERTIES COMPILE_DEFINITIONS
  "FLOWSCULPT_SOURCE_DIR=\"${CMAKE_SOURCE_DIR}\";FLOWSCULPT_BUILD_DIR=\"${CMAKE_BINARY_DIR}\"")
