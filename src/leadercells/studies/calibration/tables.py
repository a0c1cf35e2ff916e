"""The calibration's outputs from its stored trials: the trials table (``trials_table``, with the
race's levels: ``with_race``), the best trial (``best_trial``), its config overlay
(``best_overlay``, ``overlay_text``: config/calibrated.yaml), the values it moves (``moves``)
and the runs of the frames figure (``frame_runs``)."""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence

import pandas as pd

from ...config.levels import format_level
from ...planning.experiments import substrates_of
from ...planning.seeds import study_seeds
from ..search.space import table2_values
from .block import NOT_VALUES, calibration_block, row_values
from .racing import lost_claims, race_winner
from .trial import scene_substrates

__all__ = ["best_overlay", "best_trial", "frame_runs", "moves", "overlay_text", "trials_table",
           "with_race"]


def trials_table(studies) -> pd.DataFrame:
    """results/calibration/trials.csv: one row per trial (every state) of a study or of a list of
    stage studies (`stage_studies`), numbered on across the stages: trial, stage, state, worker,
    table2, start (a stage's first trial: Table 2, or the best of the stages before), loss, held, tie, claims_loss, distance, feasible, the coordinates (x_<dimension>: ln factor,
    those a stage held fixed included), the parameter values (<parameter>@<substrate>),
    margin_<name> (the objective's margins: lower confidence bounds with objective held),
    estimate_<name> (the point estimates), term_<name>, constraint_<name>, n_runs, wall_s."""
    studies = studies if isinstance(studies, (list, tuple)) else [studies]
    rows = []
    offset = 0
    for study in studies:
        stage = study.study_name
        trials = study.get_trials(deepcopy=False)
        for t in trials:
            ua = t.user_attrs
            row = {"trial": offset + t.number, "stage": stage, "state": t.state.name,
                   "worker": ua.get("worker"), "table2": bool(ua.get("table2", False)),
                   "start": bool(ua.get("table2", False) or ua.get("start", False))}
            for key in ("loss", "held", "tie", "claims_loss", "distance", "feasible"):
                row[key] = ua.get(key)
            row.update({f"x_{k}": v for k, v in {**(ua.get("x") or {}), **t.params}.items()})
            for sub, vals in (ua.get("values") or {}).items():
                row.update({f"{p}@{sub}": v for p, v in vals.items()})
            row.update({f"margin_{k}": float(v) for k, v in (ua.get("margins") or {}).items()})
            row.update({f"estimate_{k}": float(v) for k, v in (ua.get("estimates") or {}).items()})
            row.update({f"term_{k}": v for k, v in (ua.get("terms") or {}).items()})
            row.update({f"constraint_{k}": v for k, v in zip(ua.get("constraint_names") or [],
                                                              ua.get("constraint_values") or [])})
            row["n_runs"], row["wall_s"] = ua.get("n_runs"), ua.get("wall_s")
            row["n_simulated"] = ua.get("n_simulated", ua.get("n_runs"))
            rows.append(row)
        offset += len(trials)
    return pd.DataFrame(rows)


def best_trial(trials: pd.DataFrame, races: pd.DataFrame | None = None,
               config: Mapping | None = None) -> pd.Series:
    """With a race (`racing.race`'s table): the race's winner, its trials-table row with the
    race's loss, held, seeds and the claims it gives up against Table 2 (`lost_vs_table2`).
    Without: the feasible complete trial with the smallest loss; if none is feasible, the
    complete trial with the smallest total constraint violation (then loss). Its `best_reason`
    says which."""
    done = trials[trials["state"] == "COMPLETE"].copy()
    if done.empty:
        raise ValueError("no complete trial in the study")
    if races is not None and len(races):
        ship = ((calibration_block(config) if config else {}).get("race") or {}).get("ship", "best")
        win = race_winner(races, ship)
        row = done[done["trial"] == int(win["trial"])].iloc[0].copy()
        last = races[races["level"] == win["level"]]
        where = (f"{len(last)} candidates on {int(win['n_seeds'])} new seeds {win['seeds']}, "
                 "ranked by claims held, then summed margins")
        n_parts = sum(1 for c in races if c.startswith("margin_"))
        if ship != "all_held":
            row["best_reason"] = f"the best of the race's last level ({where})"
        elif win["held"] == n_parts and bool(win["feasible"]):
            row["best_reason"] = (f"the best of the race's last level holding all {n_parts} weighed "
                                  f"parts by their bounds, feasible on the means ({where})")
        else:
            row["best_reason"] = (f"no candidate of the race's last level holds all {n_parts} "
                                  f"weighed parts by their bounds and is feasible ({where}): the "
                                  "search's start stays (race.ship: all_held)")
        for key in ("loss", "held", "tie", "feasible", "n_seeds", "seeds"):
            row[f"race_{key}"] = win[key]
        row["lost_vs_table2"] = " ".join(lost_claims(races, int(win["trial"])))
        return row
    feasible = done[done["feasible"].astype(bool)]
    if len(feasible):
        row = feasible.sort_values(["loss", "trial"]).iloc[0].copy()
        row["best_reason"] = "the feasible trial with the smallest loss"
    else:
        cols = [c for c in done if c.startswith("constraint_")]
        done["violation"] = done[cols].clip(lower=0).sum(axis=1)
        row = done.sort_values(["violation", "loss", "trial"]).iloc[0].copy()
        row["best_reason"] = "no trial is feasible: the trial with the smallest constraint violation"
    return row


