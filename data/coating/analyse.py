"""The coating study's analysis (docs/coating.md): for each case directory of data/coating/
(written by data/coating/run_pieces.sh), the direct CoV_inter(t) and the renewal prediction
(Eq. 2) at the same t with 95 % percentile-bootstrap intervals over tablets, on one log-log
plot per case; the number of passes per tablet from which they agree; CoV at a 30 min and a 2 h
batch by the renewal theory; residence- and cycle-time distributions.

usage: /usr/bin/python3 data/coating/analyse.py OUT_DIR CASE_DIR [CASE_DIR ...]

Method (a second implementation of coating/renewal.cpp, checked against the run's own
coating_summary.json at the final time): the per-tablet mass at t sums the passes that ended by
t and a linear share of a pass open at t (passes are resolved to the 2 ms evaluation interval).
The renewal estimate at t uses the passes complete by t (neither left-censored nor still open)
and the cycles between a complete pass's entry and the tablet's next entry by t. Bootstrap:
1000 resamples of whole tablets (seeded), percentiles 2.5 and 97.5. Eq. 2 with memory (the cycle
term times the variance inflation F, coating/renewal.hpp) with F and the moments recomputed in
every resample, as the library's cov_renewal_memory.
"""
import csv
import json
import os
import sys

import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

RESAMPLES = 1000
BATCH = {"30 min": 1800.0, "2 h": 7200.0}


def read_passes(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in
            ("particle", "enter", "leave", "mass", "complete")}


def masses_at(p, t, n):
    share = np.clip((t - p["enter"]) / np.maximum(p["leave"] - p["enter"], 1e-12), 0.0, 1.0)
    share[p["leave"] <= t] = 1.0
    return np.bincount(p["particle"].astype(int), weights=p["mass"] * share, minlength=n)


def cov(m):
    return np.std(m, ddof=1) / np.mean(m) if np.mean(m) > 0 else np.nan


def boot_idx(n, seed):
    return np.random.default_rng(seed).integers(0, n, size=(RESAMPLES, n))


def direct(m, idx):
    s = m[idx]
    b = np.std(s, axis=1, ddof=1) / np.mean(s, axis=1)
    return cov(m), np.nanpercentile(b, 2.5), np.nanpercentile(b, 97.5)


def renewal_sums(p, t, n):
    """Per-tablet (count, sum, sum of squares) of complete residences and of cycles, by time t."""
    tab = p["particle"].astype(int)
    order = np.lexsort((p["enter"], tab))
    tab, enter, leave, comp = tab[order], p["enter"][order], p["leave"][order], p["complete"][order]
    done = (comp > 0) & (leave <= t) & (enter <= t)
    r = leave - enter
    nxt_same = np.zeros_like(done)
    nxt_same[:-1] = tab[1:] == tab[:-1]
    cyc = np.full(len(tab), np.nan)
    cyc[:-1] = enter[1:] - enter[:-1]
    nxt_enter = np.full(len(tab), np.inf)
    nxt_enter[:-1] = enter[1:]
    cdone = done & nxt_same & (nxt_enter <= t)
    out = {}
    for name, mask, x in (("res", done, r), ("cyc", cdone, cyc)):
        xv = np.where(mask, x, 0.0)
        out[name] = np.stack([np.bincount(tab, weights=mask.astype(float), minlength=n),
                              np.bincount(tab, weights=xv, minlength=n),
                              np.bincount(tab, weights=xv * xv, minlength=n)])
    return out


@np.errstate(invalid="ignore", divide="ignore")
def eq2(res, cyc, t):
    """Eq. 2 from pooled sums (axis 0: count, sum, sum of squares); arrays over resamples ok."""
    def ms(s):
        n, a, q = s
        m = a / n
        v = np.maximum(0.0, (q - n * m * m) / (n - 1))
        return m, np.sqrt(v), n
    mt, st, nt = ms(res)
    mc, sc, nc = ms(cyc)
    val = np.sqrt(mc / t) * np.sqrt((st / mt) ** 2 + (sc / mc) ** 2)
    return np.where((nt >= 2) & (nc >= 2), val, np.nan), (mt, st, mc, sc)


