"""work_precision.png: CPU time per 0.5 s trajectory against the error in the final psi, log-log,
one line per backend (and method), one panel per reference scene.
usage: plot_work_precision.py work_precision.csv out.png"""
import sys
from collections import defaultdict

from plot_common import plt, read_csv

FLOOR = 1e-16  # errors at or below round-off are drawn here
rows = [r for r in read_csv(sys.argv[1]) if r["status"] in ("ok", "event_sequence_differs")]
scenes = list(dict.fromkeys(r["scene"] for r in rows))
style = {"cvode adams": "o-", "cvode bdf": "s-", "odeint dopri5": "^-",
         "euler semi_implicit": "v-", "analytic closed_form": "*"}
cols = 2
nrows = (len(scenes) + cols - 1) // cols
fig, axes = plt.subplots(nrows, cols, figsize=(11, 4.2 * nrows), squeeze=False)
for ax, scene in zip(axes.flat, scenes):
    lines = defaultdict(list)
    for r in rows:
        if r["scene"] == scene:
            key = f'{r["backend"]} {r["method"]}'
            lines[key].append((max(float(r["err_psi"]), FLOOR),
                               float(r["cpu_seconds_per_run"]) * 1e6, float(r["tolerance"]),
                               r["status"] != "ok"))
    for key, pts in lines.items():
        pts.sort(key=lambda p: p[2], reverse=True)
        ax.loglog([p[0] for p in pts], [p[1] for p in pts], style.get(key, "o-"), label=key,
                  ms=8 if key.startswith("analytic") else 4)
        bad = [p for p in pts if p[3]]
        if bad:
            ax.loglog([p[0] for p in bad], [p[1] for p in bad], "x", color="red", ms=8)
    ax.axvline(1e-6, color="gray", lw=0.6, ls=":")
    ax.set_title(scene.replace("aR", "a/R ").replace("_Fr", ", Fr ").replace("_mu", ", mu "),
                 fontsize=9)
    ax.set_xlabel("error in final psi (rad)")
    ax.set_ylabel("CPU time per 0.5 s trajectory (us, median)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
for ax in list(axes.flat)[len(scenes):]:
    ax.set_visible(False)
fig.suptitle("work-precision (red x: event sequence differs from the reference)", fontsize=10)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120)
