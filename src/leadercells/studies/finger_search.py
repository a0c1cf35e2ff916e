"""The search for fingers (docs/morphology.md, "Search for fingers"; the config's `finger_search:`
block, config/README.md): which of the model's own knobs grow multicellular fingers while claims
1-4's orders hold. Not part of the default run: `snakemake --cores 2 finger_search`.

The search is the calibration's machinery run arm by arm. An arm (`arms:`) is one setting of the
knobs that are not numbers on Table 2 (the curvature's stencil with Hmax read at that scale, its
smoothing, the cable's direction, the run's length); within an arm the calibration's optuna study
(``calibration.study.run_worker``: its sampler, its journal storage, its resume) moves the number
knobs (`parameters:`, factors on the base set: Fmax, Fcable, kappa, beta, sigma0, sigma1), each
trial run and scored by the calibration's trial (``calibration.trial``: every substrate on the same
seeds, claims by their one-sided bounds). ``arm_config`` builds the calibration config of an arm:
the block as a `calibration:` block (study `<study_name>.<arm>`, `set:` the block's and the arm's,
`hours:` the arm's), its analysis read at the run's end with d = `finger_cell_length`, the base
set (`base:`, an overlay like config/calibrated.yaml) in its substrate blocks. The race
(``calibration.racing.race``) then re-runs the best trials of every arm and the base set on new
seeds of the search range, each under its own arm's config.

The objective (``finger_loss``): claims first, fingers next. With P claim parts, held of them held
by their bounds, loss = (P - held) + 0.99 F + 0.009 T, T the calibration's tie term (summed bounds,
in [0, 1]) and F in [0, 1] the finger term: F = 0.8 shortfall + 0.2 (1 - min(1, L / length_target)),
shortfall the mean over substrates of max(0, 1 - fingers per sheet), L the mean length of the
fingers over every run. A finger is a finger of the finger measure (measure/finger_run.py's
finger_count) with d = finger_cell_length: with d = 25 um it is >= 50 um long, >= 50 um wide,
longer than wide, >= 5 cells. An infeasible trial (a sanity limit broken) adds P + 1 + v / (1 + v),
as in the calibration's held objective.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping

import numpy as np
import pandas as pd
import yaml

from ..config.params import FIELDS, ConfigError
from ..planning.schema import check_block
from ..planning.seeds import search_range, study_seeds
from .calibration import racing
from .calibration.block import row_values
from .calibration.study import run_worker, stage_studies
from .calibration.tables import trials_table
from .calibration.trial import (
    evaluate_trial,
    substrate_overlay,
    task_key,
    trial_result,
    trial_tasks,
)
from .calibration.validation import validate_calibration
from .search.evaluate import make_pool

__all__ = ["SUBSTRATE_KEYS", "arm_config", "arm_configs", "best_overlay", "best_row", "finger_loss",
           "finger_numbers", "make_evaluate", "race_search", "run_search", "score",
           "search_trials", "validate_finger_search"]

#: the block's keys the calibration block of an arm does not take
OWN_KEYS = ("arms", "base", "finger_cell_length", "length_target", "trials")
#: the model keys a substrate block carries (an arm's set of them goes per substrate in the overlay)
SUBSTRATE_KEYS = ("Fcable", "Fmax", "Hmax", "sigma0", "sigma1", "beta", "kappa")
#: weights of the objective's terms below one claim: fingers, then the claims' summed bounds
FINGER_WEIGHT, TIE_WEIGHT = 0.99, 0.009
#: within the finger term: the shortfall of fingers per sheet, then their length
SHORTFALL_WEIGHT = 0.8


def _block(config: Mapping) -> Mapping:
    return config["finger_search"]


def _arm(config: Mapping, name: str) -> Mapping:
    return next(a for a in _block(config)["arms"] if a["name"] == name)


def _base_substrates(config: Mapping) -> dict:
    """substrate -> {key: value} of the `base:` overlay ({} without one); ConfigError naming
    finger_search.base where it does not read."""
    path = _block(config).get("base")
    if path is None:
        return {}
    return {str(s): v for s, v in substrate_overlay(path, "finger_search.base").items()}


def arm_config(config: Mapping, arm: Mapping, objective: bool = True) -> dict:
    """The calibration config of one arm (the module's docstring); with `objective`, its
    calibration block carries `finger_objective` (what the finger loss reads besides the runs),
    so that the stored study's fingerprint holds it (the calibration's checks read the block
    without it)."""
    block = _block(config)
    hours = float(arm.get("hours", block["hours"]))
    cal = {k: copy.deepcopy(v) for k, v in block.items() if k not in OWN_KEYS}
    cal.update(hours=hours, trials=int(arm["trials"]), workers=1, objective="held",
               study_name=f"{block.get('study_name', 'finger_search')}.{arm['name']}",
               storage=block.get("storage", "results/finger_search/study.journal"),
               set={**dict(block.get("set") or {}), **dict(arm.get("set") or {})})
    if objective:                       # in the study's fingerprint: a changed objective is refused
        cal["finger_objective"] = {"length_target": float(block.get("length_target", 200.0)),
                                   "weights": [FINGER_WEIGHT, TIE_WEIGHT, SHORTFALL_WEIGHT]}
    out = {k: v for k, v in config.items() if k not in ("calibration", "finger_search")}
    out["substrates"] = {s: {**dict(v), **_base_substrates(config).get(s, {})}
                         for s, v in config["substrates"].items()}
    out["analysis"] = {**dict(config["analysis"]), "measure_time": hours,
                       "finger_cell_length": float(block["finger_cell_length"])}
    out["calibration"] = cal
    out["finger_search"] = block
    return out


def arm_configs(config: Mapping) -> dict[str, dict]:
    """arm name -> its calibration config, in the block's order."""
    return {a["name"]: arm_config(config, a) for a in _block(config)["arms"]}