@np.errstate(invalid="ignore", divide="ignore")
def inflation_of(cyc):
    """The variance inflation F from per-tablet cycle sums (axis 0: count, sum, sum of squares;
    axis 1 tablets, or axis 1 resamples and axis 2 tablets): the variance of the per-tablet mean
    cycle over the mean per-tablet (variance / count), over the tablets with >= 3 cycles."""
    n, a, q = cyc
    ok = n >= 3
    m = np.where(ok, a / np.where(ok, n, 1), 0.0)
    v = np.where(ok, (q - n * m * m) / np.where(ok, n - 1, 1) / np.where(ok, n, 1), 0.0)
    k = ok.sum(axis=-1)
    mean_m = m.sum(axis=-1) / k
    var_m = (np.where(ok, m * m, 0.0).sum(axis=-1) - k * mean_m ** 2) / (k - 1)
    return np.where(k >= 3, var_m / (v.sum(axis=-1) / k), np.nan)


def renewal_memory(p, t, n, idx, t_evals):
    """Eq. 2 with memory (the cycle term times F), F and the moments recomputed in every
    resample; one estimate [95 %] per evaluation time (the extrapolations of the same window)."""
    s = renewal_sums(p, t, n)
    f = inflation_of(s["cyc"])
    fb = inflation_of(s["cyc"][:, idx])
    _, (mt, st, mc, sc) = eq2(s["res"].sum(axis=1), s["cyc"].sum(axis=1), t)
    _, (bmt, bst, bmc, bsc) = eq2(s["res"][:, idx].sum(axis=2), s["cyc"][:, idx].sum(axis=2), t)
    out = {}
    for label, te in t_evals.items():
        v = np.sqrt(mc / te * ((st / mt) ** 2 + f * (sc / mc) ** 2))
        b = np.sqrt(bmc / te * ((bst / bmt) ** 2 + fb * (bsc / bmc) ** 2))
        out[label] = {"value": float(v), "lo": float(np.nanpercentile(b, 2.5)),
                      "hi": float(np.nanpercentile(b, 97.5))}
    return out


def renewal(p, t, n, idx, t_eval=None):
    s = renewal_sums(p, t, n)
    te = t if t_eval is None else t_eval
    v, mom = eq2(s["res"].sum(axis=1), s["cyc"].sum(axis=1), te)
    b, _ = eq2(s["res"][:, idx].sum(axis=2), s["cyc"][:, idx].sum(axis=2), te)
    return float(v), np.nanpercentile(b, 2.5), np.nanpercentile(b, 97.5), mom


def at_time(case_dir, t):
    """Direct CoV and renewal prediction [95 %] of one case at coating time t (<= its own end)."""
    with open(os.path.join(case_dir, "coating_summary.json")) as f:
        n = int(json.load(f)["tablets"])
    p = read_passes(os.path.join(case_dir, "passes.csv"))
    idx = boot_idx(n, 20261224)
    d = direct(masses_at(p, t, n), idx)
    r = renewal(p, t, n, idx)
    return {"t": float(t), "direct": d[0], "direct_lo": d[1], "direct_hi": d[2],
            "renewal": r[0], "renewal_lo": r[1], "renewal_hi": r[2]}


def cycle_memory(p):
    """The renewal theory's independence assumption, measured: the correlation of a tablet's
    successive cycles, and the variance of the per-tablet mean cycle (tablets with >= 3 cycles)
    over what independent cycles of the same per-tablet variance would give (1: independent)."""
    tab = p["particle"].astype(int)
    order = np.lexsort((p["enter"], tab))
    tab, enter, comp = tab[order], p["enter"][order], p["complete"][order]
    pairs, per = [], []
    for k in np.unique(tab):
        sel = tab == k
        cy = np.diff(enter[sel])[comp[sel][:-1] > 0]
        pairs += list(zip(cy[:-1], cy[1:]))
        if len(cy) >= 3:
            per.append((cy.mean(), cy.var(ddof=1) / len(cy)))
    pairs, per = np.array(pairs), np.array(per)
    lag1 = float(np.corrcoef(pairs[:, 0], pairs[:, 1])[0, 1]) if len(pairs) > 2 else float("nan")
    inflation = float(per[:, 0].var(ddof=1) / per[:, 1].mean()) if len(per) > 2 else float("nan")
    return lag1, inflation


