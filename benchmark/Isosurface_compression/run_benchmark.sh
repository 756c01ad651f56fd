#!/usr/bin/env bash
# Builds and runs the isosurface-compression benchmark (this codec vs Draco vs xz), writing
# results/results.json here and the table and plot into doc/Isosurface_compression/; then the
# time-varying one (frame by frame vs motion prediction), results/sequences.json and
# doc/Isosurface_compression/time_varying_table.md, time_varying_rate_distortion.png; then the
# motion models, results/motion_models.json and doc/Isosurface_compression/motion_models_table.md; then 0 .. 3 B-frames, results/b_frames.json and
# doc/Isosurface_compression/b_frames_table.md; then one B-frame with affine leaves against
# translations only, results/b_frame_motion.json and doc/Isosurface_compression/b_frame_motion_table.md.
# Usage: run_benchmark.sh [BUILD_DIR] [--quick]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${1:-$root/build}"
shift || true
cmake --build "$build" --target benchmark_isosurface_compression -j "${JOBS:-2}"
mkdir -p "$here/results" "$root/doc/Isosurface_compression"
"$build/bin/benchmark_isosurface_compression" -o "$here/results/results.json" "$@"
python3 "$here/make_report.py" "$here/results/results.json" \
  "$root/doc/Isosurface_compression/benchmark_table.md" \
  "$root/doc/Isosurface_compression/rate_distortion.png"
"$build/bin/benchmark_isosurface_compression" --sequences -o "$here/results/sequences.json" "$@"
python3 "$here/make_report.py" "$here/results/sequences.json" \
  "$root/doc/Isosurface_compression/time_varying_table.md" \
  "$root/doc/Isosurface_compression/time_varying_rate_distortion.png"
# The motion models on the deforming metaballs and the Enright frames (the manual's table).
"$build/bin/benchmark_isosurface_compression" --motion-models -o "$here/results/motion_models.json"
python3 "$here/make_report.py" "$here/results/motion_models.json" "$root/doc/Isosurface_compression/motion_models_table.md"
# B-frames on the generated sequences at 129^3, 9 frames (the manual's B-frame table).
"$build/bin/benchmark_isosurface_compression" --b-frames --frames 9 -o "$here/results/b_frames.json"
python3 "$here/make_report.py" "$here/results/b_frames.json" "$root/doc/Isosurface_compression/b_frames_table.md"
# One B-frame, affine leaves against translations, on the deforming metaballs and the Enright frames.
"$build/bin/benchmark_isosurface_compression" --b-frame-motion -o "$here/results/b_frame_motion.json"
python3 "$here/make_report.py" "$here/results/b_frame_motion.json" "$root/doc/Isosurface_compression/b_frame_motion_table.md"
echo "wrote $here/results/{results,sequences,motion_models,b_frames,b_frame_motion}.json and doc/Isosurface_compression/ tables and plots"
