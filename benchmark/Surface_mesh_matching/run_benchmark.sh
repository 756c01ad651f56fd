#!/usr/bin/env bash
# Builds and runs the matching benchmark: every case, prior and distance with the levels chosen
# by size, plus the scaling run (results/priors.json); single level against coarse to fine with
# the articulated prior at three iteration budgets, with the 28K-vertex man pair
# (results/levels.json); label-free matching (results/label_free.json, results/automatic_parts.json); then the tables and the plot in
# doc/Surface_mesh_matching/.
# Usage: run_benchmark.sh [BUILD_DIR]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${1:-$root/build}"
cmake --build "$build" --target bench_matching -j "${JOBS:-2}"
mkdir -p "$here/results" "$root/doc/Surface_mesh_matching"
"$build/bin/bench_matching" -o "$here/results/priors.json"
"$build/bin/bench_matching" -o "$here/results/levels.json" --cases armadillo,armadillo-strong,man,camel,man-28k \
  --priors articulated --distances hausdorff --levels 1,0 --budgets 50,100,300 --no-peer --no-scaling
# label-free matching: the spectral start alone and from it, against the plain start (the
# articulated prior with the bends' labels beside them as the reference)
"$build/bin/bench_matching" -o "$here/results/label_free.json" \
  --cases armadillo,armadillo-strong,man,man-strong,camel,hand,bear \
  --priors rigid,isometric,articulated --inits plain,spectral --distances hausdorff --no-peer --no-scaling
# the default: the articulated prior on the parts of the spectral start's motion (results/automatic_parts.json)
"$build/bin/bench_matching" -o "$here/results/automatic_parts.json" \
  --cases armadillo,armadillo-strong,man,man-strong,camel,hand,bear \
  --priors articulated-auto --inits spectral --distances hausdorff --no-peer --no-scaling
# one explicit iteration against the size, with and without the neighbourhood limit (results/scaling.json)
"$build/bin/bench_matching" -o "$here/results/scaling.json" --cases none --neighbourhood-limits 0,16
python3 "$here/make_report.py" "$here/results/priors.json" "$here/results/levels.json" \
  "$root/doc/Surface_mesh_matching/benchmark_tables.md" "$root/doc/Surface_mesh_matching/time_vs_vertices.png" \
  "$here/results/scaling.json"
echo "wrote $here/results/{priors,levels}.json and doc/Surface_mesh_matching/benchmark_tables.md, time_vs_vertices.png"