def analyse(case_dir, out_dir):
    name = os.path.basename(os.path.normpath(case_dir))
    with open(os.path.join(case_dir, "coating_summary.json")) as f:
        summ = json.load(f)
    with open(os.path.join(case_dir, "summary.json")) as f:
        dem = json.load(f)
    n = int(summ["tablets"])
    t_end = float(summ["coating_time"])
    p = read_passes(os.path.join(case_dir, "passes.csv"))
    idx = boot_idx(n, 20261224)
    ts = np.unique(np.concatenate([np.geomspace(0.25, t_end, 14), [t_end]]))
    rows = []
    for t in ts:
        m = masses_at(p, t, n)
        d = direct(m, idx)
        r = renewal(p, t, n, idx)
        rows.append({"t": float(t), "passes_per_tablet": float(np.sum(p["enter"] < t)) / n,
                     "never_coated": int(np.sum(m <= 0)),
                     "direct": d[0], "direct_lo": d[1], "direct_hi": d[2],
                     "renewal": r[0], "renewal_lo": r[1], "renewal_hi": r[2]})
    last = rows[-1]
    agree_from = None
    for k in range(len(rows)):
        if all(np.isfinite(w["renewal_lo"]) and w["direct_lo"] <= w["renewal_hi"] and
               w["renewal_lo"] <= w["direct_hi"] for w in rows[k:]):
            agree_from = rows[k]
            break
    batch = {}
    for label, tp in BATCH.items():
        v, lo, hi, _ = renewal(p, t_end, n, idx, t_eval=tp)
        batch[label] = {"value": v, "lo": lo, "hi": hi}
    _, _, _, (mt, st, mc, sc) = renewal(p, t_end, n, idx)
    # Eq. 2 with its cycle term inflated by the measured variance inflation of the cycles
    # (correlated cycles add to the variance of the pass count as (1 + 2 sum of correlations)).
    lag1, inflation = cycle_memory(p)
    corrected = {label: float(np.sqrt(mc / tp * ((st / mt) ** 2 + inflation * (sc / mc) ** 2)))
                 for label, tp in (("t_end", t_end), *BATCH.items())}
    memory = renewal_memory(p, t_end, n, idx, {"t_end": t_end, **BATCH})
    tab = p["particle"].astype(int)
    done = (p["complete"] > 0)
    res = (p["leave"] - p["enter"])[done]
    order = np.lexsort((p["enter"], tab))
    e, tt, c = p["enter"][order], tab[order], p["complete"][order]
    cyc = (e[1:] - e[:-1])[(tt[1:] == tt[:-1]) & (c[:-1] > 0)]
    # The renewal model's share of tablets not yet sprayed at t_end: a stationary renewal process
    # has no entry in [0, t] with probability int_t^inf (1 - F(x)) dx / mu_C (F: the cycle
    # distribution, here the measured cycles'); against the measured share it tests the
    # "all tablets alike, t >> mu_C" assumption.
    cs = np.sort(cyc)
    never_pred = float(np.sum(np.maximum(cs - t_end, 0.0)) / np.sum(cs)) if len(cs) else float("nan")
    result = {
        "never_coated_share": last["never_coated"] / n, "never_coated_share_renewal": never_pred,
        "case": name, "coating_time": t_end, "tablets": n,
        "omega_circ_normalized_mean": dem.get("omega_circ_normalized_mean"),
        "check_direct_vs_run": [last["direct"], summ.get("cov_inter_direct")],
        "check_renewal_vs_run": [last["renewal"], summ.get("cov_inter_renewal")],
        "residence_mean": float(mt), "residence_std": float(st),
        "cycle_mean": float(mc), "cycle_std": float(sc),
        "cycle_lag1_correlation": lag1, "cycle_variance_inflation": inflation,
        "renewal_inflated": corrected, "renewal_memory": memory,
        "agree_from": agree_from, "final": last, "batch": batch, "series": rows,
        "residence": res.tolist(), "cycle": cyc.tolist(),
    }
    fig, ax = plt.subplots(figsize=(6, 4.5))
    t = np.array([w["t"] for w in rows])
    for key, lab, col in (("direct", "direct (per-tablet masses)", "C0"),
                          ("renewal", "renewal, Eq. 2 (passes so far)", "C1")):
        v = np.array([w[key] for w in rows], float)
        lo = np.array([w[key + "_lo"] for w in rows], float)
        hi = np.array([w[key + "_hi"] for w in rows], float)
        ax.plot(t, v, "o-", color=col, label=lab)
        ax.fill_between(t, lo, hi, color=col, alpha=0.25)
    ax.plot(t, last["renewal"] * np.sqrt(t_end / t), "k:", lw=1, label=r"$t^{-1/2}$ through the last renewal value")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("coating time t (s)")
    ax.set_ylabel("CoV_inter")
    ax.set_title(f"{name}: {t_end:.1f} s of spraying, 95 % bootstrap bands")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, f"{name}_cov.png"), dpi=110)
    plt.close(fig)
    return result


