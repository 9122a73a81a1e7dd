add_library(flowsculpt_input STATIC gesture_table.cpp gamepad.cpp)
target_link_libraries(flowsculpt_input PUBLIC flowsculpt_core)
add_subdirectory(audio)
add_subdirectory(leap_ws)