def with_race(trials: pd.DataFrame, races: pd.DataFrame | None) -> pd.DataFrame:
    """trials.csv's table with, per race level r that re-ran a trial, race<r>_n_seeds,
    race<r>_seeds, race<r>_loss, race<r>_held, race<r>_feasible (the seeds behind each
    estimate: the search's own are in `seeds`)."""
    if races is None or races.empty:
        return trials
    out = trials.copy()
    for level, part in races.groupby("level"):
        cols = {k: f"race{int(level)}_{k}" for k in ("n_seeds", "seeds", "loss", "held", "feasible")}
        out = out.merge(part[["trial", *cols]].rename(columns=cols), on="trial", how="left")
    return out


def best_overlay(config: Mapping, best: pd.Series) -> dict:
    """The best trial as a config overlay (`snakemake --configfile best.yaml`): its values in the
    substrate blocks, and in every experiments block whose `set:` fixes a calibrated parameter
    (the Fmax sweep's Fcable, the Fcable sweep's Fmax) the calibrated value of the block's
    substrate, as the calibration's own scenes ran them (unless a scene with the same grid keys
    fixed it too)."""
    values = row_values(best)
    overlay: dict = {"substrates": values}
    scenes = calibration_block(config)["scenes"]
    exps = {}
    for name, blk in (config.get("experiments") or {}).items():
        subs = substrates_of(blk)
        fixed = dict(blk.get("set") or {})
        if len(subs) != 1 or subs[0] not in values:
            continue
        grid = set(blk.get("grid") or {})
        same = [sc for sc in scenes.values() if set(sc.get("grid") or {}) == grid]
        new = {}
        for key in fixed:
            if key in values[subs[0]] and not any(key in (sc.get("set") or {}) for sc in same):
                new[key] = values[subs[0]][key]
        if new:
            exps[name] = {"set": new}
    if exps:
        overlay["experiments"] = exps
    return overlay


def overlay_text(config: Mapping, best: pd.Series, overlay: Mapping) -> str:
    """best.yaml: a header saying what it is, then the overlay."""
    import yaml

    seeds = study_seeds(config, "calibration")
    head = [
        "# The calibrated parameter set (leadercells.studies.calibration.study; docs/calibration.md).",
        f"# Trial {int(best['trial'])} of study {calibration_block(config).get('study_name', 'calibration')!r}: "
        f"{best['best_reason']}.",
    ]
    if calibration_block(config).get("objective") == "held" and pd.notna(best.get("held")):
        head.append(f"# search: {int(best['held'])} of {len(calibration_block(config)['loss']['claims'])} "
                    f"claim margins held, loss {best['loss']:.4g}, log distance {best['distance']:.4g}"
                    f" on seeds {format_level(seeds.start)}-{seeds[-1]} (search range).")
        if "race_held" in best:
            lost = best.get("lost_vs_table2") or "none"
            head.append(f"# race: {int(best['race_held'])} held, loss {best['race_loss']:.4g} on "
                        f"seeds {best['race_seeds']}; held by Table 2 and given up: {lost}.")
    else:
        head.append(
            f"# loss {best['loss']:.4g} = claims loss {best['claims_loss']:.4g} + "
            f"{float(calibration_block(config)['loss'].get('distance_weight', 0.0)):g} x log distance "
            f"{best['distance']:.4g}; seeds {format_level(seeds.start)}-{seeds[-1]} (search range).")
    head += [
        "# Use: snakemake --cores 2 --configfile results/calibration/best.yaml (merged into the config).",
    ]
    return "\n".join(head) + "\n" + yaml.safe_dump(json.loads(json.dumps(overlay)), sort_keys=False)


def moves(config: Mapping, best: pd.Series) -> pd.DataFrame:
    """parameter, substrate, table2, calibrated, log2 ratio: each calibrated value against Table 2."""
    rows = []
    for col, v in best.items():
        if isinstance(col, str) and "@" in col and not col.startswith(NOT_VALUES) and pd.notna(v):
            p, sub = col.split("@", 1)
            t2 = table2_values(config, sub, [p])[p]
            rows.append({"parameter": p, "substrate": sub, "table2": t2, "calibrated": float(v),
                         "log2_ratio": math.log2(float(v) / t2)})
    return pd.DataFrame(rows)


def frame_runs(config: Mapping, overlay: Mapping, paths: Sequence[str]) -> tuple[dict, int]:
    """Simulate Table 2 and the overlay's calibrated values on every substrate of the scenes (the
    calibration's first seed, hours and set:) and write the run files to `paths` (Table 2 runs
    first, then the calibrated ones, substrates in `scene_substrates` order).
    Returns ({'Table 2': {substrate: path}, 'calibrated': {...}}, seed)."""
    from ...core.io import write_dataset
    from ...core.simulate import simulate
    from ...planning.experiments import snapshot_times

    block = calibration_block(config)
    subs = scene_substrates(config)
    seed = study_seeds(config, "calibration").start
    fixed = dict(block.get("set") or {})
    hours = float(block["hours"])
    if len(paths) != 2 * len(subs):
        raise ValueError(f"frame_runs: expected {2 * len(subs)} paths, got {len(paths)}")
    out: dict = {"Table 2": {}, "calibrated": {}}
    it = iter(paths)
    for label, over in (("Table 2", {}), ("calibrated", overlay.get("substrates") or {})):
        for sub in subs:
            path = next(it)
            ds = simulate(substrate=sub, seed=seed, hours=hours, config=config,
                          overrides={**dict(over.get(sub) or {}), **fixed},
                          record=snapshot_times(config, hours))
            write_dataset(ds, path)
            out[label][sub] = path
            print(f"{label}, {sub}: {path}", flush=True)
    return out, seed
