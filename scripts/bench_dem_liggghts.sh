#!/usr/bin/env bash
# Throughput of dem_lite against LIGGGHTS (Debian package `liggghts`) on the same scene: 800
# equal-volume spheres (9.424 mm, 1210 kg/m^3) in the 96-plate drum (R 0.1 m, 50 mm, periodic
# axis) rocking about the rim pivot (a/R 0.03, Fr 3), Hertz contacts with history (Coulomb)
# friction, tablet-tablet e 0.575 / mu 0.2, tablet-wall e 0.8 / mu 0.9, dt 2e-6 s, the same
# initial positions and velocities (dem_lite's seeded insertion), the same number of steps.
#
# usage: scripts/bench_dem_liggghts.sh [OUT_DIR] [STEPS] [THREADS] [MODE]
#   defaults: out/bench_liggghts 50000 1 spheres. Needs `vibrocoat` (VIBROCOAT_BIN or
#   build/release) and `liggghts` (apt-get install liggghts; mpirun for THREADS > 1). LIGGGHTS is
#   a benchmark dependency only: CI does not install it.
# MODE multisphere: the Table I tablet as LIGGGHTS multisphere clumps (fix particletemplate/
#   multisphere + fix multisphere) of 7 and 19 spheres in the same drum, laws and dt (the clump
#   geometry and its missing volume fraction: clump_<n>.txt and clumps.csv; see below). 800 clumps
#   are poured, 80 every 5000 steps (random orientation, 1.5 m/s down), into the drum's upper
#   half, settle at rest (30000 steps), then the drum rocks (Fr 3, a/R 0.03) for STEPS timed steps
#   ("Loop time" of that run alone). Writes OUT_DIR/multisphere.csv (clump spheres, missing volume, tablet-steps/s).
#   Compare with dem_lite's biconvex tablets on the settled, vibrating bed: BM_dem_800_biconvex_*
#   in bench/bench_dem.cpp.
# Writes OUT_DIR/bench.csv: engine,threads,particles,steps,loop_seconds,cpu_seconds,
#   particle_steps_per_second (by loop wall time: dem_lite's stepping loop, LIGGGHTS' "Loop time"),
#   particle_steps_per_cpu_second (by the process's user+sys time: robust when the machine is
#   shared, but it includes set-up).
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-out/bench_liggghts}
STEPS=${2:-50000}
THREADS=${3:-1}
MODE=${4:-spheres}
BIN=${VIBROCOAT_BIN:-build/release/vibrocoat}
PY=/usr/bin/python3
# Sleeping (not spinning) OpenMP waits: on a shared machine a spinning thread steals the core
# the other thread needs at every barrier. Set OMP_WAIT_POLICY=active on a quiet machine.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
DT=2e-6
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
T_END=$($PY -c "print($STEPS * $DT)")
# The 96-plate drum (R, L) as an STL mesh for fix mesh/surface: OUT/drum.stl.
drum_stl() {
  $PY - "$1" "$2" "$3" <<'PYEOF'
import math, sys
out, R, L = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
N = 96
rv = R / math.cos(math.pi / N)
with open(f"{out}/drum.stl", "w") as f:
    f.write("solid drum\n")
    for k in range(N):
        p0, p1 = (2 * math.pi * k / N - math.pi / N), (2 * math.pi * k / N + math.pi / N)
        A = (R + rv * math.sin(p0), -rv * math.cos(p0))
        B = (R + rv * math.sin(p1), -rv * math.cos(p1))
        for tri in ((A, 0, B, 0, B, L), (A, 0, B, L, A, L)):
            f.write("facet normal 0 0 0\nouter loop\n")
            for j in range(3):
                f.write(f"vertex {tri[2*j][0]} {tri[2*j][1]} {tri[2*j+1]}\n")
            f.write("endloop\nendfacet\n")
    f.write("endsolid drum\n")
PYEOF
}
# The input's header and its contact laws, step, gravity and drum mesh, shared by both modes:
# OUT/header.in, OUT/laws.in (G: g).
laws_in() {
  cat > "$1/header.in" <<EOF
atom_style granular
atom_modify map array
boundary f f p
newton off
communicate single vel yes
units si
EOF
  cat > "$1/laws.in" <<EOF
fix m1 all property/global youngsModulus peratomtype 1e9 1e9
fix m2 all property/global poissonsRatio peratomtype 0.3 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.575 0.8 0.8 0.8
fix m4 all property/global coefficientFriction peratomtypepair 2 0.2 0.9 0.9 0.9
pair_style gran model hertz tangential history
pair_coeff * *
timestep $DT
fix gravi all gravity $2 vector 0.0 -1.0 0.0
fix cad all mesh/surface file $1/drum.stl type 2
fix walls all wall/gran model hertz tangential history mesh n_meshes 1 meshes cad
EOF
}
if [ "$MODE" = multisphere ]; then
  # Clumps: a centre sphere and rings of equal spheres in the tablet's mid-plane, each sphere the
  # largest inscribed at its centre (none protrudes: contacts never reach outside the tablet);
  # ring radii chosen on a grid to cover the most volume (Monte Carlo, fixed seed).
  $PY - "$OUT" <<'PYEOF'
