# session/: timestamped Commands — their fields and checks, recording, replay, undo. Knows no
# file format (io/command_stream reads and writes streams and session files).
add_library(flowsculpt_session STATIC commands.cpp param_set.cpp player.cpp history.cpp)
target_link_libraries(flowsculpt_session PUBLIC flowsculpt_core flowsculpt_sph2d flowsculpt_sketch3d)
