#!/usr/bin/env bash
# Set-up if needed, build (release), then the main job: the article's single-tablet figures
# (Figs. 8, 9, 10, 11, 13), one default trajectory and the bifurcation analysis (period doubling
# of the drum model over Fr 1-8 and its boundary in (a/R, Fr)), outputs under out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release
for scene in default fig09 fig10 fig11 fig13 fig08; do
  ./build/release/vibrocoat run "data/scenes/$scene.toml"
done
./build/release/vibrocoat bifurcation --out out/bifurcation
echo "figures: out/fig08/sweep.png out/fig09/compare.png out/fig10/compare.png out/fig11/compare.png out/fig13/compare.png out/default/trajectory.png out/bifurcation/orbit_diagram.png out/bifurcation/branches.png"