import math, random, sys
out = sys.argv[1]
rb, hb, hc = 11.16e-3 / 2, 3.47e-3 / 2, 1.0e-3   # Table I
Rc = (rb * rb + hc * hc) / (2 * hc); d = Rc - hb - hc
V = math.pi * rb * rb * 2 * hb + 2 * math.pi * hc * hc * (3 * Rc - hc) / 3
def inscribed(rho): return min(rb - rho, Rc - math.hypot(rho, d))
def clump(rings):
    s = [(0.0, 0.0, 0.0, inscribed(0.0))]
    for cnt, rho in rings:
        r = inscribed(rho)
        s += [(rho * math.cos(2 * math.pi * k / cnt), rho * math.sin(2 * math.pi * k / cnt), 0.0, r) for k in range(cnt)]
    return s
rng = random.Random(7)
pts = []
while len(pts) < 40000:
    x, y, z = rng.uniform(-rb, rb), rng.uniform(-rb, rb), rng.uniform(-hb - hc, hb + hc)
    if x * x + y * y <= rb * rb and x * x + y * y + (z + d) ** 2 <= Rc * Rc and x * x + y * y + (z - d) ** 2 <= Rc * Rc:
        pts.append((x, y, z))
def covered(s):
    return sum(any((x - a) ** 2 + (y - b) ** 2 + (z - c) ** 2 <= r * r for a, b, c, r in s) for x, y, z in pts) / len(pts)
grid = [0.30 + 0.05 * k for k in range(10)]
designs = {7: max((covered(clump([(6, f * rb)])), [(6, f * rb)]) for f in grid),
           19: max((covered(clump([(6, f1 * rb), (12, f2 * rb)])), [(6, f1 * rb), (12, f2 * rb)])
                   for f1 in grid[:5] for f2 in grid[5:])}
with open(f"{out}/clumps.csv", "w") as f:
    f.write("spheres,ring_radii_m,sphere_radii_m,covered_volume_fraction,missing_volume_fraction\n")
    for n, (cov, rings) in designs.items():
        s = clump(rings)
        with open(f"{out}/clump_{n}.txt", "w") as g:
            g.write("".join(f"{a:.9g} {b:.9g} {c:.9g} {r:.9g}\n" for a, b, c, r in s))
        radii = sorted({round(r, 9) for *_, r in s}, reverse=True)
        f.write(f"{n},{' '.join(f'{rho:.4g}' for _, rho in rings)},{' '.join(f'{r:.4g}' for r in radii)},{cov:.4f},{1 - cov:.4f}\n")
print(open(f"{out}/clumps.csv").read(), end="")
PYEOF
  R=0.1; L=0.05; G=9.81; AR=0.03; FR=3
  drum_stl "$OUT" "$R" "$L"
  laws_in "$OUT" "$G"
  echo "spheres,missing_volume_fraction,particles,steps,loop_seconds,tablet_steps_per_second,omp_wait_policy" > "$OUT/multisphere.csv"
  for NS in 7 19; do
    $PY - "$OUT" "$NS" "$STEPS" "$R" "$L" "$G" "$AR" "$FR" <<'PYEOF'
