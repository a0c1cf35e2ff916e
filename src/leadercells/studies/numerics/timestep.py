"""The time-step check: the cheapest (scheme, dt) whose 16 h statistics match the 1-minute runs.

Declared by `numerics.timestep` (config/README.md) and run on demand (`snakemake --cores 2
timestep`); its verdict sets the `dt` of the experiments that may use it (docs/numerics.md).

Design. For each substrate, an ensemble of `seeds` independent 16 h runs at the reference
setting (the model defaults: exponential integrator, dt = 1 min) and at each candidate (a dt
with the refresh intervals it needs, as model overrides). Every observable of an experiment's
summary.csv (`measure.columns.COMPARED`: leader %, area, velocities, cell and detached counts, the
morphology) is compared with the reference by the project's two-sample test
(`leadercells.stats.anova_bonferroni`, Student t for two groups), at a family-wise `alpha`
Bonferroni-corrected over every (observable, substrate) test of the candidate. A candidate
*passes* when no test rejects AND every test could have seen a difference of `effect_sd`
run-to-run standard deviations with `power` (its smallest detectable difference at the
corrected level is at most effect_sd x the pooled sd); if a test lacks that power the verdict
is *underpowered* (more seeds needed), never a pass. Constant observables (the same value in
every run of both arms) compare as equal when the values are equal. A check that can fail: a
candidate whose statistics move by a run-to-run sd is rejected with probability `power`.

The runs draw seeds `first_seed` .. `first_seed + seeds - 1` from the search range of
`seed_ranges:` (the check chooses: it is a search, held out from every verdict; `seeds`
checks it at start) and a stream per setting (the CRC-32 of its name).
Units: h, um.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ...config.params import ConfigError, resolve_params
from ...core.frames import record_frames
from ...measure.columns import COMPARED
from ...model.streams import named_stream
from ...planning.fingerprint import fingerprint, section
from ...planning.schema import check_block
from .plan import dt_label

if TYPE_CHECKING:
    import pandas as pd

REFERENCE = "reference"


@dataclass(frozen=True)
class TimestepPlan:
    """The check's settings: name -> model overrides (the reference first), seeds, the test."""

    substrates: list
    seeds: list
    hours: float
    seeds_per_job: int
    settings: dict = field(hash=False)
    alpha: float = 0.05
    power: float = 0.8
    effect_sd: float = 1.0

    def jobs(self) -> list[tuple[str, str, int]]:
        """(setting, substrate, chunk) of every job: `seeds_per_job` seeds each."""
        n = -(-len(self.seeds) // self.seeds_per_job)
        return [(s, sub, c) for s in self.settings for sub in self.substrates for c in range(n)]

    def chunk_seeds(self, chunk: int) -> list[int]:
        return self.seeds[chunk * self.seeds_per_job:(chunk + 1) * self.seeds_per_job]


def timestep_fingerprint(config: Mapping, substrate: str) -> dict:
    """What decides a time-step check job on ``substrate`` (the workflow's rerun trigger): the
    model, the substrate block, the analysis block and the check's block."""
    return fingerprint(model=section(config, "model"),
                       substrate=section(config, "substrates", substrate),
                       analysis=section(config, "analysis"),
                       check=section(config, "numerics", "timestep"))


def setting_stream(name: str) -> int:
    """The random stream of a setting's runs: each setting its own, the reference too."""
    return named_stream(f"timestep:{name}")


def timestep_plan(config: Mapping) -> TimestepPlan | None:
    """The `numerics.timestep` block as a plan (None without one); ConfigError naming the key."""
    block = (config.get("numerics") or {}).get("timestep")
    if block is None:
        return None
    where = "numerics.timestep"
    check_block(block, "numerics", "timestep")   # keys, types, minima: the schema
    subs = block["substrates"]
    for s in subs:
        if s not in (config.get("substrates") or {}):
            raise ConfigError(f"{where}.substrates: {s!r} is not under substrates:")
    from ...planning.seeds import study_seeds

    n, per = block.get("seeds"), block.get("seeds_per_job", 6)
    first = block.get("first_seed", study_seeds(config, "numerics.timestep").start)
    hours = float(block.get("hours", 16.0))
    measure_time = float(config["analysis"]["measure_time"])
    if hours < measure_time:
        raise ConfigError(f"{where}.hours: {hours} h is shorter than analysis.measure_time")
    cands = block["candidates"]
    settings = {REFERENCE: dict(block.get("reference") or {})}
    for name, over in cands.items():
        if name == REFERENCE:
            raise ConfigError(f"{where}.candidates.{name}: the name is taken by the reference")
        settings[str(name)] = dict(over)
    for name, over in settings.items():
        where_s = f"{where}.{'reference' if name == REFERENCE else 'candidates.' + name}"
        for s in subs:
            try:
                p = resolve_params(config, s, over)
            except ConfigError as err:
                raise ConfigError(f"{where_s} ({s}): {err}") from None
            for t, what in ((hours, "hours"), (measure_time, "analysis.measure_time"),
                            (float(config["analysis"]["piv_interval"]), "analysis.piv_interval")):
                k = t / p.dt
                if abs(k - round(k)) > 1e-6 * max(1.0, k):
                    raise ConfigError(f"{where_s}: dt = {dt_label(p.dt)} h does not divide {what}"
                                      f" = {t:g} h")
    alpha, power = float(block.get("alpha", 0.05)), float(block.get("power", 0.8))
    effect = float(block.get("effect_sd", 1.0))
    return TimestepPlan(list(subs), list(range(first, first + n)), hours, per, settings,
                        alpha, power, effect)


def run_timestep_job(config: Mapping, plan: TimestepPlan, setting: str, substrate: str,
                     chunk: int) -> pd.DataFrame:
    """The summary row (observables at analysis.measure_time) of each run of one job, plus its
    labels and the loop's wall time: one simulation after another, in this process."""
    import pandas as pd

    from ...core.simulate import simulate
    from ...measure.summary import measure_summary

    analysis = config["analysis"]
    t = float(analysis["measure_time"])
    over = plan.settings[setting]
    p = resolve_params(config, substrate, over)
    frames = record_frames(plan.hours, t, analysis["piv_interval"], p.dt)
    rows = []
    for seed in plan.chunk_seeds(chunk):
        ds = simulate(substrate, seed, plan.hours, params=p, record=frames,
                      stream=setting_stream(setting))
        values = measure_summary(ds, analysis)
        rows.append({"setting": setting, "substrate": substrate, "seed": seed,
                     "dt": p.dt, "dt_label": dt_label(p.dt), "wall_time_s": ds.attrs["wall_time_s"],
                     "steps": int(ds.attrs["steps"]), **values})
    return pd.DataFrame(rows)


def timestep_verdicts(runs: pd.DataFrame, plan: TimestepPlan) -> pd.DataFrame:
    """One row per (candidate, observable, substrate): the test against the reference, and per
    candidate the verdict (columns: setting, substrate, observable, n_ref, n, mean_ref, mean,
    sd_pooled, diff_sd (difference in pooled sds), p, alpha_corrected, min_detectable,
    detectable_sd, rejects, powered, verdict, cost_ratio (the candidate's mean loop wall time
    over the reference's))."""
    import pandas as pd

    from ...stats import anova_bonferroni, pooled_sd

    cands = [s for s in plan.settings if s != REFERENCE]
    m = len(COMPARED) * len(plan.substrates)
    level = plan.alpha / m
    rows = []
    for cand in cands:
        for sub in plan.substrates:
            part = runs[(runs["substrate"] == sub) & runs["setting"].isin([REFERENCE, cand])]
            ref, new = part[part["setting"] == REFERENCE], part[part["setting"] == cand]
            for obs in COMPARED:
                a = pd.to_numeric(ref[obs], errors="coerce").to_numpy(float)
                b = pd.to_numeric(new[obs], errors="coerce").to_numpy(float)
                a, b = a[np.isfinite(a)], b[np.isfinite(b)]
                sd = pooled_sd(a, b)
                row = {"setting": cand, "substrate": sub, "observable": obs, "n_ref": len(a),
                       "n": len(b), "mean_ref": a.mean() if len(a) else np.nan,
                       "mean": b.mean() if len(b) else np.nan, "sd_pooled": sd,
                       "alpha_corrected": level}
                row["diff_sd"] = (row["mean"] - row["mean_ref"]) / sd if sd > 0 else np.nan
                if len(a) < 2 or len(b) < 2:                     # too few runs to test
                    row.update(p=np.nan, min_detectable=np.nan, detectable_sd=np.nan,
                               rejects=False, powered=False)
                elif sd == 0:                                    # constant in both arms
                    same = bool(np.all(a == b[0]))
                    row.update(p=1.0 if same else 0.0, min_detectable=0.0, detectable_sd=0.0,
                               rejects=not same, powered=True)
                else:
                    t = anova_bonferroni(part.assign(_v=pd.to_numeric(part[obs], errors="coerce")),
                                         "setting", "_v", alpha=level, measurement=obs)
                    pw = t[t["test"] == "pairwise"].iloc[0]
                    p = float(pw["p"])
                    md = float(pw["min_detectable"]) if np.isfinite(pw["min_detectable"]) else \
                        _detectable(len(a), len(b), sd, level, plan.power)
                    row.update(p=p, min_detectable=md,
                               detectable_sd=md / sd if sd > 0 else np.nan,
                               rejects=bool(np.isfinite(p) and p < level),
                               powered=bool(sd > 0 and md <= plan.effect_sd * sd))
                rows.append(row)
    out = pd.DataFrame(rows)
    wall = runs.groupby("setting")["wall_time_s"].mean()
    verdict = {}
    for cand in cands:
        rs = out[out["setting"] == cand]
        verdict[cand] = ("rejected" if rs["rejects"].any() else
                         "pass" if rs["powered"].all() else "underpowered")
    out["verdict"] = out["setting"].map(verdict)
    out["cost_ratio"] = out["setting"].map(wall / wall[REFERENCE])
    return out


def cheapest_passing(verdicts: pd.DataFrame) -> str | None:
    """The candidate that passed at the lowest cost, or None."""
    ok = verdicts[verdicts["verdict"] == "pass"]
    if ok.empty:
        return None
    return str(ok.sort_values("cost_ratio").iloc[0]["setting"])


def _detectable(na: int, nb: int, sd: float, alpha: float, power: float) -> float:
    from ...stats import detectable_ttest

    return detectable_ttest(na, nb, sd, alpha, power) if sd > 0 else np.nan
