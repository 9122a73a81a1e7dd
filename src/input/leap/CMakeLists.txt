# Leap Motion (protocol v6) frames, finger states from joint positions, canvas / sketch mapping.
if(NOT TARGET nlohmann_json::nlohmann_json)
  find_package(nlohmann_json 3.10 REQUIRED)
endif()
add_library(flowsculpt_leap STATIC frame.cpp recording.cpp fingers.cpp tracker.cpp agreement.cpp)
target_link_libraries(flowsculpt_leap PUBLIC flowsculpt_input flowsculpt_core
                      PRIVATE nlohmann_json::nlohmann_json)