import math, sys
out, ns, steps = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
R, L, g, aR, Fr = (float(v) for v in sys.argv[4:9])
a = aR * R; omega = math.sqrt(Fr * g / a)
rbound = math.hypot(11.16e-3 / 2, 3.47e-3 / 2)
m = 4 * rbound
# 80 clumps every 5000 steps into the upper half (it cannot hold 800 bounding spheres at once).
pour = """fix ins all insert/rate/region seed 32452867 distributiontemplate pdd1 nparticles 800 particlerate 8000 insert_every 5000 overlapcheck yes all_in yes vel constant 0. -1.5 0. orientation random region top
run 50001
unfix ins
"""
with open(f"{out}/in.clump{ns}", "w") as f:
    f.write(f"""# generated by scripts/bench_dem_liggghts.sh (multisphere)
include {out}/header.in
region domain block {-a - m} {2 * R + a + m} {-R - a - m} {R + a + m} 0 {L} units box
create_box 2 domain
neighbor {0.2 * rbound} bin
neigh_modify delay 0
include {out}/laws.in
fix pts1 all particletemplate/multisphere 15485863 atom_type 1 density constant 1210 nspheres {ns} ntry 1000000 spheres file {out}/clump_{ns}.txt scale 1.0 type 1
fix pdd1 all particledistribution/discrete 32452843 1 pts1 1.0
region cyl cylinder z {R} 0 {R - 1.5 * rbound} {0.5 * rbound} {L - 0.5 * rbound} units box
region half block {R - R} {2 * R} {0.0} {R} 0 {L} units box
region top intersect 2 cyl half
fix ms all multisphere
thermo 10000
thermo_modify lost ignore norm no
{pour}run 30000
fix rock all move/mesh mesh cad riggle origin 0. 0. 0. axis 0. 0. 1. period {2 * math.pi / omega} amplitude {aR * 180 / math.pi}
run {steps}
""")
PYEOF
    ( cd "$OUT" && liggghts -in "in.clump$NS" -log "clump$NS.log" >/dev/null )
    $PY - "$OUT" "$NS" "$STEPS" >> "$OUT/multisphere.csv" <<'PYEOF'
import csv, os, re, sys
out, ns, steps = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
log = open(f"{out}/clump{ns}.log").read()
loop = float(re.findall(r"Loop time of ([0-9.eE+-]+)", log)[-1])
n = int(re.findall(r"([0-9]+) atoms", log)[-1]) // ns  # clumps = spheres / spheres per clump
miss = {int(r["spheres"]): r["missing_volume_fraction"] for r in csv.DictReader(open(f"{out}/clumps.csv"))}[ns]
print(f"{ns},{miss},{n},{steps},{loop:.4f},{n * steps / loop:.4g},{os.environ.get('OMP_WAIT_POLICY', '')}")
PYEOF
  done
  cat "$OUT/multisphere.csv"
  exit 0
fi

# 1. dem_lite (also writes the initial state, snapshot at step 0).
/usr/bin/time -f "%U %S" -o "$OUT/dem_lite.time" "$BIN" dem --wall plates --plates 96 --settle 0 --skip 0 --lag "$T_END" --t-end "$T_END" \
  --threads "$THREADS" --snapshot-interval 1000 --checkpoint-interval 0 --quiet --no-plot \
  --out "$OUT/dem_lite" >/dev/null
DEM_RATE=$($PY -c "import json; s=json.load(open('$OUT/dem_lite/summary.json')); print(s['particle_steps_per_second'], s['wall_seconds'])")

# 2. LIGGGHTS inputs: data file from the snapshot, STL of the 96 plates, the input script.
$PY - "$OUT" <<'PYEOF'
import math, re, sys, json
out = sys.argv[1]
s = json.load(open(f"{out}/dem_lite/summary.json"))
p = s["parameters"]
R, L, aR, Fr, g = (float(p[k]) for k in ("R", "length", "a_over_R", "Fr", "g"))
d, rho = float(p["diameter_used"]), float(p["density"])
a = aR * R
omega = math.sqrt(Fr * g / a)
text = open(f"{out}/dem_lite/snapshots/snapshot_000000000000.vtp").read()
def array(name):
    m = re.search(r'Name="%s"[^>]*>\s*(.*?)</DataArray>' % name, text, re.S)
    return [float(x) for x in m.group(1).split()]
