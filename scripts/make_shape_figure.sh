#!/bin/sh
# Renders the shape streams on scenes/heart.json and composes docs/images/heart.png (seed 000
# fig. 9 as rendered: the pool, (a) the heart drawn, (c) the ball where the scaling is narrowest,
# (d) the heart again, with the control particles shown in a second row) and
# docs/images/shapes.png (the last frames of the star, the S and the ring).
# Run from the repository root after building: sh scripts/make_shape_figure.sh [build dir]
set -eu
bin="${1:-build/release}/apps/cli/flowsculpt"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
for s in heart star s ring; do
  "$bin" render scenes/heart.json --commands "scenes/$s.jsonl" --out "$tmp/$s" >/dev/null
done
"$bin" render scenes/heart.json --commands scenes/heart.jsonl --show-controls --out "$tmp/dots" >/dev/null
tile='crop=600:600:180:180,scale=300:300'
# frames: 0 (t = 0), 129 (4.3 s: shaped, before the lasso), 180 (6.0 s: narrowest), 329 (the end)
ffmpeg -loglevel error -y \
  -i "$tmp/heart/frame_00000.png" -i "$tmp/heart/frame_00129.png" -i "$tmp/heart/frame_00180.png" \
  -i "$tmp/heart/frame_00329.png" -i "$tmp/dots/frame_00000.png" -i "$tmp/dots/frame_00129.png" \
  -i "$tmp/dots/frame_00180.png" -i "$tmp/dots/frame_00329.png" \
  -filter_complex "[0]$tile[a];[1]$tile[b];[2]$tile[c];[3]$tile[d];[4]$tile[e];[5]$tile[f];[6]$tile[g];[7]$tile[h];[a][b][c][d]hstack=4[top];[e][f][g][h]hstack=4[bottom];[top][bottom]vstack=2" \
  docs/images/heart.png
ffmpeg -loglevel error -y \
  -i "$tmp/star/frame_00329.png" -i "$tmp/s/frame_00329.png" -i "$tmp/ring/frame_00329.png" \
  -filter_complex "[0]$tile[a];[1]crop=700:700:130:130,scale=300:300[b];[2]$tile[c];[a][b][c]hstack=3" \
  docs/images/shapes.png
echo "wrote docs/images/heart.png and docs/images/shapes.png"