def validate_finger_search(config: Mapping) -> None:
    """The `finger_search:` block against its schema, then each arm's calibration config by the
    calibration's own checks (their messages name finger_search.<key>); its seeds and the race's
    in seed_ranges.search. ConfigError naming the key, before any job."""
    block = config.get("finger_search")
    if block is None:
        return
    check_block(block, "finger_search")
    names = [a["name"] for a in block["arms"]]
    if len(set(names)) != len(names):
        raise ConfigError(f"finger_search.arms: names must differ, got {names}")
    lo, hi = search_range(config)
    seeds = study_seeds(config, "finger_search")
    if seeds[0] < lo or seeds[-1] > hi:
        raise ConfigError(f"finger_search.first_seed: seeds {seeds[0]}-{seeds[-1]} lie outside "
                          f"seed_ranges.search ({lo}-{hi})")
    _base_substrates(config)
    for arm in block["arms"]:
        for key in arm.get("set") or {}:
            if key not in FIELDS:
                raise ConfigError(f"finger_search.arms.{arm['name']}.set.{key}: not a model "
                                  "parameter (leadercells.config.params.FIELDS)")
        try:
            validate_calibration(arm_config(config, arm, objective=False))
        except ConfigError as err:
            raise ConfigError(str(err).replace("calibration.", "finger_search.")
                              + f" (arm {arm['name']})") from None


# --------------------------------------------------------------------------------------------
# The objective


def finger_numbers(tables: Mapping[str, pd.DataFrame], target: float) -> dict:
    """The finger numbers of a trial's runs (every scene's table; rows with the finger measure's
    columns): fingers_<substrate> (mean fingers per sheet), shortfall (mean over substrates of
    max(0, 1 - fingers per sheet)), finger_L (mean length of every finger, um; NaN without
    one), finger_L_max (the longest sheet mean), finger_W, finger_N, length_term, finger_term."""
    rows = pd.concat([t for t in tables.values() if len(t)], ignore_index=True)
    count = pd.to_numeric(rows.get("finger_count"), errors="coerce").fillna(0.0)
    per = count.groupby(rows["substrate"].astype(str)).mean()
    out = {f"fingers_{s}": float(v) for s, v in per.items()}
    shortfall = float(np.mean([max(0.0, 1.0 - v) for v in per.values])) if len(per) else 1.0

    def mean_of(col):
        v = pd.to_numeric(rows.get(col), errors="coerce")
        ok = v.notna() & (count > 0)
        return float((v[ok] * count[ok]).sum() / count[ok].sum()) if ok.any() else math.nan

    length = mean_of("finger_length")
    lmax = pd.to_numeric(rows.get("finger_length"), errors="coerce")
    length_term = 1.0 - min(1.0, length / target) if np.isfinite(length) else 1.0
    out.update(shortfall=shortfall, finger_L=length,
               finger_L_max=float(lmax.max()) if lmax.notna().any() else math.nan,
               finger_W=mean_of("finger_width"), finger_N=mean_of("finger_cells"),
               length_term=length_term,
               finger_term=SHORTFALL_WEIGHT * shortfall + (1 - SHORTFALL_WEIGHT) * length_term)
    return out


