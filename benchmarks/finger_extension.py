"""How strong must the correlated-noise extension be to grow fingers? An exploration, not a
calibration.

    python benchmarks/finger_extension.py [--seeds 4] [--first-seed 10500] [--hours 16]
        [--base config/calibrated.yaml] [--out results/morphology] [--only NAME ...]

The extension is the term `correlated_noise` (docs/model.md section 3, off by default): an active
force sigma_c eta~_i, the cells' own Ornstein-Uhlenbeck noise smoothed over a length l. Each
setting sets (sigma_c, l) on top of Table 2 (config/config.yaml), or of the overlay `--base` (its
`substrates:` laid over Table 2's, as the workflow lays an overlay), on every substrate, at the
variant study's time step (dt 2.5 min, border every 2 steps, density every 8); each runs `--seeds`
seeds from the search range (10000 on, never the verdict seeds) for 16 h and is measured at 16 h:
fingers by the finger measure (leadercells.measure.finger_run: L >= 2 d, W >= 2 d, N >= 5,
L >= W), those of them with L >= 50 um (issue 32's bar), their L, W, N, the velocity correlation
length, the holes torn into the sheet (`hole_pct`), and the section-9 measurements whose means give claims 1-4's orders (leaders: 21 kPa
highest; area: 33 kPa highest; radial and PIV velocity: 33 > 21 > 9.4 kPa; cells: 21 kPa
highest) - by the means of a handful of seeds, not the claims' tests. Prints one row per setting
and writes OUT/extension.csv (one row per run). A run that goes unstable is recorded as such.
"""

from __future__ import annotations

import argparse
import os
import time

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

import leadercells as lc  # noqa: E402
from leadercells.config.params import load_config  # noqa: E402
from leadercells.core.io import write_csv  # noqa: E402
from leadercells.measure.finger_run import fingers_of_run, protrusion_rows  # noqa: E402
from leadercells.measure.observables import measure_run  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SUBSTRATES = ("9.4kPa", "21kPa", "33kPa")
#: the variant study's numerics (config/config.yaml, variants: set:)
NUMERICS = {"dt": 1 / 24, "border_interval": 2, "density_interval": 8}
#: name -> (sigma_c um h^-3/2, l um)
SETTINGS = {
    "off": (0.0, 100.0),
    "s200_l50": (200.0, 50.0), "s400_l50": (400.0, 50.0), "s800_l50": (800.0, 50.0),
    "s1600_l50": (1600.0, 50.0),
    "s400_l100": (400.0, 100.0), "s800_l100": (800.0, 100.0), "s1600_l100": (1600.0, 100.0),
    "s400_l25": (400.0, 25.0), "s800_l25": (800.0, 25.0), "s800_l200": (800.0, 200.0),
    # round 2: around s400_l50, the one setting of round 1 with a finger per sheet everywhere
    "s300_l50": (300.0, 50.0), "s500_l50": (500.0, 50.0), "s600_l50": (600.0, 50.0),
    "s400_l35": (400.0, 35.0), "s400_l75": (400.0, 75.0),
}
#: name -> (c, l um, whose sigma1): sigma_c = c x the substrate's sigma1 (the noise amplitude at
#: high density, Eq 4), of the set run ('own') or of Table 2 ('t2'): an amplitude ordered by the
#: substrate as the paper's noise is, rather than one everywhere (round 3, seeds 10600-10611: the
#: uniform amplitude flattened claim 3's velocity order)
SCALED = {"x1_l50": (1.0, 50.0, "own"), "x1.25_l50": (1.25, 50.0, "own"),
          "x1.5_l50": (1.5, 50.0, "own"), "t2x1_l50": (1.0, 50.0, "t2"),
          "t2x1.25_l50": (1.25, 50.0, "t2"), "t2x1.5_l50": (1.5, 50.0, "t2"),
          "t2x1.25_l75": (1.25, 75.0, "t2"), "t2x1.25_l35": (1.25, 35.0, "t2")}
