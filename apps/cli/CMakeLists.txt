add_executable(flowsculpt main.cpp frame_sink.cpp render_cmd.cpp render_sketch.cpp bench_cmd.cpp bench_render.cpp bench_render3d.cpp blow_cmd.cpp blow_live.cpp blow_calibrate.cpp
               hands_cmd.cpp progress.cpp soak_cmd.cpp)
target_include_directories(flowsculpt PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(flowsculpt PRIVATE flowsculpt_audio flowsculpt_leap flowsculpt_leap_ws flowsculpt_session flowsculpt_io
                      flowsculpt_render flowsculpt_sph2d
                      flowsculpt_core CLI11::CLI11)
target_compile_definitions(flowsculpt PRIVATE FLOWSCULPT_VERSION="${PROJECT_VERSION}")
