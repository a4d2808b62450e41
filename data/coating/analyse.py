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
every resample, as the library's cov_renewal_memory. The window CoV's decay after the start (the
library's window_decay) and the variance-time curve K(w), and the correlation of a tablet's
first cycle with its later ones over one set of tablets, and the correlation across tablets of
what they got in two adjacent windows (how long the memory lasts); both also for the null, a
memoryless renewal process of alike tablets with the case's moments; and Eq. 2's reward
assumption (the mass a pass delivers against its residence; grazing passes) with Eq. 1, and the
renewal statistics of the visits alone (the passes that are not grazing); the correlation of what
a tablet receives in windows a lag apart, the long-run K from it, and the time a tablet takes to
come back to the spray (that correlation's peak).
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
LAG_CYCLES = 7  # cycle_lags: the first 7 cycles of the tablets that have them
NULL_SEED = 1  # memoryless_passes
VISIT_SHARE = 0.01  # visits_view: a pass of less than 1 % of the mean pass mass is a glimpse
LAG_WINDOWS = 16  # window_lags: the span after the start in 16 windows
LOOP_WINDOWS = 48  # spray_loop: finer windows, to place the correlation's peak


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


def renewal_sums(p, t, n, use_mass=False):
    """Per-tablet (count, sum, sum of squares) of the complete passes' rewards (residence, or the
    mass received for Eq. 1) and of cycles, by time t."""
    tab = p["particle"].astype(int)
    order = np.lexsort((p["enter"], tab))
    tab, enter, leave, comp = tab[order], p["enter"][order], p["leave"][order], p["complete"][order]
    done = (comp > 0) & (leave <= t) & (enter <= t)
    r = p["mass"][order] if use_mass else leave - enter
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


def renewal_memory(p, t, n, idx, t_evals, use_mass=False):
    """Eq. 2 (or Eq. 1) with memory (the cycle term times F), F and the moments recomputed in
    every resample; one estimate [95 %] per evaluation time (the extrapolations of the window)."""
    s = renewal_sums(p, t, n, use_mass)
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


def renewal(p, t, n, idx, t_eval=None, use_mass=False):
    s = renewal_sums(p, t, n, use_mass)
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


def window_decay(p, t, n, idx):
    """The window CoV's decay after the start (coating/renewal.hpp's window_decay): the mass
    received over the span [t / 4, t] and over its two halves; p = ln(CoV(span) / CoV(half)) /
    ln 2, CoV(half)^2 the halves' mean, [95 %] from the same resamples: -1/2 for alike tablets
    that forget their past within half the span."""
    t0, t2 = 0.25 * t, t
    t1 = 0.5 * (t0 + t2)
    m0, m1, m2 = (masses_at(p, x, n) for x in (t0, t1, t2))
    first, second, span = m1 - m0, m2 - m1, m2 - m0

    def cv(x, axis=None):
        return np.std(x, axis=axis, ddof=1) / np.mean(x, axis=axis)

    def exponent(cs, c1, c2):
        return np.log(cs / np.sqrt(0.5 * (c1 ** 2 + c2 ** 2))) / np.log(2)

    with np.errstate(invalid="ignore", divide="ignore"):
        bc = cv(span[idx], 1)
        bp = exponent(bc, cv(first[idx], 1), cv(second[idx], 1))
    return {"from": t0, "to": t2, "value": float(exponent(cv(span), cv(first), cv(second))),
            "lo": float(np.nanpercentile(bp, 2.5)), "hi": float(np.nanpercentile(bp, 97.5)),
            "cov_span": float(cv(span)), "cov_span_lo": float(np.nanpercentile(bc, 2.5)),
            "cov_span_hi": float(np.nanpercentile(bc, 97.5))}


def variance_time(p, t, n):
    """The variance-time curve after the start: for windows of length w in [t / 4, t] (starting
    every w / 2), K(w) = sqrt(mean over the windows of CoV(w)^2 * w). K tends to a constant once w
    outgrows the memory (then the batch CoV is K / sqrt(t_batch)); while it rises, K at the longest
    window over sqrt(t_batch) is a lower bound."""
    t0 = 0.25 * t
    out = []
    for frac in (1 / 32, 1 / 16, 1 / 8, 1 / 4, 1 / 2, 1.0):
        w = (t - t0) * frac
        k2 = []
        for s0 in np.arange(t0, t - w + 1e-9 * t, w / 2):
            m = masses_at(p, s0 + w, n) - masses_at(p, s0, n)
            k2.append(np.var(m, ddof=1) / np.mean(m) ** 2 * w)
        out.append({"w": float(w), "K": float(np.sqrt(np.mean(k2)))})
    return out


def cycle_lags(p, k=LAG_CYCLES):
    """How long a tablet's cycles remember: the correlation of its first complete cycle with its
    (1 + L)-th, L = 1 .. k - 1, over the tablets with at least k cycles (one set for every lag,
    so that the slow tablets do not drop out at the long lags)."""
    tab = p["particle"].astype(int)
    order = np.lexsort((p["enter"], tab))
    tab, enter, comp = tab[order], p["enter"][order], p["complete"][order]
    rows = []
    for j in np.unique(tab):
        sel = tab == j
        cy = np.diff(enter[sel])[comp[sel][:-1] > 0]
        if len(cy) >= k:
            rows.append(cy[:k])
    s = np.array(rows)
    lags = [float(np.corrcoef(s[:, 0], s[:, L])[0, 1]) for L in range(1, k)] if len(s) > 2 else []
    return {"tablets": len(rows), "cycles": k, "correlation": lags}


def pass_mass_view(p, n, t, idx):
    """Eq. 2's reward assumption, measured: how far the mass a pass delivers follows its
    residence (their correlation over the complete passes), the share of passes that deliver
    under 1 % of the mean pass mass (grazing: a few rays) and their share of the mass; and Eq. 1,
    the renewal prediction with the pass mass itself as the reward [95 %]."""
    done = p["complete"] > 0
    m, res = p["mass"][done], (p["leave"] - p["enter"])[done]
    grazing = p["mass"] < 0.01 * p["mass"].mean()
    v, lo, hi, _ = renewal(p, t, n, idx, use_mass=True)
    return {"mass_residence_correlation": float(np.corrcoef(m, res)[0, 1]),
            "grazing_share": float(grazing.mean()),
            "grazing_mass_share": float(p["mass"][grazing].sum() / p["mass"].sum()),
            "eq1": {"value": v, "lo": float(lo), "hi": float(hi)},
            "eq1_memory": renewal_memory(p, t, n, idx, {"t_end": t, **BATCH}, use_mass=True)}


def window_lags(p, t, n, windows=LAG_WINDOWS):
    """The memory of what a tablet receives, by lag: the span [t / 4, t] cut into `windows`
    windows of length w, D_i the masses received in window i; rho_L = mean over i of
    Cov(D_i, D_(i+L)) / mean over i of Var(D_i) across tablets. A renewal process of alike tablets
    gives ~0 at every lag; a regular circulation peaks at the revolution time. The long-run K,
    K(w) sqrt(1 + 2 sum of rho_L up to a lag cut), is the variance-time curve's plateau if the
    correlation is gone by the cut (then the batch CoV is K / sqrt(t_batch)): given for cuts at
    half and three quarters of the span."""
    t0 = 0.25 * t
    w = (t - t0) / windows
    m = np.array([masses_at(p, t0 + k * w, n) for k in range(windows + 1)])
    d = np.diff(m, axis=0)
    mu = d.mean()
    c0 = np.mean(np.var(d, axis=1, ddof=1)) / mu ** 2
    rho = [float(np.mean([np.cov(d[i], d[i + L])[0, 1] for i in range(windows - L)]) / mu ** 2 / c0)
           for L in range(1, windows)]
    k_w = float(np.sqrt(c0 * w))

    def long_run(frac):  # NaN where anti-correlations make the factor non-positive (short runs)
        f = 1 + 2 * np.sum(rho[:int(frac * windows)])
        return float(k_w * np.sqrt(f)) if f > 0 else float("nan")
    return {"window": w, "lags": [L * w for L in range(1, windows)], "correlation": rho,
            "K_window": k_w, "K_long_run_half": long_run(0.5), "K_long_run_three_quarters": long_run(0.75)}


def spray_loop(p, t, n, windows=LOOP_WINDOWS):
    """The time a tablet takes to come back to the spray, measured as the lag of the first
    maximum of window_lags' correlation after its first minimum (of at least half the highest), on
    fine windows (the span after the start in `windows`): the period of the regular loop through
    the spray."""
    g = window_lags(p, t, n, windows)
    r = np.array(g["correlation"])
    first_min = int(np.argmin(r[: windows // 3]))
    highest = first_min + int(np.argmax(r[first_min: first_min + windows // 3]))
    # the first local maximum after it of at least half the highest: the next loop's, not a later
    # loop's if that one is higher, nor a ripple of the trough
    peak = next((k for k in range(first_min + 1, highest)
                 if r[k] >= r[k - 1] and r[k] > r[k + 1] and r[k] >= 0.5 * r[highest]), highest)
    return {"window": g["window"], "time": g["lags"][peak], "correlation": float(r[peak]),
            "trough_time": g["lags"][first_min], "trough_correlation": float(r[first_min])}


def visits_view(p, n, t, idx):
    """The renewal statistics without the grazing passes: only the visits, passes that deliver at
    least VISIT_SHARE of the mean pass mass (the others' mass still counts in the direct CoV, not
    as passes): their share of the passes, the successive visits' cycle correlation and F, and
    Eq. 2 and Eq. 1 from them."""
    keep = p["mass"] >= VISIT_SHARE * p["mass"].mean()
    q = {k: v[keep] for k, v in p.items()}
    lag1, inflation = cycle_memory(q)
    return {"share": float(keep.mean()), "cycle_lag1_correlation": lag1,
            "cycle_variance_inflation": inflation, "eq2": renewal(q, t, n, idx)[0],
            "eq1": renewal(q, t, n, idx, use_mass=True)[0]}


def window_memory(p, t, n):
    """Whether tablets differ for longer than the run: across tablets, the correlation of what
    they got in two adjacent windows, [t / 4, 5 t / 8) and [5 t / 8, t] (the first quarter left
    out as the start): the mass, the number of passes entered, and the mean residence of the
    complete passes (tablets with one in both). A renewal process of alike tablets with a short
    memory gives ~0; differences that outlast the windows give a positive correlation."""
    t0, t1 = 0.25 * t, 0.625 * t
    m0, m1, m2 = (masses_at(p, x, n) for x in (t0, t1, t))
    tab = p["particle"].astype(int)
    res = p["leave"] - p["enter"]

    def window(lo, hi):
        entered = (p["enter"] >= lo) & (p["enter"] < hi)
        done = entered & (p["leave"] < hi) & (p["complete"] > 0)
        k = np.bincount(tab[done], minlength=n)
        mean = np.bincount(tab[done], weights=res[done], minlength=n) / np.maximum(k, 1)
        return np.bincount(tab[entered], minlength=n), np.where(k > 0, mean, np.nan)

    (na, ra), (nb, rb) = window(t0, t1), window(t1, t)
    ok = np.isfinite(ra) & np.isfinite(rb)
    return {"windows": [t0, t1, t], "mass": float(np.corrcoef(m1 - m0, m2 - m1)[0, 1]),
            "passes": float(np.corrcoef(na, nb)[0, 1]),
            "mean_residence": float(np.corrcoef(ra[ok], rb[ok])[0, 1]), "tablets_residence": int(ok.sum())}


def memoryless_passes(n, t, res_mean, res_std, cyc_mean, cyc_std, seed):
    """The null of window_memory and decay: n alike tablets whose passes form a memoryless
    renewal process with the case's moments (gamma cycles, residence normal clipped to
    [0.01 s, 0.9 mu_C] and at least 0.05 s before the next entry), unit flux, to time t."""
    rng = np.random.default_rng(seed)
    k, theta = (cyc_mean / cyc_std) ** 2, cyc_std ** 2 / cyc_mean
    rows = []
    for i in range(n):
        e = rng.uniform(0, cyc_mean)
        while e < t:
            r = min(max(rng.normal(res_mean, res_std), 0.01), 0.9 * cyc_mean)
            leave = min(e + r, t)
            rows.append((i, e, leave, leave - e, float(e + r < t)))
            e += max(rng.gamma(k, theta), r + 0.05)
    a = np.array(rows)
    return {"particle": a[:, 0], "enter": a[:, 1], "leave": a[:, 2], "mass": a[:, 3], "complete": a[:, 4]}


def null_of(n, t, res_mean, res_std, cyc_mean, cyc_std, idx):
    q = memoryless_passes(n, t, res_mean, res_std, cyc_mean, cyc_std, NULL_SEED)
    return {"window_decay": window_decay(q, t, n, idx), "window_memory": window_memory(q, t, n),
            "variance_time": variance_time(q, t, n)}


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
    dec = window_decay(p, t_end, n, idx)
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
        "window_decay": dec, "cycle_lags": cycle_lags(p),
        "window_memory": window_memory(p, t_end, n), "pass_mass": pass_mass_view(p, n, t_end, idx),
        "visits": visits_view(p, n, t_end, idx), "window_lags": window_lags(p, t_end, n),
        "spray_loop": spray_loop(p, t_end, n),
        "revolution_time": 2 * np.pi / dem["omega_circ_mean"] if dem.get("omega_circ_mean") else None,
        "check_eq1_vs_run": [renewal(p, t_end, n, idx, use_mass=True)[0],
                             summ.get("cov_inter_renewal_pass_mass")],
        "memoryless_null": null_of(n, t_end, mt, st, mc, sc, idx),
        # the span's CoV carried to the batch as t^(-1/2): a lower bound while p > -1/2
        "batch_window": {label: {k: float(dec[kc] * np.sqrt((dec["to"] - dec["from"]) / tp))
                                 for k, kc in (("value", "cov_span"), ("lo", "cov_span_lo"),
                                               ("hi", "cov_span_hi"))}
                         for label, tp in BATCH.items()},
        "variance_time": variance_time(p, t_end, n),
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


def strict_json(x):
    """x with every NaN or infinity as None (null), so that analysis.json is valid JSON."""
    if isinstance(x, dict):
        return {k: strict_json(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [strict_json(v) for v in x]
    if isinstance(x, (float, np.floating)):
        return float(x) if np.isfinite(x) else None
    return x


def shape_panels(results, path, curve, style):
    """A figure of two panels, the sphere cases left and the biconvex ones right: curve(ax, r)
    draws one case, style(ax, title) labels a panel; saved to path."""
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for r in results:
        curve(axes[0] if r["case"].startswith("sphere") else axes[1], r)
    for ax, title in zip(axes, ("spheres", "biconvex tablets")):
        style(ax, title)
        ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def print_header(header):
    """A markdown table's header row ("| a | b |") and its separator."""
    print(header)
    print("|" + "---|" * (header.count(" | ") + 1))


def fmt(e):
    return f"{e['value']:.3g} [{e['lo']:.3g}, {e['hi']:.3g}]"


def main(out_dir, cases):
    os.makedirs(out_dir, exist_ok=True)
    results = [analyse(c, out_dir) for c in cases]
    print_header("| case | spraying (s) | passes / tablet | never coated | direct CoV [95 %] | renewal Eq. 2 [95 %] "
          "| agree from (passes / tablet) | 30 min batch (renewal) | 2 h batch | residence mean, std (s) | cycle mean, std (s) |")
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
    print_header("| case | successive cycles correlate | variance inflation F | Eq. 2 with memory at the end [95 %] "
          "| direct CoV [95 %] | 30 min batch (with memory) [95 %] | 2 h batch [95 %] |")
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
    print_header(f"| case | window CoV ~ w^p after the start [95 %] (null) | span's CoV carried to 30 min, 2 h "
          f"[95 %] | K(w) = CoV(w) sqrt(w) at w = span / 8, / 4, / 2, span (null) | two windows' mass, passes, "
          f"mean residence correlate (null) | cycle 1 with cycle 1 + L, L = 1 .. {LAG_CYCLES - 1} (tablets) |")
    for r in results:
        d, g, w = r["window_decay"], r["cycle_lags"], r["window_memory"]
        nl = r["memoryless_null"]
        nd, nw = nl["window_decay"], nl["window_memory"]
        k = " ".join(f"{x['K']:.2f}" for x in r["variance_time"][2:])
        kn = " ".join(f"{x['K']:.2f}" for x in nl["variance_time"][2:])
        print(f"| {r['case']} | {d['value']:.2f} [{d['lo']:.2f}, {d['hi']:.2f}] ({d['from']:.1f}-{d['to']:.1f} s; "
              f"{nd['value']:.2f}) | {fmt(r['batch_window']['30 min'])}, {fmt(r['batch_window']['2 h'])} | "
              f"{k} ({kn}) | {w['mass']:.2f}, {w['passes']:.2f}, {w['mean_residence']:.2f} "
              f"({nw['mass']:.2f}, {nw['passes']:.2f}, {nw['mean_residence']:.2f}) | "
              f"{' '.join(f'{x:.2f}' for x in g['correlation'])} ({g['tablets']}) |")
    def variance_time_curves(ax, r):
        line, = ax.plot([x["w"] for x in r["variance_time"]], [x["K"] for x in r["variance_time"]],
                        "o-", ms=3, label=r["case"])
        ax.plot([x["w"] for x in r["memoryless_null"]["variance_time"]],
                [x["K"] for x in r["memoryless_null"]["variance_time"]], ":", color=line.get_color())

    def variance_time_axes(ax, title):
        ax.set_xscale("log")
        ax.set_xlabel("window w after the first quarter (s)")
        ax.set_ylabel(r"K(w) = CoV(w) $\sqrt{w}$ (s$^{1/2}$)")
        ax.set_title(f"{title}: data (solid), memoryless null (dotted)", fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
    shape_panels(results, os.path.join(out_dir, "variance_time.png"), variance_time_curves,
                 variance_time_axes)
    print_header("| case | pass mass and residence correlate | passes under 1 % of the mean pass mass (their "
          "mass share) | Eq. 1 (pass mass as the reward) [95 %] | Eq. 1 with memory [95 %] | Eq. 2 | "
          "Eq. 2 with memory | direct [95 %] | Eq. 1 with memory: 30 min, 2 h [95 %] |")
    for r in results:
        g, f, e = r["pass_mass"], r["final"], r["pass_mass"]["eq1_memory"]
        print(f"| {r['case']} | {g['mass_residence_correlation']:.2f} | {g['grazing_share']:.2f} "
              f"({g['grazing_mass_share']:.3f}) | {fmt(g['eq1'])} | {fmt(e['t_end'])} | {f['renewal']:.3g} | "
              f"{r['renewal_memory']['t_end']['value']:.3g} | {f['direct']:.3g} [{f['direct_lo']:.3g}, "
              f"{f['direct_hi']:.3g}] | {fmt(e['30 min'])}, {fmt(e['2 h'])} |")
    print_header(f"| case | visits (passes of at least {VISIT_SHARE:.0%} of the mean pass mass) | successive "
          f"cycles correlate: all passes, visits | F: all passes, visits | Eq. 2 from the visits | "
          f"Eq. 1 from the visits | direct |")
    for r in results:
        v = r["visits"]
        print(f"| {r['case']} | {v['share']:.2f} | {r['cycle_lag1_correlation']:.2f}, "
              f"{v['cycle_lag1_correlation']:.2f} | {r['cycle_variance_inflation']:.2f}, "
              f"{v['cycle_variance_inflation']:.2f} | {v['eq2']:.3g} | {v['eq1']:.3g} | {r['final']['direct']:.3g} |")
    print_header("| case | window w (s) | correlation at lag w, 2w, ... (up to half the span) | the bed's revolution (s) | "
          "K(w), long-run K to half / three quarters of the span (s^1/2) | 30 min, 2 h batch CoV from the long-run K (half) |")
    for r in results:
        g = r["window_lags"]
        half = LAG_WINDOWS // 2
        rev = f"{r['revolution_time']:.2f}" if r["revolution_time"] else "-"
        b = [g["K_long_run_half"] / np.sqrt(tp) for tp in BATCH.values()]
        print(f"| {r['case']} | {g['window']:.2f} | {' '.join(f'{x:.2f}' for x in g['correlation'][:half])} | {rev} | "
              f"{g['K_window']:.2f}, {g['K_long_run_half']:.2f} / {g['K_long_run_three_quarters']:.2f} | "
              f"{b[0]:.3f}, {b[1]:.3f} |")
    print_header("| case | back to the spray after (s): the window correlation's peak [its value] | its trough "
          "before [value] | the bed's revolution at omega_circ (s) | fine window (s) |")
    for r in results:
        lp = r["spray_loop"]
        rev = f"{r['revolution_time']:.2f}" if r["revolution_time"] else "-"
        print(f"| {r['case']} | {lp['time']:.2f} [{lp['correlation']:.2f}] | {lp['trough_time']:.2f} "
              f"[{lp['trough_correlation']:.2f}] | {rev} | {lp['window']:.2f} |")
    def correlation_curve(ax, r):
        g = r["window_lags"]
        line, = ax.plot(g["lags"], g["correlation"], "o-", ms=3, label=r["case"])
        if r["revolution_time"]:
            ax.axvline(r["revolution_time"], color=line.get_color(), ls=":", lw=0.8)

    def correlation_axes(ax, title):
        ax.axhline(0, color="k", lw=0.5)
        ax.set_xlabel("lag between the windows (s)")
        ax.set_ylabel("correlation across tablets of the mass received")
        ax.set_title(f"{title}: dotted, the bed's revolution 2 pi / omega_circ", fontsize=9)
        ax.grid(True, alpha=0.3)
    shape_panels(results, os.path.join(out_dir, "window_correlation.png"), correlation_curve,
                 correlation_axes)
    for r in results:
        print(f"check {r['case']}: Eq. 1 {r['check_eq1_vs_run']}")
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
        json.dump(strict_json([{k: v for k, v in r.items() if k not in ("residence", "cycle")}
                               for r in results]), f, indent=1, default=float, allow_nan=False)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2:])
