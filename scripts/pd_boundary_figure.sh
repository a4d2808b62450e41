#!/usr/bin/env bash
# The period-doubling boundary of the single tablet's period-1 orbit (psi* = 0, e = 0): in
# (a/R, Fr) over a/R 0.01-0.05 for mu = inf (`stick`), mu 0.4 and mu 0.9, and in
# (mu, Fr) over mu 0.05-2 at a/R 0.03. Each curve is one `vibrocoat bifurcation` run (its
# two-parameter continuation of {P(x) - x = 0, det(DP + I) = 0}, solved at each value, and the
# one-parameter location beside it); the curves are joined into one CSV and drawn.
#
# usage: scripts/pd_boundary_figure.sh [OUT_DIR]
#   default out/pd_boundary; needs `vibrocoat` (VIBROCOAT_BIN or build/release). Writes
#   data/bifurcation/pd_boundary.csv and data/figures/pd_boundary.png (about 25 CPU-s).
# (`limit` has no curve: its period-1 branch from Fr 2 ends at a jump, Fr 3.604 at a/R 0.03,
# before any period doubling.)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="${VIBROCOAT_BIN:-$root/build/release/vibrocoat}"
out="${1:-$root/out/pd_boundary}"
mkdir -p "$out"
# The analysis part of each run is kept minimal (Fr 2-2.2, 2 grid values): only the boundary is used.
common=(bifurcation --from 2 --to 2.2 --grid-points 2 --threads 1 --no-plot)
a_over_r=(--boundary-from 0.01 --boundary-to 0.05 --boundary-points 17)
run() {
  local name="$1"; shift
  echo "== $name: vibrocoat ${common[*]} $*"
  nice "$bin" "${common[@]}" "$@" --out "$out/$name" > "$out/$name.log"
}
run stick "${a_over_r[@]}"
# The finite-mu curves are the article's rule (`kept`, pinned: the committed CSV was made with it);
# both rules in (mu, Fr): scripts/plot_pd_boundary_mu.py (docs/bifurcation.md).
run mu0.4 --mu 0.4 --impact-friction kept "${a_over_r[@]}"
run mu0.9 --mu 0.9 --impact-friction kept "${a_over_r[@]}"
run by_mu --mu 0.4 --impact-friction kept --boundary-param mu --boundary-from 0.05 --boundary-to 2 --boundary-points 14
"${PYTHON:-/usr/bin/python3}" "$root/scripts/plot_pd_boundary.py" "$out" "$root/data/bifurcation/pd_boundary.csv" \
  "$root/data/figures/pd_boundary.png"
