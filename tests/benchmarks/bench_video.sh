#!/usr/bin/env bash
# The video goal of docs/benchmarks.md, timed as whole processes: a whole
# `cotransport run` with video of paper-2 over 200 s (1280x720, 30 fps,
# speed 10: 601 frames) against the MuJoCo 2.2 program that renders,
# reads back and encodes the same number of frames
# (tests/benchmarks/bench_mujoco_render.cpp), and against the same run with
# GStreamer hidden (OpenCV's FFmpeg writer, the fallback). The three
# alternate, so a busy machine slows each alike; the ratios are per round.
#
#   tests/benchmarks/bench_video.sh [ROUNDS]    (default 3; Release build in build/)
set -euo pipefail
rounds=${1:-3}
root=$(cd "$(dirname "$0")/../.." && pwd)
bin=$root/build/cotransport
mujoco=$root/build/tests/render/bench_mujoco_render
frames=601
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sed 's/"duration": 120.0/"duration": 200.0/' "$root/assets/scenarios/paper-2-box-4-asymmetric.json" >"$work/paper-2.json"
grep -q '"duration": 200.0' "$work/paper-2.json" || { echo "bench_video.sh: could not set the duration" >&2; exit 1; }
mkdir -p "$work/no-plugins"

measure() {  # runs "$@" quietly; prints frames/s and CPU ms per frame (user + system, all threads)
  /usr/bin/time -f '%e %U %S' -o "$work/time" "$@" >/dev/null 2>"$work/stderr" || { cat "$work/stderr" >&2; exit 1; }
  read -r wall user system <"$work/time"
  echo "$(echo "$frames / $wall" | bc -l) $(echo "1000 * ($user + $system) / $frames" | bc -l)"
}

printf '%-6s %22s %22s %22s %11s %11s\n' round "run: fps, CPU ms/frame" "fallback: fps, CPU" "mujoco: fps, CPU" \
  run/mujoco fallb/mujoco
for round in $(seq "$rounds"); do
  read -r run_fps run_cpu < <(measure "$bin" run "$work/paper-2.json" --out "$work/run")
  read -r fallback_fps fallback_cpu < <(measure env GST_PLUGIN_SYSTEM_PATH_1_0="$work/no-plugins" \
    GST_PLUGIN_PATH_1_0="$work/no-plugins" GST_REGISTRY_1_0="$work/no-plugins/registry.bin" \
    "$bin" run "$work/paper-2.json" --out "$work/fallback")
  read -r mujoco_fps mujoco_cpu < <(measure "$mujoco" "$work/mujoco.mp4" "$frames")
  printf '%-6s %12.1f %9.1f %12.1f %9.1f %12.1f %9.1f %11.2f %11.2f\n' "$round" "$run_fps" "$run_cpu" \
    "$fallback_fps" "$fallback_cpu" "$mujoco_fps" "$mujoco_cpu" "$(echo "$run_fps / $mujoco_fps" | bc -l)" \
    "$(echo "$fallback_fps / $mujoco_fps" | bc -l)"
done
for video in run/paper-2-box-4-asymmetric.mp4 fallback/paper-2-box-4-asymmetric.mp4 mujoco.mp4; do
  printf '%s: %s frames, %s bytes, x264 %s\n' "$video" \
    "$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 "$work/$video")" \
    "$(stat -c %s "$work/$video")" "$(grep -a -o -m1 'subme=[0-9]' "$work/$video" || true)"
done