CFG = load_config(os.path.join(ROOT, "config", "config.yaml"))
ANALYSIS = CFG["analysis"]
LONG = 50.0        # um, issue 32's finger length


def record_times(hours):
    dt = NUMERICS["dt"]
    piv = float(ANALYSIS["piv_interval"])
    t = {0.0, hours - piv, hours - 0.5 * piv, hours, 16.0 - piv, 16.0 - 0.5 * piv, 16.0}
    return sorted({round(x / dt) * dt for x in t if x <= hours})


def setting(name, sub, cfg):
    """(sigma_c um h^-3/2, l um) of a setting on a substrate of `cfg`."""
    if name in SCALED:
        c, ell, whose = SCALED[name]
        return c * float((cfg if whose == "own" else CFG)["substrates"][sub]["sigma1"]), ell
    return SETTINGS[name]


def with_base(path):
    """CFG with the overlay's substrate values laid over Table 2's (CFG itself without one)."""
    if not path:
        return CFG
    from leadercells.studies.calibration.trial import substrate_overlay
    subs = substrate_overlay(path, f"--base ({path})")
    return {**CFG, "substrates": {s: {**dict(v), **dict(subs.get(s) or {})}
                                  for s, v in CFG["substrates"].items()}}


def one_run(name, sub, seed, hours, cfg=CFG):
    s, ell = setting(name, sub, cfg)
    over = dict(NUMERICS, corr_noise_sigma=s, corr_noise_length=ell)
    row = {"setting": name, "sigma_c": s, "length": ell, "substrate": sub, "seed": seed}
    try:
        ds = lc.simulate(sub, seed=seed, hours=hours, config=cfg, overrides=over,
                         record=record_times(hours))
    except lc.NumericalInstability as err:
        return {**row, "status": f"unstable: {err}"}
    a = ANALYSIS
    m = measure_run(ds, 16.0, tuple(a["band"]), float(a["piv_interval"]), float(a["piv_grid"]))
    long = [p for p in protrusion_rows(ds, hours, a) if p["kind"] == "finger" and p["L"] >= LONG]
    return {**row, "status": "ok", **fingers_of_run(ds, hours, a), "long_fingers": len(long),
            "long_L": float(np.mean([p["L"] for p in long])) if long else np.nan,
            **{k: m[k] for k in ("leader_pct_border", "normalised_area", "radial_velocity",
                                 "piv_velocity", "n_cells")}}


def orders(d):
    """Which of claims 1-4's orders hold by the means over seeds (a string of the held ones)."""
    mean = d.groupby("substrate").mean(numeric_only=True)
    if set(SUBSTRATES) - set(mean.index):
        return "-"
    top = lambda col: mean[col].idxmax()  # noqa: E731
    v = all(mean.loc["33kPa", c] > mean.loc["21kPa", c] > mean.loc["9.4kPa", c]
            for c in ("radial_velocity", "piv_velocity"))
    held = [top("leader_pct_border") == "21kPa", top("normalised_area") == "33kPa", v,
            top("n_cells") == "21kPa"]
    return ",".join(str(i + 1) for i, h in enumerate(held) if h) or "none"


#: claim -> its orders (column, higher substrate, lower substrate), as orders() reads them
PAIRS = {1: [("leader_pct_border", "21kPa", "9.4kPa"), ("leader_pct_border", "21kPa", "33kPa")],
         2: [("normalised_area", "33kPa", "9.4kPa"), ("normalised_area", "33kPa", "21kPa")],
         3: [(c, hi, lo) for c in ("radial_velocity", "piv_velocity")
             for hi, lo in (("33kPa", "21kPa"), ("21kPa", "9.4kPa"))],
         4: [("n_cells", "21kPa", "9.4kPa"), ("n_cells", "21kPa", "33kPa")]}


