"""What the monolayer looks like at 16 h under each sector frame: the morphology table.

    python benchmarks/morphology_frames.py [--frames lab velocity random] [--seeds 6]
        [--hours 16] [--out results/morphology] [--lab-runs DIR] [--png-seed 0]

For every sector frame, substrate and seed, one run of the default config (stream 0, so the
three frames start from the same seeding) is simulated for `--hours` h (at least
analysis.measure_time) with the frames that the measurements read, written to
OUT/runs/{frame}_{substrate}_seed{k}.nc (a run already there is reused, so the script can be
resumed), and measured at analysis.measure_time: fingers per sheet, their mean depth, the fraction
of leaders on a finger, the facet measure, |<psi6>|, the fraction of cells off the sheet at
contact_distance, the median border spacing and the leader percentage. `--lab-runs DIR` reads the
lab runs from DIR/{substrate}_seed{k}.nc (e.g. a pipeline's results/substrates/runs) instead of
simulating them. Printed: one row per frame x substrate, mean +- sd over seeds; OUT/table.csv
holds every run; OUT/{frame}_{substrate}_seed{png-seed}.png is the measured frame of one seed.
Runs one simulation at a time (about 10-20 s of CPU each).
"""

from __future__ import annotations

import argparse
import os

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

import pandas as pd  # noqa: E402

import leadercells as lc  # noqa: E402
from leadercells.measure.morphology import MORPHOLOGY, morphology_of_run  # noqa: E402
from leadercells.measure.observables import frame  # noqa: E402
from leadercells.planning.experiments import snapshot_times  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHOWN = MORPHOLOGY + ("leader_pct_border",)


def run_file(out, sector_frame, substrate, seed, hours, cfg, lab_runs):
    if sector_frame == "lab" and lab_runs:
        return os.path.join(lab_runs, f"{substrate}_seed{seed}.nc")
    path = os.path.join(out, "runs", f"{sector_frame}_{substrate}_seed{seed}.nc")
    if not os.path.exists(path):
        ds = lc.simulate(substrate, seed=seed, hours=hours, config=cfg,
                         overrides={"sector_frame": sector_frame},
                         record=snapshot_times(cfg, hours))
        lc.io.write_dataset(ds, path)
        print(f"  {path}: {ds.attrs['wall_time_s']:.1f} s", flush=True)
    return path


def draw(ds, t, path, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    f = frame(ds, t)
    fig, ax = plt.subplots(figsize=(6, 6))
    xy = f["xy"]
    ax.scatter(*xy[~f["border"]].T, s=6, c="0.6", lw=0)
    ax.scatter(*xy[f["border"] & ~f["leader"]].T, s=10, c="tab:blue", lw=0, label="border")
    ax.scatter(*xy[f["leader"]].T, s=25, c="tab:red", lw=0, label="leader")
    ax.scatter(*xy[f["detached"]].T, s=10, c="k", marker="x", lw=0.8, label="detached")
    ax.set_aspect("equal")
    ax.set_xlabel("x (um)")
    ax.set_ylabel("y (um)")
    ax.set_title(title, fontsize=9)
    ax.legend(loc="upper right", fontsize=7)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--frames", nargs="+", default=["lab", "velocity", "random"])
    ap.add_argument("--substrates", nargs="+", default=None)
    ap.add_argument("--seeds", type=int, default=6)
    ap.add_argument("--hours", type=float, default=16.0)
    ap.add_argument("--config", default=os.path.join(ROOT, "config", "config.yaml"))
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "morphology"))
    ap.add_argument("--lab-runs", default=None)
    ap.add_argument("--png-seed", type=int, default=0)
    args = ap.parse_args(argv)
    cfg = lc.load_config(args.config)
    analysis = cfg["analysis"]
    t = float(analysis["measure_time"])
    subs = args.substrates or list(cfg["substrates"])
    rows = []
    for sector_frame in args.frames:
        for substrate in subs:
            for seed in range(args.seeds):
                path = run_file(args.out, sector_frame, substrate, seed, args.hours, cfg,
                                args.lab_runs)
                ds = lc.io.read_dataset(path)
                values = morphology_of_run(ds, t, analysis)
                f = frame(ds, t)
                lead, _ = lc.measure.leader_percentage(f["leader"], f["border"])
                rows.append({"sector_frame": sector_frame, "substrate": substrate, "seed": seed,
                             **values, "leader_pct_border": lead})
                if seed == args.png_seed:
                    png = os.path.join(args.out, f"{sector_frame}_{substrate}_seed{seed}.png")
                    draw(ds, t, png, f"{substrate}, sector_frame {sector_frame}, seed {seed}, "
                                     f"t = {t:g} h; fingers {values['n_fingers']}, facet "
                                     f"{values['facet']:.3f}, |psi6| {values['psi6']:.2f}")
    table = pd.DataFrame(rows)
    os.makedirs(args.out, exist_ok=True)
    table.to_csv(os.path.join(args.out, "table.csv"), index=False)
    print(f"\nmean +- sd over {args.seeds} seeds at t = {t:g} h")
    stats = table.groupby(["sector_frame", "substrate"], sort=False)[list(SHOWN)]
    mean, sd = stats.mean(), stats.std()
    print(f"{'frame':>9} {'substrate':>9} " + " ".join(f"{k:>17}" for k in SHOWN))
    for key in mean.index:
        print(f"{key[0]:>9} {key[1]:>9} " + " ".join(
            f"{mean.loc[key, k]:8.3g} +- {sd.loc[key, k]:<6.2g}" for k in SHOWN))


if __name__ == "__main__":
    main()
