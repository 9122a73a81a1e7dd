add_library(flowsculpt_input STATIC gesture_table.cpp)
target_link_libraries(flowsculpt_input PUBLIC flowsculpt_core)

add_subdirectory(leap_ws)
