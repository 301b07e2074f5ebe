#!/usr/bin/env bash
# Makes the README's basin and continuation pictures (docs/basins/, docs/continuation/) from the
# commands the README gives beside them, with build/kirchhoff. The precision study's picture
# comes with its CSV files from the README's `kirchhoff precision ... --out docs/precision/paper_L10`.
# Usage: scripts/make-readme-pictures.sh (after the build; about 2 s)
set -euo pipefail
cd "$(dirname "$0")/.."
kirchhoff=build/kirchhoff
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p docs/basins docs/continuation

for L in 10 20 30; do
  grid=(examples/paper_L$L.json --vary M3=-2:2,P=-2:2 --grid 15x15)
  "$kirchhoff" basin "${grid[@]}" --stages simplex,ceres --out "$work/L${L}_local" > /dev/null
  "$kirchhoff" basin "${grid[@]}" --stages simplex,ceres,continuation,restarts --deflate 4 --branches \
    --out "$work/L${L}_default" > /dev/null
  cp "$work/L${L}_local/basin.png" "docs/basins/L${L}_local.png"
  cp "$work/L${L}_default/basin.png" "docs/basins/L${L}_default.png"
  cp "$work/L${L}_default/gallery.png" "docs/basins/L${L}_gallery.png"
done

"$kirchhoff" continue examples/paper_L20_positive.json --param length --to 100 --at 30,40,50,60,80 \
  --precision 256 --out "$work/branch" > /dev/null
cp "$work/branch/branch.png" docs/continuation/positive_L20_to_100_256bits.png
# Exit 1 by design: past the fold the branch turns back up and never reaches --to 5 (README).
"$kirchhoff" continue examples/paper_L20_positive.json --param length --to 5 --at 12,20 --out "$work/fold" > /dev/null || true
cp "$work/fold/branch.png" docs/continuation/fold_L20_down.png
echo "wrote docs/basins/L{10,20,30}_{local,default,gallery}.png, docs/continuation/{positive_L20_to_100_256bits,fold_L20_down}.png"
