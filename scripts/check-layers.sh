#!/usr/bin/env bash
# The layers, checked: folders are layers and dependencies point down only,
#   library (kirchhoff_lib, kirchhoff_binary128) < formats (kirchhoff_formats)
#   < drivers (kirchhoff_ensembles, kirchhoff_precision, kirchhoff_bench_cases)
#   < program (kirchhoff_cli) < everything else of the build (tests, fuzz targets, benchmarks).
# From the build's own target graph (cmake --graphviz): no target links one of a higher layer.
# Also: no path that climbs out of a folder ("../") in the library and the layers' sources, whose
# headers are reached only through their targets' include directories.
# Usage: scripts/check-layers.sh [BUILD_DIR]   (default: build, configured; it is reconfigured)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
[ -f "$build/CMakeCache.txt" ] || { echo "check-layers: $build is not a configured build tree" >&2; exit 2; }
status=0

# The graph of the project's own targets: imported and external libraries left out.
graph=$(mktemp -d)
options="$build/CMakeGraphVizOptions.cmake"
trap 'rm -rf "$graph" "$options"' EXIT
cat > "$options" <<'EOF'
set(GRAPHVIZ_EXTERNAL_LIBS FALSE)
set(GRAPHVIZ_GENERATE_PER_TARGET FALSE)
set(GRAPHVIZ_GENERATE_DEPENDERS FALSE)
EOF
cmake --graphviz="$graph/targets.dot" "$build" > "$graph/cmake.log" || { cat "$graph/cmake.log" >&2; exit 2; }

# Each target's layer; a target not named here sits on top (4).
python3 - "$graph/targets.dot" <<'EOF' || status=1
import re, sys
layers = {"kirchhoff_lib": 0, "kirchhoff_binary128": 0,
          "kirchhoff_formats": 1,
          "kirchhoff_ensembles": 2, "kirchhoff_precision": 2, "kirchhoff_bench_cases": 2,
          "kirchhoff_cli": 3}
names = ["library", "formats", "drivers", "program", "tests, fuzz, benchmarks"]
text = open(sys.argv[1]).read()
label = dict(re.findall(r'"(node\d+)"\s*\[\s*label\s*=\s*"([^"\\]+)', text))
edges = re.findall(r'"(node\d+)"\s*->\s*"(node\d+)"', text)
if "kirchhoff_lib" not in label.values():  # the graph was not read: nothing would be checked
    print("check-layers: no kirchhoff_lib in", sys.argv[1])
    sys.exit(1)
bad = 0
for source, target in edges:
    a, b = label[source], label[target]
    la, lb = layers.get(a, 4), layers.get(b, 4)
    if lb > la:
        print(f"upward dependency: {a} ({names[la]}) links {b} ({names[lb]})")
        bad = 1
sys.exit(bad)
EOF

if grep -rn '\.\./' include src formats ensembles precision bench/cases cli 2>/dev/null; then
  echo "a path out of its folder (above)"
  status=1
fi
exit "$status"
