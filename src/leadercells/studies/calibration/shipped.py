"""config/calibrated.yaml as the workflow writes it (results/calibration/calibrated.yaml, rule
calibration_tables): best.yaml's overlay under a header generated from the study's own tables,
saying which set it is, how it was chosen, and, for each weighed claim part, its one-sided bound
at the race's last level and whether it holds by that bound or only by its estimate. Shipping
the set is a copy (`cp results/calibration/calibrated.yaml config/calibrated.yaml`);
tests/studies/calibration/test_shipped.py checks the shipped copy against the study's where results/
holds one."""

from __future__ import annotations

from collections.abc import Mapping

import pandas as pd

from ...planning.seeds import study_seeds
from .block import calibration_block

__all__ = ["overlay_body", "part_lines", "shipped_text"]


def overlay_body(best_yaml: str) -> str:
    """best.yaml without its comment header: the overlay itself."""
    lines = best_yaml.splitlines(keepends=True)
    i = 0
    while i < len(lines) and lines[i].startswith("#"):
        i += 1
    return "".join(lines[i:])


def part_lines(races: pd.DataFrame, trial: int) -> list[str]:
    """One line per weighed part of `trial` at the race's last level that ran it: the estimate
    (pooled sd), the one-sided bound, and `held` (bound > 0), `means only` (estimate > 0, bound
    not) or `not held`."""
    me = races[races["trial"] == int(trial)]
    if me.empty:
        return []
    row = me[me["level"] == me["level"].max()].iloc[0]
    out = []
    for col in [c for c in races if c.startswith("margin_")]:
        name = col[len("margin_"):]
        b, e = float(row[col]), float(row.get(f"estimate_{name}", float("nan")))
        verdict = "held" if b > 0 else "means only" if e > 0 else "not held"
        out.append(f"{name} {e:+.2f} (bound {b:+.2f}: {verdict})")
    return out


def shipped_text(config: Mapping, best: pd.Series, races: pd.DataFrame | None,
                 best_yaml: str) -> str:
    """The shipped config/calibrated.yaml: a generated header, then best.yaml's overlay."""
    block = calibration_block(config)
    seeds = study_seeds(config, "calibration")
    stages = block.get("stages") or [{"name": "all", "trials": block["trials"]}]
    plan = ", ".join(f"{st['name']} {st['trials']}" for st in stages)
    start = block.get("start")
    head = [
        "# The calibrated parameter set (docs/calibration.md, \"The calibration\"). Written by the",
        "# workflow (rule calibration_tables: results/calibration/calibrated.yaml, from best.yaml);",
        "# shipped by copying it here. Do not edit: tests/studies/calibration/test_shipped.py compares the two.",
        f"# Study {block.get('study_name', 'calibration')!r}: stages {plan} "
        f"({sum(int(st['trials']) for st in stages)} trials) from "
        f"{start if start else 'Table 2'}, {block['seeds']} seeds per condition "
        f"({seeds[0]}-{seeds[-1]}, search range).",
        f"# Trial {int(best['trial'])}: {best['best_reason']}.",
    ]
    if races is not None and len(races) and "race_seeds" in best:
        head.append(f"# At the race's last level (seeds {best['race_seeds']}): {int(best['race_held'])} "
                    f"of {sum(1 for c in races if c.startswith('margin_'))} weighed parts held by "
                    f"their one-sided {1 - float(block['loss'].get('alpha', 0.05)):.0%} bounds, "
                    f"{'feasible' if bool(best['race_feasible']) else 'infeasible'} on the means:")
        lines = part_lines(races, int(best["trial"]))
        for i in range(0, len(lines), 2):
            head.append("#   " + "; ".join(lines[i:i + 2]) + ".")
    head += ["# Use: snakemake --cores 2 --configfile config/calibrated.yaml (merged into",
             "# config/config.yaml); judged on held-out seeds by snakemake --cores 2",
             "# robustness_calibrated; every such look is a row of docs/heldout_ledger.csv."]
    return "\n".join(head) + "\n" + overlay_body(best_yaml)
