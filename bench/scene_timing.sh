#!/usr/bin/env bash
# Wall and CPU time of `kirchhoff scene` on the example scenes, outputs included (the files are
# written to a temporary folder): the 100-strand patch (examples/scenes/patch_100.json) and the
# 10,000-strand head (generated here by examples/scenes/make_scenes.py: 2.8 MB, not committed).
# Prints the median of RUNS runs of each (default 5) and the load average before and after: on a
# shared machine the wall time is only as good as the cores the other jobs leave.
# Usage: bench/scene_timing.sh [BUILD_DIR] [RUNS] [THREADS]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
runs=${2:-5}
threads=${3:-2}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 "$here/examples/scenes/make_scenes.py" head --strands 10000 --out "$work/head_10000.json"
median() { sort -g | awk '{a[NR] = $1} END {print (NR % 2 ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2)}'; }
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
for scene in "$here/examples/scenes/patch_100.json" "$work/head_10000.json"; do
  : > "$work/times"
  for _ in $(seq "$runs"); do
    /usr/bin/time -f "%e %U %S" -a -o "$work/times" "$build/kirchhoff" scene "$scene" --out "$work/out" \
      --threads "$threads" > /dev/null
  done
  printf '%s: median of %d runs, %d threads: wall %s s, user %s s, sys %s s\n' "$(basename "$scene")" "$runs" \
    "$threads" "$(cut -d' ' -f1 "$work/times" | median)" "$(cut -d' ' -f2 "$work/times" | median)" \
    "$(cut -d' ' -f3 "$work/times" | median)"
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
