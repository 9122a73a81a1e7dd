add_library(flowsculpt_core STATIC atomic_file.cpp command.cpp grid.cpp hash.cpp json_reader.cpp param_table.cpp
            polygon.cpp symmetry.cpp view_frame.cpp)
target_include_directories(flowsculpt_core PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(flowsculpt_core PUBLIC OpenMP::OpenMP_CXX)
