#!/usr/bin/env bash
# Set-up if needed, build (release), then the main job, outputs under out/: the article's
# single-tablet figures (Figs. 8, 9, 10, 11, 13) and one default trajectory; the bifurcation
# analysis (period doubling of the drum model over Fr 1-8 and its boundary in (a/R, Fr)); and a
# short DEM cross-check (the single tablet against 300 DEM spheres at Fr 3 and 5, ~25 CPU-s).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release
for scene in default fig09 fig10 fig11 fig13 fig08; do
  ./build/release/vibrocoat run "data/scenes/$scene.toml"
done
./build/release/vibrocoat bifurcation --out out/bifurcation
./build/release/vibrocoat run data/scenes/crosscheck_quick.toml --out out/crosscheck_quick
echo "figures: out/fig08/sweep.png out/fig09/compare.png out/fig10/compare.png out/fig11/compare.png out/fig13/compare.png out/default/trajectory.png out/bifurcation/orbit_diagram.png out/bifurcation/branches.png out/crosscheck_quick/crosscheck.png"
