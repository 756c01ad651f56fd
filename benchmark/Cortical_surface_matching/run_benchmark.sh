#!/bin/sh
# Cortical surface matching on real cortical surfaces (the manual's "Evaluation" section).
#   run_benchmark.sh [BUILD_DIR]        (default: build; needs BUILD_DIR/bin/match_cortex)
# Data: $CORTEX_DATA (default /work/shared/data/cortex); skipped (exit 0) when absent.
# Generated surfaces and the tool's outputs go to $CORTEX_WORK (default a fresh temporary folder),
# not into the repository. Writes results/cortex.json, doc/Cortical_surface_matching/benchmark_tables.md
# and, with matplotlib, the pictures in doc/Cortical_surface_matching/.
# Runs one matching at a time. RUNS="E1 E2 geometry speed" selects groups, E1_AMPLITUDES="2 5 8"
# the warps of E1; APPEND=1 adds them to an earlier run's CORTEX_WORK (the report then covers both).
# MATCH_CORTEX_FLAGS are added to every run (to compare settings against the defaults).
set -u
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${1:-$root/build}
tool=$build/bin/match_cortex
data=${CORTEX_DATA:-/work/shared/data/cortex}
runs=${RUNS:-"E1 E2 geometry speed"}
if [ ! -d "$data/off" ]; then
  echo "run_benchmark.sh: no cortical data at $data: skipped"
  exit 0
fi
if [ ! -x "$tool" ]; then
  echo "run_benchmark.sh: $tool is missing (cmake --build $build --target match_cortex)" >&2
  exit 1
fi
work=${CORTEX_WORK:-$(mktemp -d /tmp/cortex_benchmark.XXXXXX)}
mkdir -p "$work"
manifest=$work/manifest.tsv
[ "${APPEND:-0}" = 1 ] || : > "$manifest"
# a Python 3 with matplotlib if there is one (pictures), else any (no pictures)
python=${PYTHON:-python3}
for p in python3 /usr/bin/python3; do
  if $p -c 'import matplotlib' 2>/dev/null; then python=${PYTHON:-$p}; break; fi
done
py="$python $here/make_report.py"
off=$data/off
echo "run_benchmark.sh: outputs in $work"

# run NAME KIND TEMPLATE_GEOMETRY_OFF SUBJECT_GEOMETRY_OFF TLABELS SLABELS HELD_OUT NOTE -- match_cortex arguments
run() {
  name=$1 kind=$2 tgeo=$3 sgeo=$4 tlab=$5 slab=$6 held_out=$7 note=$8
  shift 9
  load=$(cut -d' ' -f1 /proc/loadavg)
  echo "== $name (load $load): match_cortex $* ${MATCH_CORTEX_FLAGS:-}"
  # shellcheck disable=SC2086
  if "$tool" "$@" ${MATCH_CORTEX_FLAGS:-} -o "$work/$name.off" --report "$work/$name.json" --quiet > "$work/$name.log" 2>&1; then
    grep -v '^ ' "$work/$name.log" | grep -i warn | head -5
  else
    echo "   failed (exit $?), see $work/$name.log"; tail -3 "$work/$name.log"
    rm -f "$work/$name.json"
  fi
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$name" "$kind" "$tgeo" "$sgeo" "$tlab" "$slab" "$held_out" "$load" "$note" >> "$manifest"
}

fsa5_white=$data/fsaverage5/white_left.gii.gz
fsa5_pial=$data/fsaverage5/pial_left.gii.gz
fsa5_lab=$off/fsaverage5_lh.aparc.txt
# central sulcus (precentral:postcentral both banks) constrained; four other sulci held out
curves=24:22,22:24
held=30:15,29:8,28:27,5:21

for group in $runs; do
  case $group in
  E1)
    for a in ${E1_AMPLITUDES:-2 5 8}; do
      $py warp "$off/fsaverage_lh_white_fs4era.off" "$work/fsaverage_white_warp$a.off" $a $a
      run E1_warp$a E1 "$off/fsaverage5_lh_white.off" "$work/fsaverage_white_warp$a.off" "" "" "" "warp=$a" -- \
        "$fsa5_white" "$work/fsaverage_white_warp$a.off"
    done ;;
  E2)
    $py midthickness "$off/fsaverage5_lh_white.off" "$off/fsaverage5_lh_pial.off" "$work/fsaverage5_midthickness.off"
    onavg=$data/onavg/onavg_ico32_lh_pial_aparc.mz3
    onavg_lab=$off/onavg_ico32_lh.aparc.txt
    hcp=$data/hcp_s1200_fsLR32k/S1200_midthickness_32k_lh.gii
    hcp_lab=$off/hcp_s1200_lh.aparc.txt
    mid=$work/fsaverage5_midthickness.off
    for pair in onavg hcp; do
      if [ $pair = onavg ]; then t=$fsa5_pial tg=$off/fsaverage5_lh_pial.off s=$onavg sg=$off/onavg_ico32_lh_pial.off sl=$onavg_lab
      else t=$mid tg=$mid s=$hcp sg=$off/hcp_s1200_lh_midthickness_32k.off sl=$hcp_lab; fi
      common="$t $s --template-labels $fsa5_lab --subject-labels $sl"
      run E2_${pair}_default E2 "$tg" "$sg" "$fsa5_lab" "$sl" "$held" "" -- $common --transfer "$work/E2_${pair}_default.labels.txt"
      run E2_${pair}_no_flatten E2 "$tg" "$sg" "$fsa5_lab" "$sl" "$held" "--no-flatten" -- $common --no-flatten
      run E2_${pair}_curves E2 "$tg" "$sg" "$fsa5_lab" "$sl" "$held" "--curves-from-labels $curves" -- $common --curves-from-labels $curves
    done ;;
  geometry)
    run geometry_icbm152 geometry "" "" "" "" "" "" -- "$fsa5_pial" "$data/icbm152_brainnet/BrainMesh_ICBM152.lh.mz3"
    # the left hemisphere (vertices 0..40961) of the whole-brain MNI .obj
    run geometry_civet_lh geometry "" "" "" "" "" "" -- "$fsa5_pial" "$data/civet_brainbrowser/brain-surface.obj.gz" \
      --first-vertices 40962 ;;
  speed)
    [ -f "$work/fsaverage_white_warp5.off" ] || $py warp "$off/fsaverage_lh_white_fs4era.off" "$work/fsaverage_white_warp5.off" 5 5
    run speed_fsaverage_164k speed "$off/fsaverage_lh_white_fs4era.off" "$work/fsaverage_white_warp5.off" "" "" "" "warp=5" -- \
      "$off/fsaverage_lh_white_fs4era.off" "$work/fsaverage_white_warp5.off" ;;
  esac
done

$py report "$manifest" "$work" "$here/results/cortex.json" "$root/doc/Cortical_surface_matching/benchmark_tables.md" \
  "$root/doc/Cortical_surface_matching"
echo "run_benchmark.sh: wrote $here/results/cortex.json and doc/Cortical_surface_matching/benchmark_tables.md"