def fmt(e):
    return f"{e['value']:.3g} [{e['lo']:.3g}, {e['hi']:.3g}]"


def main(out_dir, cases):
    os.makedirs(out_dir, exist_ok=True)
    results = [analyse(c, out_dir) for c in cases]
    print("| case | spraying (s) | passes / tablet | never coated | direct CoV [95 %] | renewal Eq. 2 [95 %] "
          "| agree from (passes / tablet) | 30 min batch (renewal) | 2 h batch | residence mean, std (s) | cycle mean, std (s) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in results:
        f = r["final"]
        ag = f"{r['agree_from']['passes_per_tablet']:.2f} (t {r['agree_from']['t']:.2g} s)" if r["agree_from"] else "never"
        print(f"| {r['case']} | {r['coating_time']:.1f} | {f['passes_per_tablet']:.2f} | {f['never_coated']} | "
              f"{f['direct']:.3g} [{f['direct_lo']:.3g}, {f['direct_hi']:.3g}] | "
              f"{f['renewal']:.3g} [{f['renewal_lo']:.3g}, {f['renewal_hi']:.3g}] | {ag} | "
              f"{fmt(r['batch']['30 min'])} | {fmt(r['batch']['2 h'])} | "
              f"{r['residence_mean']:.3g}, {r['residence_std']:.3g} | {r['cycle_mean']:.3g}, {r['cycle_std']:.3g} |")
    for r in results:
        print(f"{r['case']}: never coated {r['never_coated_share']:.3f} measured, "
              f"{r['never_coated_share_renewal']:.3g} by the renewal model of the measured cycles")
    # The article's claim compared at one coating time, the shortest case's end.
    t_common = min(r["coating_time"] for r in results)
    for c, r in zip(cases, results):
        r["at_common_time"] = at_time(c, t_common)
        a = r["at_common_time"]
        print(f"at {t_common:.2f} s {r['case']}: direct {a['direct']:.3f} [{a['direct_lo']:.3f}, "
              f"{a['direct_hi']:.3f}], renewal {a['renewal']:.3f} [{a['renewal_lo']:.3f}, {a['renewal_hi']:.3f}]")
    print("| case | successive cycles correlate | variance inflation F | Eq. 2 with memory at the end [95 %] "
          "| direct CoV [95 %] | 30 min batch (with memory) [95 %] | 2 h batch [95 %] |")
    print("|---|---|---|---|---|---|---|")
    for r in results:
        m, f = r["renewal_memory"], r["final"]
        print(f"| {r['case']} | {r['cycle_lag1_correlation']:.2f} | {r['cycle_variance_inflation']:.2f} | "
              f"{fmt(m['t_end'])} | {f['direct']:.3g} [{f['direct_lo']:.3g}, {f['direct_hi']:.3g}] | "
              f"{fmt(m['30 min'])} | {fmt(m['2 h'])} |")
    for r in results:
        c = r["renewal_inflated"]
        print(f"{r['case']}: successive cycles correlate {r['cycle_lag1_correlation']:.3f}, variance "
              f"inflation {r['cycle_variance_inflation']:.2f}; Eq. 2 inflated: {c['t_end']:.3f} at the end "
              f"(direct {r['final']['direct']:.3f}), 30 min {c['30 min']:.3f}, 2 h {c['2 h']:.3f}")
    for r in results:
        print(f"check {r['case']}: direct {r['check_direct_vs_run']}, renewal {r['check_renewal_vs_run']}")
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for r in results:
        for ax, key in zip(axes, ("residence", "cycle")):
            x = np.array(r[key])
            if len(x) > 1:
                ax.hist(x, bins=np.linspace(0, max(3.0, np.percentile(x, 99)), 40), histtype="step",
                        density=True, label=f"{r['case']} ({len(x)})")
    axes[0].set_xlabel("residence time in the spray (s)")
    axes[1].set_xlabel("cycle time, entry to next entry (s)")
    for ax in axes:
        ax.set_ylabel("density")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "distributions.png"), dpi=110)
    with open(os.path.join(out_dir, "analysis.json"), "w") as f:
        json.dump([{k: v for k, v in r.items() if k not in ("residence", "cycle")} for r in results],
                  f, indent=1, default=float)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2:])
