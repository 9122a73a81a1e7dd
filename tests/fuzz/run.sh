#!/usr/bin/env bash
# Runs every libFuzzer target of the `fuzz` preset for SECONDS each (default 20) on a scratch
# copy of its seed corpus, and fails on the first crash, leak, timeout or out-of-memory.
# Usage (from the repository root, after `cmake --preset fuzz && cmake --build --preset fuzz`):
#   tests/fuzz/run.sh [SECONDS] [BUILD_DIR]          e.g. tests/fuzz/run.sh 600 for a long run
#   tests/fuzz/run.sh --runs N [BUILD_DIR]           each target for N executions instead
# Prints one line per target: executions, seconds, corpus size. A failing input is kept in
# BUILD_DIR/fuzz-artifacts/ (make it a corpus file named bad_*.* or ok_*.* with the fix).
set -euo pipefail
cd "$(dirname "$0")/../.."
limit=(-max_total_time="${1:-20}")
what="${1:-20}s"
if [ "${1:-}" = --runs ]; then
  limit=(-runs="$2")
  what="$2 runs"
  shift
fi
build="${2:-build/fuzz}"
src=tests/fuzz
# target:seed folder(s), comma separated
targets=(
  "fuzz_scene_json:corpus"
  "fuzz_sketch_scene:corpus_sketch_scene"
  "fuzz_preset_json:corpus_presets"
  "fuzz_command_stream:corpus_commands"
  "fuzz_leap_frame:corpus_leap_frame"
  "fuzz_leap_recording:corpus_leap_recording,corpus_leap_frame"
  "fuzz_ws_url:corpus_ws_url"
  "fuzz_sound_file:corpus_sound"
)
artifacts="$build/fuzz-artifacts"
mkdir -p "$artifacts"
status=0
for entry in "${targets[@]}"; do
  name="${entry%%:*}"
  seeds="${entry#*:}"
  bin="$build/tests/fuzz/$name"
  if [ ! -x "$bin" ]; then
    echo "fuzz: $bin not built (cmake --preset fuzz && cmake --build --preset fuzz)" >&2
    exit 2
  fi
  work="$build/fuzz-corpus/$name"
  mkdir -p "$work"
  IFS=',' read -ra dirs <<<"$seeds"
  for d in "${dirs[@]}"; do cp -n "$src/$d"/* "$work"/ 2>/dev/null || true; done
  extra=()
  [ "$name" = fuzz_command_stream ] && extra=(-dict="$src/command_stream.dict")
  log="$build/fuzz-$name.log"
  start=$(date +%s)
  if "$bin" "${limit[@]}" -max_len=65536 -rss_limit_mb=2048 -timeout=10 \
      -print_final_stats=1 -artifact_prefix="$artifacts/$name-" "${extra[@]}" "$work" >"$log" 2>&1; then
    runs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
    printf 'fuzz: %-22s %12s runs in %4ds (%s), corpus %d files: ok\n' "$name" "$runs" \
      "$(( $(date +%s) - start ))" "$what" "$(ls "$work" | wc -l)"
  else
    echo "fuzz: $name FAILED; last lines of $log:" >&2
    tail -n 30 "$log" >&2
    status=1
  fi
done
exit $status
