"""The calibration's search strategies on the same budget: staged CMA-ES (the shipped plan),
joint CMA-ES from Table 2, and multivariate TPE from random starts.

    python benchmarks/calibration_searches.py [--trials 80] [--plans staged joint tpe]
        [--out results/calibration_searches] [--processes 2]

Each plan runs the shipped `calibration:` block (its seeds, scenes, loss and constraints) into a
storage of its own under OUT/<plan>/, with only the sampler and the stages changed and `trials`
search trials in all (staged: the shipped stages scaled to the budget); no race. A plan's storage
is resumed where it stopped, so the script can be killed and rerun. Printed, per plan: trials,
feasible trials, the best trial's claim margins held (95 % lower bound > 0, on the search's
seeds) and its loss, the most held by any feasible trial, trials within log distance 0.5 of
Table 2, the median distance, and the wall time of this call (a resumed plan: of the rest). OUT/<plan>/trials.csv holds every
trial, OUT/summary.csv the printed table.
"""

from __future__ import annotations

import argparse
import copy
import os
import time
from pathlib import Path

import pandas as pd
import yaml

from leadercells.studies.calibration import study as cal
from leadercells.studies.calibration import tables as cal_tables
from leadercells.studies.calibration import validation as cal_validation


def plan_config(config: dict, plan: str, trials: int, out: Path) -> dict:
    cfg = copy.deepcopy(config)
    block = cfg["calibration"]
    block.pop("race", None)
    block.update(storage=str(out / plan / "study.journal"), trials=trials)
    if plan == "staged":
        stages = block["stages"]
        total = sum(st["trials"] for st in stages)
        scaled = [max(1, round(st["trials"] * trials / total)) for st in stages]
        scaled[-1] += trials - sum(scaled)
        block["stages"] = [{**st, "trials": n} for st, n in zip(stages, scaled)]
    elif plan == "joint":
        block.update(sampler="cmaes", stages=[{"name": "joint", "parameters": "all", "trials": trials}])
    elif plan == "tpe":
        block.pop("stages", None)
        block.update(sampler="tpe")
    else:
        raise SystemExit(f"unknown plan {plan!r} (staged, joint, tpe)")
    cal_validation.validate_calibration(cfg)
    return cfg


def summarise(plan: str, table: pd.DataFrame, wall: float) -> dict:
    done = table[table["state"] == "COMPLETE"]
    feas = done[done["feasible"].astype(bool)]
    best = done.sort_values(["loss", "trial"]).iloc[0]
    return {"plan": plan, "trials": len(done), "feasible": len(feas),
            "best_trial": int(best["trial"]), "best_held": int(best["held"]),
            "best_loss": round(float(best["loss"]), 3),
            "most_held_feasible": int(feas["held"].max()) if len(feas) else None,
            "within_0.5": int((done["distance"] <= 0.5).sum()),
            "median_distance": round(float(done["distance"].median()), 2),
            "best_distance": round(float(best["distance"]), 2), "wall_min": round(wall / 60, 1)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", default="config/config.yaml")
    ap.add_argument("--trials", type=int, default=80)
    ap.add_argument("--plans", nargs="+", default=["staged", "joint", "tpe"])
    ap.add_argument("--out", default="results/calibration_searches")
    ap.add_argument("--processes", type=int, default=2)
    args = ap.parse_args()
    config = yaml.safe_load(Path(args.config).read_text())
    out = Path(args.out)
    rows = []
    for plan in args.plans:
        cfg = plan_config(config, plan, args.trials, out)
        t0 = time.perf_counter()
        cal.run_worker(cfg, processes=args.processes)
        wall = time.perf_counter() - t0
        table = cal_tables.trials_table(cal.stage_studies(cfg))
        table.to_csv(out / plan / "trials.csv", index=False)
        rows.append(summarise(plan, table, wall))
        print(pd.DataFrame(rows).to_string(index=False), flush=True)
    pd.DataFrame(rows).to_csv(out / "summary.csv", index=False)
    print(f"written {out / 'summary.csv'}")


if __name__ == "__main__":
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    main()
