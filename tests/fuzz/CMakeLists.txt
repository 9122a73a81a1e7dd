# libFuzzer targets, one per parser of untrusted input (the `fuzz` preset: clang, every library
# compiled with -fsanitize=fuzzer-no-link plus ASan/UBSan). tests/fuzz/run.sh runs them.
set(FLOWSCULPT_FUZZERS
  "fuzz_scene_json:flowsculpt_io"
  "fuzz_sketch_scene:flowsculpt_io"
  "fuzz_preset_json:flowsculpt_io"
  "fuzz_command_stream:flowsculpt_io"
  "fuzz_leap_frame:flowsculpt_leap"
  "fuzz_leap_recording:flowsculpt_leap"
  "fuzz_ws_url:flowsculpt_leap_ws"
  "fuzz_sound_file:flowsculpt_audio")
add_custom_target(fuzz)
foreach(entry ${FLOWSCULPT_FUZZERS})
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 lib)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${lib})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz ${name})
endforeach()
