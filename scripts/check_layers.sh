#!/usr/bin/env bash
# The layers of docs/ARCHITECTURE.md, checked (issue [W2 3/8]): arrows point down only.
#   core → sph2d, sketch3d (engines) → session → input, io, render (siblings) → apps
# Each library under src/ may include headers and link libraries only of the layers below it
# (and itself); input, io and render do not use each other. Reads the #include lines of every
# file and the target_link_libraries lines of every CMakeLists.txt under src/.
set -u
root="$(cd "$(dirname "$0")/.." && pwd)"
declare -A allowed=(
  [core]="core"
  [sph2d]="core sph2d"
  [sketch3d]="core sketch3d"
  [session]="core sph2d sketch3d session"
  [input]="core sph2d sketch3d session input"
  [io]="core sph2d sketch3d session io"
  [render]="core sph2d sketch3d session render"
)
status=0
for layer in "${!allowed[@]}"; do
  dir="$root/src/$layer"
  [ -d "$dir" ] || continue
  ok=" ${allowed[$layer]} "
  # Includes of project headers: "layer/...".
  while IFS= read -r hit; do
    file="${hit%%:*}"; rest="${hit#*:}"; line="${rest%%:*}"; text="${rest#*:}"
    used="$(sed -E 's/.*#include "([a-z_0-9]+)\/.*/\1/' <<<"$text")"
    [ -d "$root/src/$used" ] || continue  # not a project layer (e.g. a system folder)
    if [[ "$ok" != *" $used "* ]]; then
      echo "${file#$root/}:$line: $layer includes $used (allowed: ${allowed[$layer]})"
      status=1
    fi
  done < <(grep -rnE '^\s*#\s*include "[a-z_0-9]+/' "$dir" --include='*.cpp' --include='*.hpp' --include='*.h')
  # Links: flowsculpt_<layer> names in target_link_libraries.
  while IFS= read -r hit; do
    file="${hit%%:*}"; rest="${hit#*:}"; line="${rest%%:*}"; text="${rest#*:}"
    for lib in $(grep -oE 'flowsculpt_[a-z_0-9]+' <<<"$text" | sed 's/flowsculpt_//'); do
      # a library named after a sub-folder (input's leap, audio...) belongs to its layer
      owner="$lib"
      [ -d "$root/src/$lib" ] || owner="$(cd "$root/src" && for d in */; do [ -d "$d$lib" ] && echo "${d%/}"; done | head -1)"
      [ -n "$owner" ] || continue
      if [[ "$ok" != *" $owner "* ]]; then
        echo "${file#$root/}:$line: $layer links flowsculpt_$lib ($owner; allowed: ${allowed[$layer]})"
        status=1
      fi
    done
  done < <(grep -rn 'flowsculpt_' "$dir" --include=CMakeLists.txt | grep -v 'add_library')
done
[ $status -eq 0 ] && echo "layers: every include and link points down"
exit $status