vel = array("velocity")
pts = re.search(r"<Points>\s*<DataArray[^>]*>\s*(.*?)</DataArray>", text, re.S).group(1).split()
pts = [float(x) for x in pts]
n = len(pts) // 3
m = 2 * d
with open(f"{out}/particles.data", "w") as f:
    f.write(f"dem_lite initial state\n\n{n} atoms\n2 atom types\n\n")
    f.write(f"{-a - m} {2 * R + a + m} xlo xhi\n{-R - a - m} {R + a + m} ylo yhi\n0 {L} zlo zhi\n\nAtoms\n\n")
    for i in range(n):
        f.write(f"{i + 1} 1 {d} {rho} {pts[3*i]} {pts[3*i+1]} {pts[3*i+2]}\n")
    f.write("\nVelocities\n\n")
    for i in range(n):
        f.write(f"{i + 1} {vel[3*i]} {vel[3*i+1]} {vel[3*i+2]} 0 0 0\n")
period = 2 * math.pi / omega
amp_deg = aR * 180 / math.pi
with open(f"{out}/in.drum", "w") as f:
    f.write(f"""# generated by scripts/bench_dem_liggghts.sh
include {out}/header.in
read_data {out}/particles.data
neighbor {0.1 * d} bin
neigh_modify delay 0
include {out}/laws.in
fix rock all move/mesh mesh cad riggle origin 0. 0. 0. axis 0. 0. 1. period {period} amplitude {amp_deg}
fix integr all nve/sphere
thermo 10000
thermo_modify lost ignore norm no
""")
PYEOF
drum_stl "$OUT" "$($PY -c "import json; print(json.load(open('$OUT/dem_lite/summary.json'))['parameters']['R'])")" \
  "$($PY -c "import json; print(json.load(open('$OUT/dem_lite/summary.json'))['parameters']['length'])")"
laws_in "$OUT" "$($PY -c "import json; print(json.load(open('$OUT/dem_lite/summary.json'))['parameters']['g'])")"
echo "run $STEPS" >> "$OUT/in.drum"
cd "$OUT"
if [ "$THREADS" -gt 1 ]; then
  /usr/bin/time -f "%U %S" -o liggghts.time mpirun --allow-run-as-root -np "$THREADS" \
    liggghts -in in.drum -log liggghts.log >/dev/null
else
  /usr/bin/time -f "%U %S" -o liggghts.time liggghts -in in.drum -log liggghts.log >/dev/null
fi
$PY - "$STEPS" "$THREADS" <<'PYEOF'
import json, os, re, sys
steps, threads = int(sys.argv[1]), int(sys.argv[2])
s = json.load(open("dem_lite/summary.json"))
n = s["particles"]
cpu = lambda f: sum(float(x) for x in open(f).read().split()[-2:])
loop = float(re.search(r"Loop time of ([0-9.eE+-]+)", open("liggghts.log").read()).group(1))
rows = [("dem_lite", s["wall_seconds"], cpu("dem_lite.time")), ("liggghts", loop, cpu("liggghts.time"))]
with open("bench.csv", "w") as f:
    f.write("engine,threads,particles,steps,loop_seconds,cpu_seconds,particle_steps_per_second,"
            "particle_steps_per_cpu_second,omp_wait_policy\n")
    for name, wall, c in rows:
        f.write(f"{name},{threads},{n},{steps},{wall:.4f},{c:.3f},{n * steps / wall:.4g},"
                f"{n * steps / c:.4g},{os.environ.get('OMP_WAIT_POLICY', '')}\n")
print(open("bench.csv").read(), end="")
print(f"dem_lite / LIGGGHTS: {rows[1][1] / rows[0][1]:.2f} x (loop wall time), "
      f"{rows[1][2] / rows[0][2]:.2f} x (CPU time)")
PYEOF