def order_z(d):
    """claim -> the smallest Welch z = (mean_hi - mean_lo) / sqrt(se_hi^2 + se_lo^2) over its
    orders (independent seeds per substrate); z > 1.645 is a one-sided 95 % bound above 0, the
    claims' own reading up to the t quantile. A screen, not the claims' test."""
    g = d.groupby("substrate")
    m, se = g.mean(numeric_only=True), g.sem(numeric_only=True)
    return {k: min((m.loc[hi, c] - m.loc[lo, c]) / np.hypot(se.loc[hi, c], se.loc[lo, c])
                   for c, hi, lo in pairs) for k, pairs in PAIRS.items()}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=4)
    ap.add_argument("--first-seed", type=int, default=10500)
    ap.add_argument("--hours", type=float, default=16.0)
    ap.add_argument("--base", default=None, help="an overlay (e.g. config/calibrated.yaml) under the settings")
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "morphology"))
    ap.add_argument("--only", nargs="*", default=None)
    args = ap.parse_args()
    if args.first_seed < 10000:
        raise SystemExit("--first-seed: the exploration uses search-range seeds (10000 on)")
    names = args.only or list(SETTINGS)
    unknown = [n for n in names if n not in SETTINGS and n not in SCALED]
    if unknown:
        raise SystemExit(f"--only: unknown setting(s) {unknown}; known: {list(SETTINGS) + list(SCALED)}")
    cfg = with_base(args.base)
    rows, start = [], time.time()
    for name in names:
        for sub in SUBSTRATES:
            for seed in range(args.first_seed, args.first_seed + args.seeds):
                rows.append(one_run(name, sub, seed, args.hours, cfg))
        print(f"  {name}: done ({time.time() - start:.0f} s)", flush=True)
    df = pd.DataFrame(rows)
    os.makedirs(args.out, exist_ok=True)
    write_csv(df, os.path.join(args.out, "extension.csv"))
    seeds = f"{args.first_seed}-{args.first_seed + args.seeds - 1}"
    print(f"\nbase {args.base or 'Table 2'}, seeds {seeds}, {args.hours:g} h; per substrate (9.4, 21, 33 kPa), means over seeds")
    lines = ["| setting | sigma_c, l | fingers / sheet | of them L >= 50 um | spikes | lobes | "
             "finger L, W (um), N | corr. length (um) | area ratio | orders held (1-4, means) "
             "| smallest z of claims 1-4 | sheets with a hole (%) | unstable |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name in names:
        d = df[df["setting"] == name]
        ok = d[d["status"] == "ok"]
        bad = len(d) - len(ok)

        def per_sub(col, fmt="{:.2f}", frame=ok):
            g = frame.groupby("substrate")[col].mean()
            return ", ".join(fmt.format(g.get(s, np.nan)) for s in SUBSTRATES)
        lw = (f"{np.nanmean(ok['finger_length']):.0f}, {np.nanmean(ok['finger_width']):.0f}, "
              f"{np.nanmean(ok['finger_cells']):.0f}") if ok["finger_count"].sum() else "-"
        sig = ", ".join(f"{setting(name, sub, cfg)[0]:.0f}" for sub in SUBSTRATES)
        lines.append(f"| {name} | {sig}; {setting(name, SUBSTRATES[0], cfg)[1]:g} | {per_sub('finger_count')} | "
                     f"{per_sub('long_fingers')} | {per_sub('spike_count', '{:.1f}')} | "
                     f"{per_sub('lobe_count', '{:.1f}')} | {lw} | "
                     f"{per_sub('velocity_corr_length', '{:.0f}')} | "
                     f"{per_sub('normalised_area')} | {orders(ok)} | "
                     f"{', '.join(f'{z:.1f}' for z in order_z(ok).values())} | "
                     f"{per_sub('holed', '{:.0%}', ok.assign(holed=ok['hole_pct'] > 0))} | {bad} |")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
