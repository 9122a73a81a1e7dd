# session/: timestamped Commands — the stream file format (JSON lines), recording and replay.
# GLOBAL so that the imported target is visible wherever flowsculpt_session is linked (a
# static library carries its PRIVATE link dependencies to its users).
find_package(nlohmann_json 3.10 REQUIRED GLOBAL)

add_library(flowsculpt_session STATIC command_stream.cpp player.cpp history.cpp)
target_link_libraries(flowsculpt_session PUBLIC flowsculpt_core flowsculpt_sketch3d flowsculpt_io
                      PRIVATE nlohmann_json::nlohmann_json)

# Player and History drive the 2D ShapeEngine directly: sph2d is declared, not only reached
# through io.
target_link_libraries(flowsculpt_session PUBLIC flowsculpt_sph2d)
