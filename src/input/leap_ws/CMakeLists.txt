# input/leap_ws/: the live Leap Motion / Ultraleap WebSocket v6 client and a test server
# (docs/leap-websocket.md). Boost.Beast (header-only, Debian libboost-dev) stays out of the
# public headers.
find_package(Boost 1.74 REQUIRED GLOBAL)
find_package(Threads REQUIRED GLOBAL)
find_package(nlohmann_json 3.10 REQUIRED GLOBAL)

add_library(flowsculpt_leap_ws STATIC ws_url.cpp leap_ws_client.cpp test_ws_server.cpp)
target_link_libraries(flowsculpt_leap_ws PUBLIC flowsculpt_core Threads::Threads
                      PRIVATE Boost::headers nlohmann_json::nlohmann_json)
# Asio without the deprecated interfaces; no Boost.System library is needed with 1.74.
target_compile_definitions(flowsculpt_leap_ws PRIVATE BOOST_ASIO_NO_DEPRECATED)
