add_library(flowsculpt_sph2d STATIC solver.cpp iisph.cpp viscosity.cpp coarse.cpp scene.cpp analysis.cpp params.cpp shape.cpp shape_metrics.cpp)
target_link_libraries(flowsculpt_sph2d PUBLIC flowsculpt_core)