def finger_loss(n_parts: int, held: int, tie: float, finger_term: float, feasible: bool,
                violation: float = 0.0, cap: float = 1.0, floor: float = 10.0) -> float:
    """(P - held) + 0.99 finger_term + 0.009 (P cap - tie) / (P (cap + floor)), plus
    P + 1 + v / (1 + v) where infeasible: a trial holding more claims by their bounds ranks first
    whatever its fingers; among equal counts, more and longer fingers; then larger margins."""
    n = int(n_parts)
    tie_term = (n * cap - tie) / (n * (cap + floor)) if n else 0.0
    loss = (n - held) + FINGER_WEIGHT * min(max(finger_term, 0.0), 1.0) + TIE_WEIGHT * tie_term
    if not feasible:
        v = max(float(violation), 0.0) if np.isfinite(violation) else 1e12
        loss += n + 1 + v / (1.0 + v)
    return float(loss)


def _with_fingers(config: Mapping, tables: Mapping[str, pd.DataFrame], res: dict) -> dict:
    """`res` (a `trial_result`) with the finger objective as its loss; its finger numbers
    (`finger_numbers`) and the claims' own held loss in `extra`."""
    block = _block(config)
    loss = config["calibration"]["loss"]
    f = finger_numbers(tables, float(block.get("length_target", 200.0)))
    cons = res["constraints"]
    violation = float(sum(max(float(v), 0.0) if np.isfinite(v) else 1e12 for v in cons.values()))
    value = finger_loss(len(res["margins"]), res["held"], res["tie"], f["finger_term"],
                        res["feasible"], violation, float(loss.get("cap", 1.0)),
                        float(loss.get("floor", 10.0)))
    out = dict(res)
    out["extra"] = {**f, "claims_held_loss": res["loss"]}
    out["loss"], out["objective"] = value, [value]
    return out


def score(config: Mapping, tables: Mapping[str, pd.DataFrame], values: Mapping,
          on_means: bool = False) -> dict:
    """The race's score: `trial_result` with the finger objective (`_with_fingers`)."""
    return _with_fingers(config, tables, trial_result(config, tables, values, on_means=on_means))


def make_evaluate(processes: int = 1, pool=None):
    """evaluate(config, x) for ``run_worker``: the calibration's `evaluate_trial` (its runs
    cached by task), scored with the finger objective."""
    cache: dict = {}

    def evaluate(cfg, x):
        res = evaluate_trial(cfg, x, processes, pool, cache)
        rows = pd.DataFrame([cache[task_key(t)] for t in trial_tasks(cfg, res["values"])])
        tables = {n: rows[rows["scene"] == n].reset_index(drop=True)
                  for n in cfg["calibration"]["scenes"]}
        return _with_fingers(cfg, tables, res)

    return evaluate


# --------------------------------------------------------------------------------------------
# The search, its race, its tables


def run_search(config: Mapping, processes: int = 1, pool=None) -> int:
    """Every arm's study run to its trials (resumable: the calibration's journal storage; a
    killed search re-runs only the trial it was running). Returns the trials this call ran."""
    own = pool is None and processes > 1
    pool = make_pool(processes) if own else pool
    done = 0
    try:
        for cfg in arm_configs(config).values():
            done += run_worker(cfg, 0, evaluate=make_evaluate(processes, pool), processes=processes)
    finally:
        if own:
            pool.shutdown(cancel_futures=True)
    return done


def _plain(config: Mapping, arm: Mapping) -> bool:
    return not arm.get("set") and float(arm.get("hours", _block(config)["hours"])) == \
        float(_block(config)["hours"])


def search_trials(config: Mapping) -> pd.DataFrame:
    """Every arm's trials (``calibration.tables.trials_table``, numbered on across the arms) with
    `arm` and the finger numbers (`extra`). `table2` marks the base set itself (the first trial
    of an arm that sets nothing and runs the block's hours): the race's reference; another
    arm's first trial (the base set under the arm's setting) is a candidate like any other."""
    arms = _block(config)["arms"]
    cfgs = arm_configs(config)
    studies = [stage_studies(cfgs[a["name"]])[0] for a in arms]
    table = trials_table(studies)
    extra, names, plain = [], [], []
    for arm, study in zip(arms, studies, strict=True):
        for t in study.get_trials(deepcopy=False):
            extra.append(t.user_attrs.get("extra") or {})
            names.append(arm["name"])
            plain.append(_plain(config, arm))
    if table.empty:
        return table
    table.insert(1, "arm", names)
    first = table["table2"].astype(bool)
    table["table2"] = first & np.array(plain, dtype=bool)
    table["start"] = table["table2"]
    extras = pd.DataFrame(extra).apply(pd.to_numeric, errors="coerce")
    return pd.concat([table, extras.set_index(table.index)], axis=1)


