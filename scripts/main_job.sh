#!/usr/bin/env bash
# Set-up if needed, build (release), then the main job: the article's single-tablet figures
# (Figs. 8, 9, 10, 11, 13) and one default trajectory, outputs under out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release
for scene in default fig09 fig10 fig11 fig13 fig08; do
  ./build/release/vibrocoat run "data/scenes/$scene.toml"
done
echo "figures: out/fig08/sweep.png out/fig09/compare.png out/fig10/compare.png out/fig11/compare.png out/fig13/compare.png out/default/trajectory.png"