def race_search(config: Mapping, trials: pd.DataFrame, processes: int = 1, pool=None) -> pd.DataFrame:
    """The calibration's race over every arm's trials, each candidate under its arm's config."""
    cfgs = arm_configs(config)
    first = next(iter(cfgs.values()))
    out = racing.race(first, trials, processes, pool, score=score,
                      config_of=lambda row: cfgs[row["arm"]])
    if len(out):
        out.insert(1, "arm", trials.set_index("trial").loc[out["trial"], "arm"].to_numpy())
    return out


def best_row(config: Mapping, trials: pd.DataFrame, races: pd.DataFrame | None) -> pd.Series:
    """The race's winner (`race.ship`, as the calibration's) with its race numbers, else the
    complete trial of the smallest loss."""
    done = trials[trials["state"] == "COMPLETE"]
    if races is not None and len(races):
        ship = (_block(config).get("race") or {}).get("ship", "best")
        win = racing.race_winner(races, ship)
        row = done[done["trial"] == int(win["trial"])].iloc[0].copy()
        for key, v in win.items():
            if key not in ("trial", "arm"):
                row[f"race_{key}"] = v
        row["lost_vs_base"] = " ".join(racing.lost_claims(races, int(win["trial"])))
        return row
    return done.sort_values(["loss", "trial"]).iloc[0].copy()


def best_overlay(config: Mapping, best: pd.Series) -> dict:
    """The best trial as a config overlay: the base set's substrate values with the trial's and
    its arm's per-substrate keys (`SUBSTRATE_KEYS`); the arm's other keys under model:; where its
    hours differ from analysis.measure_time, they become analysis.measure_time and the hours of
    every experiment shorter."""
    arm = _arm(config, best["arm"])
    subs = {s: dict(v) for s, v in _base_substrates(config).items()}
    for s, vals in row_values(best).items():
        subs.setdefault(s, {}).update(vals)
    model = {}
    for key, v in (arm.get("set") or {}).items():
        if key in SUBSTRATE_KEYS:
            for s in config["substrates"]:
                subs.setdefault(s, {})[key] = v
        else:
            model[key] = v
    out: dict = {"substrates": subs}
    if model:
        out["model"] = model
    hours = float(arm.get("hours", _block(config)["hours"]))
    if hours != float(config["analysis"]["measure_time"]):
        # read at the arm's run length: every experiment runs at least that long
        out["analysis"] = {"measure_time": hours}
        out["experiments"] = {n: {"hours": hours} for n, blk in (config.get("experiments") or {}).items()
                              if float(blk["hours"]) < hours}
    return out


def overlay_text(config: Mapping, best: pd.Series, overlay: Mapping) -> str:
    """config/finger_search_best.yaml: a header saying what it is and what it scored, then the
    overlay."""
    import json

    block = _block(config)
    seeds = study_seeds(config, "finger_search")
    n = len(block["loss"]["claims"])
    subs = [s for s in config["substrates"] if f"fingers_{s}" in best.index]
    head = [
        "# The finger search's best set (docs/morphology.md, \"Search for fingers\").",
        "# Written by rule finger_search_tables (results/finger_search/best.yaml).",
        f"# Trial {int(best['trial'])}, arm {best['arm']!r}, set {_arm(config, best['arm']).get('set') or {}}.",
        f"# search (seeds {seeds[0]}-{seeds[-1]}): {int(best['held'])} of {n} claim parts held by their "
        f"bounds; fingers per sheet " + ", ".join(f"{s} {best[f'fingers_{s}']:.2f}" for s in subs)
        + f"; mean L {best['finger_L']:.0f} um (d = {block['finger_cell_length']:g} um).",
    ]
    if "race_held" in best:
        fs = ", ".join(f"{s} {best.get(f'race_fingers_{s}', math.nan):.2f}" for s in subs)
        head.append(f"# race (seeds {best['race_seeds']}): {int(best['race_held'])} of {n} held, "
                    f"fingers per sheet {fs}; mean L {best.get('race_finger_L', math.nan):.0f} um; "
                    f"held by the base set and given up: {best.get('lost_vs_base') or 'none'}.")
    head.append("# Use: snakemake --cores 2 --configfile config/finger_search_best.yaml; judged on "
                "held-out seeds only by the lead (docs/heldout_ledger.csv).")
    return "\n".join(head) + "\n" + yaml.safe_dump(json.loads(json.dumps(overlay)), sort_keys=False)


