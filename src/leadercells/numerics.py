"""The numerics study: speed against accuracy of the time step, the integrator and the shortcuts.

Declared by the `numerics:` block of the config (config/README.md) and run by the workflow
(workflow/rules/numerics.smk); what it found is docs/numerics.md. Three measurements:

* **pathwise error** (all substrates of `numerics.pathwise`): every scheme x dt of the ladder, and
  every shortcut variant at the default dt, runs over a short window (division off, T0 = 1e12, so
  the cell count is fixed) from the same Table 1 seeding and with the *same* Ornstein-Uhlenbeck
  noise path (standard normals drawn on the finest dt, combined by `simulate.coarse_noise` for a
  coarser one). Error = RMS over cells of the position difference at the window end (um), and of
  the velocity difference (um/h), against two references at the finest dt with the reference
  scheme: the *ladder reference* (the same shortcuts, at the same physical refresh interval:
  the error of the time step alone) and the *full scene* (every shortcut off: border and density
  refreshed every step, the exact pair-sum density: the error of everything a run leaves out).
  Also the median over cells and the count of cells off by more than `jump_um`: the few cells
  whose discontinuous force events (a neighbour crossing r_cut, a sector switch, a border
  change) fell on a different step dominate the RMS.
* **statistical error** (one substrate, several seeds, `numerics.statistical.hours` h): for each
  measurement of `measure_run`, |mean - mean_ref| / sd_ref over seeds against a reference
  ensemble at `reference_dt`. With n seeds on each side the standard error of that ratio is
  about sqrt(2/n) (0.58 for 6 seeds): the *resolution*; a setting is "consistent with the
  reference" when every measurement's difference is within the Bonferroni-corrected two-sided
  normal bound (`significance`) of its standard error. Each setting's runs use their own random
  stream (`stat_stream`), so the ensembles are independent.
* **cost**: the time loop's wall time (attrs `wall_time_s`) per simulated hour.

On the dt ladders the border and density refresh intervals are held at the default's *physical*
interval (model.border_interval x model.dt, 5 min by default), converted to whole steps
(`refresh_steps`); a dt that does not divide it gets the nearest whole number of steps (at least
one), and the table says which (`border_interval_h`).

Stability: the largest stable dt of each ladder against 2/(alpha + 2 beta) and against the bound
of the actual neighbour graph (`linear_rates`, `linear_bound`), and each failure's time and growth
per step of the largest speed (`failure_info`, `growth_factor`) against the linear prediction
(`amplification`, `linear_growth`).

Pure functions (no simulation): `parse_dt`, `study_plan` and its settings, `validate_numerics`,
`refresh_steps`, `pathwise_error(_stats)`, `statistical_error`, `observed_order`, `pareto_front`,
`amplification`, `linear_growth`, `linear_bound`, `growth_factor`, `failure_info`,
`stability_summary`, `settings_table`, `orders_table`, `build_tables`. The runners
`run_pathwise_group` and `run_statistical_job` call the simulator; the workflow scripts are thin
adapters around them.
Units: um, h.
"""

from __future__ import annotations

import math
import re
import time
import warnings
import zlib
from dataclasses import dataclass, field
from typing import Any, Mapping, Sequence

import numpy as np
import pandas as pd

from .params import ConfigError, parse_number, resolve_params

__all__ = [
    "SCHEMES",
    "SHORTCUT_KEYS",
    "Setting",
    "StatJob",
    "Plan",
    "parse_dt",
    "dt_label",
    "refresh_steps",
    "study_plan",
    "validate_numerics",
    "job_fingerprint",
    "stat_frames",
    "stat_stream",
    "linear_rates",
    "linear_bound",
    "linear_growth",
    "pathwise_error_stats",
    "pathwise_error",
    "statistical_error",
    "observed_order",
    "pareto_front",
    "amplification",
    "growth_factor",
    "failure_info",
    "stability_summary",
    "settings_table",
    "orders_table",
    "run_pathwise_group",
    "run_statistical_job",
    "build_tables",
]

SCHEMES = ("exponential", "euler_maruyama", "heun")
#: The step shortcuts the study varies (model knobs); the table has one column each.
SHORTCUT_KEYS = ("border_interval", "border_method", "density_interval", "density_method",
                 "density_grid", "neighbour_skin", "bending")
#: Knobs that hold a physical interval in steps: converted on the dt ladders.
INTERVAL_KEYS = ("border_interval", "density_interval")
#: spawn key of the numerics noise stream (disjoint from the simulator's (substrate, stream, i)).
NOISE_STREAM = 1000
PATHWISE_T0 = 1e12  # h: division off in the pathwise window (fixed cell count)
MEASUREMENTS = ("leader_pct_border", "normalised_area", "radial_velocity", "piv_velocity",
                "n_cells", "detached_pct")


# ---------------------------------------------------------------------------------------------
# dt values and labels


def parse_dt(value: Any, where: str = "dt") -> float:
    """A time step (h) from a number or a fraction string such as '1/60' (`params.parse_number`)."""
    dt = parse_number(value, where)
    if not dt > 0:
        raise ConfigError(f"{where}: expected a time step > 0 h, got {value!r}")
    return dt


def dt_label(dt: float, sep: str = "/") -> str:
    """'1/60' for dt = 1/60 h (when 1/dt is a whole number), else '0.002'."""
    k = 1.0 / dt
    if abs(k - round(k)) < 1e-6 * k:
        return f"1{sep}{int(round(k))}"
    return f"{dt:g}"


def _multiple(a: float, b: float) -> int | None:
    """a / b if it is a whole number (relative tolerance 1e-6), else None."""
    r = a / b
    return int(round(r)) if abs(r - round(r)) <= 1e-6 * max(1.0, r) and round(r) >= 1 else None


def refresh_steps(interval_h: float, dt: float) -> int:
    """Whole steps of `dt` nearest to a physical refresh interval (h), at least 1."""
    return max(1, int(math.floor(interval_h / dt + 0.5 + 1e-9)))


# ---------------------------------------------------------------------------------------------
# The plan


@dataclass(frozen=True)
class Setting:
    """One numerical setting: scheme, dt and the shortcut knobs (model overrides).

    kind: 'dt' (a point of the dt ladder, shortcuts at the default's physical interval),
    'shortcut' (a variant of the default at the default dt), 'full_scene' (every shortcut off,
    the pathwise reference of everything). label: the shortcut label ('default' on the ladders,
    e.g. 'border_interval=20' for a variant). name: the file-safe identifier.
    """

    scheme: str
    dt: float
    kind: str
    label: str
    knobs: tuple = field(default=())

    @property
    def name(self) -> str:
        base = f"{self.scheme}_dt{dt_label(self.dt, '-')}"
        return base if self.label == "default" else base + "_" + _slug(self.label)

    def overrides(self) -> dict:
        return {"integrator": self.scheme, "dt": self.dt, **dict(self.knobs)}

    def knob(self, key: str):
        return dict(self.knobs).get(key)


def _slug(label: str) -> str:
    return re.sub(r"[^A-Za-z0-9.+-]+", "_", label.replace("=", "-")).strip("_")


def _fmt(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float) and v.is_integer():
        return str(int(v))
    return str(v)


@dataclass(frozen=True)
class StatJob:
    """A group of seeds of one statistical setting: one workflow job."""

    setting: Setting
    seeds: tuple

    @property
    def name(self) -> str:
        return f"{self.setting.name}_seeds{self.seeds[0]}-{self.seeds[-1]}"


@dataclass
class Plan:
    """Everything the `numerics:` block asks for (see `study_plan`)."""

    default: dict                       # the model's shortcut knobs, scheme and dt
    reference_scheme: str
    # pathwise
    substrates: list
    seeds: list
    window: float
    dt_fine: float
    ladder_reference: Setting
    full_scene: Setting
    pathwise: list                      # Settings run in every pathwise group (references first)
    # statistical
    stat_substrate: str
    stat_seeds: list
    stat_hours: float
    measure_time: float
    piv_interval: float
    stat_reference: Setting
    statistical: list                   # Settings (reference first)
    stat_jobs: list
    measurements: list
    significance: float
    order_min_ratio: float
    order_max_dt: float
    jump_um: float
    step_cost: dict

    def pathwise_groups(self) -> list[tuple[str, int]]:
        return [(s, seed) for s in self.substrates for seed in self.seeds]

    def stat_job(self, name: str) -> StatJob:
        for job in self.stat_jobs:
            if job.name == name:
                return job
        raise KeyError(f"numerics: no statistical job named {name!r}")


def _default_knobs(config: Mapping) -> dict:
    """The default model's scheme, dt and shortcut knobs (config `model:` over Params)."""
    subs = list((config.get("substrates") or {}))
    p = resolve_params(config, subs[0]) if subs else None
    base = {k: getattr(p, k) for k in SHORTCUT_KEYS}
    base["integrator"], base["dt"] = p.integrator, p.dt
    return base


def _ladder_setting(scheme: str, dt: float, default: dict, kind: str = "dt") -> Setting:
    knobs = {k: default[k] for k in SHORTCUT_KEYS}
    for key in INTERVAL_KEYS:
        knobs[key] = refresh_steps(default[key] * default["dt"], dt)
    return Setting(scheme, dt, kind, "default", tuple(sorted(knobs.items())))


def _variant(scheme: str, dt: float, default: dict, change: Mapping, kind: str) -> Setting:
    knobs = {k: default[k] for k in SHORTCUT_KEYS}
    for key in INTERVAL_KEYS:
        knobs[key] = refresh_steps(default[key] * default["dt"], dt)
    base = dict(knobs)
    knobs.update(change)
    diff = {k: v for k, v in knobs.items() if base.get(k) != v}
    label = ", ".join(f"{k}={_fmt(v)}" for k, v in diff.items()) or "default"
    return Setting(scheme, dt, kind, label, tuple(sorted(knobs.items())))


def _dedupe(settings: Sequence[Setting]) -> list[Setting]:
    seen, out = set(), []
    for s in settings:
        key = (s.scheme, round(s.dt, 12), s.knobs)
        if key not in seen:
            seen.add(key)
            out.append(s)
    return out


def _scheme_ladders(raw, schemes: Sequence[str], where: str) -> dict[str, list[float]]:
    """A dt ladder given as one list (every scheme) or as scheme -> list."""
    if isinstance(raw, Mapping):
        out = {}
        for scheme, values in raw.items():
            if scheme not in SCHEMES:
                raise ConfigError(f"{where}.{scheme}: unknown scheme (expected one of "
                                  f"{', '.join(SCHEMES)})")
            out[scheme] = [parse_dt(v, f"{where}.{scheme}[{i}]")
                           for i, v in enumerate(values or [])]
        return out
    if not isinstance(raw, (list, tuple)):
        raise ConfigError(f"{where}: expected a list of time steps or a mapping scheme -> list")
    dts = [parse_dt(v, f"{where}[{i}]") for i, v in enumerate(raw)]
    return {scheme: list(dts) for scheme in schemes}


def _get(block: Mapping, key: str, where: str):
    if not isinstance(block, Mapping) or key not in block:
        raise ConfigError(f"{where}.{key}: missing")
    return block[key]


def study_plan(config: Mapping) -> Plan:
    """The study's runs from the config's `numerics:` block (ConfigError naming the key if bad).

    Pathwise: for every scheme and dt of `pathwise.dt` a ladder setting; the ladder reference
    (reference scheme at the smallest dt) and the full scene (reference scheme, smallest dt,
    `full_scene` knobs); every `pathwise.shortcuts` variant of the default (model integrator and
    dt). Statistical: the reference ensemble (reference scheme at `reference_dt`), the ladders
    `statistical.dt` per scheme, and the `statistical.shortcuts` variants; seeds in jobs of
    `seeds_per_job`.
    """
    num = config.get("numerics")
    if not isinstance(num, Mapping):
        raise ConfigError("numerics: expected a mapping (see config/README.md)")
    default = _default_knobs(config)
    schemes = list(num.get("schemes", SCHEMES))
    for s in schemes:
        if s not in SCHEMES:
            raise ConfigError(f"numerics.schemes: expected some of {', '.join(SCHEMES)}, got {s!r}")
    ref_scheme = num.get("reference_scheme", "exponential")
    if ref_scheme not in SCHEMES:
        raise ConfigError(f"numerics.reference_scheme: expected one of {', '.join(SCHEMES)}, "
                          f"got {ref_scheme!r}")

    pw = _get(num, "pathwise", "numerics")
    where = "numerics.pathwise"
    substrates = list(_get(pw, "substrates", where))
    n_seeds = _get(pw, "seeds", where)
    window = parse_dt(_get(pw, "window", where), f"{where}.window")
    raw = _get(pw, "dt", where)
    per_scheme = _scheme_ladders(raw, schemes, f"{where}.dt")
    dts = [dt for values in per_scheme.values() for dt in values]
    if not dts:
        raise ConfigError(f"{where}.dt: expected a non-empty list of time steps")
    dt_fine = min(dts)
    ladder_ref = _ladder_setting(ref_scheme, dt_fine, default, "dt")
    full = _variant(ref_scheme, dt_fine, default, dict(pw.get("full_scene") or {}), "full_scene")
    full = Setting(full.scheme, full.dt, "full_scene", "full scene", full.knobs)
    ladder = [_ladder_setting(s, dt, default) for s, values in per_scheme.items()
              for dt in sorted(values)]
    shortcuts = [_variant(default["integrator"], default["dt"], default, dict(v), "shortcut")
                 for v in (pw.get("shortcuts") or [])]
    default_setting = _ladder_setting(default["integrator"], default["dt"], default)
    pathwise = _dedupe([ladder_ref, full] + ladder + [default_setting] + shortcuts)

    st = _get(num, "statistical", "numerics")
    where = "numerics.statistical"
    stat_sub = _get(st, "substrate", where)
    stat_seeds = _get(st, "seeds", where)
    per_job = int(st.get("seeds_per_job", stat_seeds))
    analysis = config.get("analysis") or {}
    measure_time = float(analysis.get("measure_time", 16.0))
    piv = float(analysis.get("piv_interval", 1 / 6))
    hours = float(st.get("hours", measure_time))
    ref_dt = parse_dt(_get(st, "reference_dt", where), f"{where}.reference_dt")
    stat_ref = _ladder_setting(ref_scheme, ref_dt, default)
    stat = [stat_ref]
    for scheme, values in _scheme_ladders(st.get("dt") or {}, schemes, f"{where}.dt").items():
        stat += [_ladder_setting(scheme, dt, default) for dt in values]
    stat += [_variant(default["integrator"], default["dt"], default, dict(v), "shortcut")
             for v in (st.get("shortcuts") or [])]
    stat = _dedupe(stat)
    seeds = list(range(int(stat_seeds)))
    jobs = [StatJob(s, tuple(seeds[i:i + per_job])) for s in stat
            for i in range(0, len(seeds), max(1, per_job))]
    order = num.get("order_fit") or {}
    return Plan(
        default=default, reference_scheme=ref_scheme, substrates=substrates,
        seeds=list(range(int(n_seeds))), window=window, dt_fine=dt_fine,
        ladder_reference=ladder_ref, full_scene=full, pathwise=pathwise,
        stat_substrate=stat_sub, stat_seeds=seeds, stat_hours=hours, measure_time=measure_time,
        piv_interval=piv, stat_reference=stat_ref, statistical=stat, stat_jobs=jobs,
        measurements=list(st.get("measurements", MEASUREMENTS)),
        significance=float(st.get("significance", 0.05)),
        order_min_ratio=float(order.get("min_ratio", 1.0)),
        order_max_dt=parse_dt(order["max_dt"], "numerics.order_fit.max_dt")
        if "max_dt" in order else math.inf,
        jump_um=float(pw.get("jump_um", 1.0)),
        step_cost=dict(num.get("step_cost") or {}),
    )


def _setting_spec(s: Setting) -> dict:
    return {"name": s.name, "scheme": s.scheme, "dt": s.dt, "knobs": dict(s.knobs)}


def job_fingerprint(config: Mapping, plan: Plan, job: str) -> dict:
    """What decides one numerics job's output (the workflow's rerun trigger).

    job: 'pathwise:<substrate>:<seed>' or 'statistical:<job name>'. The settings the job runs,
    the window or hours and frames, and the config sections its runs resolve parameters from
    (model, the substrate block, and analysis for the measurements): an edit of the numerics
    block reruns only the jobs it changes.
    """
    subs = config.get("substrates") or {}
    kind, _, rest = job.partition(":")
    if kind == "pathwise":
        sub, seed = rest.rsplit(":", 1)
        return {"model": config.get("model"), "substrate": subs.get(sub), "seed": int(seed),
                "window": plan.window, "noise_dt": plan.dt_fine, "jump_um": plan.jump_um,
                "settings": [_setting_spec(s) for s in plan.pathwise],
                "full_scene": plan.full_scene.name, "ladder_reference": plan.ladder_reference.name}
    j = plan.stat_job(rest)
    return {"model": config.get("model"), "substrate": subs.get(plan.stat_substrate),
            "setting": _setting_spec(j.setting), "seeds": list(j.seeds),
            "stream": stat_stream(j.setting, plan), "hours": plan.stat_hours,
            "frames": stat_frames(plan, j.setting.dt), "analysis": config.get("analysis"),
            "measurements": plan.measurements}


def stat_stream(s: Setting, plan: Plan) -> int:
    """The random stream of a statistical setting's runs: 0 for the reference, else a number
    from the setting's name, so every setting's ensemble is independent of the others (settings
    at the same dt would otherwise share their noise and division draws)."""
    return 0 if s == plan.stat_reference else 1 + zlib.crc32(s.name.encode()) % (2 ** 30)


def stat_frames(plan: Plan, dt: float) -> list[float]:
    """Frames of a statistical run: 0, t - piv_interval and t on the dt grid (nearest), hours."""
    t = plan.measure_time
    piv = round((t - plan.piv_interval) / dt) * dt
    frames = [0.0, piv, t]
    if plan.stat_hours > t + 1e-9:
        frames.append(plan.stat_hours)
    return frames


def validate_numerics(config: Mapping) -> Plan:
    """Check the `numerics:` block before any job: ConfigError naming the key. Returns the plan.

    Substrates exist; the pathwise window and every dt are whole multiples of the smallest dt
    (the noise grid), the window a whole multiple of every dt; the statistical hours and
    analysis.measure_time are whole multiples of each statistical dt; every setting resolves.
    """
    plan = study_plan(config)
    subs = config.get("substrates") or {}
    for s in plan.substrates + [plan.stat_substrate]:
        if s not in subs:
            raise ConfigError(f"numerics: substrate {s!r} is not under substrates: "
                              f"(known: {', '.join(subs)})")
    if not plan.substrates:
        raise ConfigError("numerics.pathwise.substrates: expected a non-empty list")
    for s in plan.pathwise:
        if _multiple(s.dt, plan.dt_fine) is None:
            raise ConfigError(f"numerics.pathwise.dt: {dt_label(s.dt)} h is not a whole multiple "
                              f"of the smallest dt {dt_label(plan.dt_fine)} h (the noise grid)")
        if _multiple(plan.window, s.dt) is None:
            raise ConfigError(f"numerics.pathwise.window: {plan.window} h is not a whole multiple "
                              f"of dt = {dt_label(s.dt)} h")
    if plan.stat_hours < plan.measure_time:
        raise ConfigError(f"numerics.statistical.hours: {plan.stat_hours} h is shorter than "
                          f"analysis.measure_time = {plan.measure_time} h")
    for s in plan.statistical:
        for what, value in (("hours", plan.stat_hours), ("analysis.measure_time",
                                                          plan.measure_time)):
            if _multiple(value, s.dt) is None:
                raise ConfigError(f"numerics.statistical: {what} = {value} h is not a whole "
                                  f"multiple of dt = {dt_label(s.dt)} h ({s.name})")
    checks = [(sub, s, {"T0": PATHWISE_T0, "record_interval": plan.window})
              for sub in plan.substrates for s in plan.pathwise]
    checks += [(plan.stat_substrate, s, {"record_interval": plan.stat_hours})
               for s in plan.statistical]
    for sub, s, extra in checks:
        try:
            resolve_params(config, sub, {**s.overrides(), **extra})
        except ConfigError as err:
            raise ConfigError(f"numerics ({s.name}, substrate {sub}): {err}") from err
    if not 0 < plan.significance < 1:
        raise ConfigError(f"numerics.statistical.significance: expected a value in (0, 1), got "
                          f"{plan.significance!r}")
    return plan


# ---------------------------------------------------------------------------------------------
# Errors, orders, fronts


def pathwise_error(x: np.ndarray, x_ref: np.ndarray) -> float:
    """RMS over cells of |x_i - x_ref_i| (same cells, same order), in the units of x.

    x, x_ref: (N, 2). NaN if either has non-finite entries or the shapes differ.
    """
    x, x_ref = np.asarray(x, float), np.asarray(x_ref, float)
    if x.shape != x_ref.shape or not (np.isfinite(x).all() and np.isfinite(x_ref).all()):
        return float("nan")
    return float(np.sqrt(np.mean(np.sum((x - x_ref) ** 2, axis=-1))))


def pathwise_error_stats(x: np.ndarray, x_ref: np.ndarray, jump: float = 1.0) -> dict:
    """rms (`pathwise_error`), median and max over cells of |x_i - x_ref_i|, and n_jump: the
    cells off by more than `jump` (the few cells whose discontinuous force events, a neighbour
    crossing r_cut or switching sector, fell on a different step). NaN if not comparable."""
    x, x_ref = np.asarray(x, float), np.asarray(x_ref, float)
    rms = pathwise_error(x, x_ref)
    if not np.isfinite(rms):
        return {"rms": np.nan, "median": np.nan, "max": np.nan, "n_jump": np.nan}
    e = np.sqrt(np.sum((x - x_ref) ** 2, axis=-1))
    return {"rms": rms, "median": float(np.median(e)), "max": float(e.max(initial=0.0)),
            "n_jump": int((e > jump).sum())}


def statistical_error(values: Sequence[float], reference: Sequence[float],
                      significance: float = 0.05, n_tests: int = 1) -> dict:
    """One measurement of a setting against the reference ensemble (values over seeds).

    error = |mean - mean_ref| / sd_ref (the difference in units of the reference's seed-to-seed
    spread); resolution = the standard error of that ratio, sqrt(1/n_ref + sd^2 / (sd_ref^2 n))
    (about sqrt(2/n) for equal spreads); z = (mean - mean_ref) / sqrt(sd_ref^2/n_ref + sd^2/n);
    consistent = |z| <= the two-sided normal bound at significance / n_tests (Bonferroni).
    Non-finite values are dropped. If sd_ref = 0 the pooled sd of both sides is the unit; if both
    are 0, error 0 when the means agree and inf otherwise.
    """
    from scipy.stats import norm

    a = np.asarray([v for v in values if np.isfinite(v)], float)
    b = np.asarray([v for v in reference if np.isfinite(v)], float)
    out = {"n": len(a), "n_ref": len(b), "mean": np.nan, "mean_ref": np.nan, "sd_ref": np.nan,
           "error": np.nan, "resolution": np.nan, "z": np.nan, "consistent": False}
    if len(a) < 1 or len(b) < 2:
        return out
    ma, mb = a.mean(), b.mean()
    sa = a.std(ddof=1) if len(a) > 1 else 0.0
    sb = b.std(ddof=1)
    diff = ma - mb
    se = math.sqrt(sb ** 2 / len(b) + sa ** 2 / len(a))
    zcrit = norm.ppf(1 - significance / (2 * max(1, n_tests)))
    scale = sb if sb > 0 else math.sqrt((sb ** 2 + sa ** 2) / 2)   # pooled if sd_ref = 0
    if scale > 0:
        err, res = abs(diff) / scale, se / scale
    else:
        err, res = (0.0 if diff == 0 else math.inf), 0.0
    z = diff / se if se > 0 else (0.0 if diff == 0 else math.copysign(math.inf, diff))
    out.update(mean=ma, mean_ref=mb, sd_ref=sb, error=err, resolution=res, z=z,
               consistent=bool(abs(z) <= zcrit))
    return out


def observed_order(dt: Sequence[float], error: Sequence[float]) -> tuple[float, float, int]:
    """Least-squares slope p and prefactor C of log error = log C + p log dt.

    Non-finite and non-positive errors are dropped. Returns (p, C, points used); NaN with fewer
    than two points.
    """
    dt, e = np.asarray(dt, float), np.asarray(error, float)
    ok = np.isfinite(dt) & np.isfinite(e) & (e > 0) & (dt > 0)
    if ok.sum() < 2 or np.unique(dt[ok]).size < 2:
        return float("nan"), float("nan"), int(ok.sum())
    p, logc = np.polyfit(np.log(dt[ok]), np.log(e[ok]), 1)
    return float(p), float(np.exp(logc)), int(ok.sum())


def pareto_front(cost: Sequence[float], error: Sequence[float]) -> np.ndarray:
    """Boolean mask of the points no other point beats on both cost and error (both minimised).

    A point is dominated if another is <= on both and < on one. Non-finite points are never on
    the front.
    """
    c, e = np.asarray(cost, float), np.asarray(error, float)
    ok = np.isfinite(c) & np.isfinite(e)
    front = np.zeros(len(c), dtype=bool)
    for i in np.flatnonzero(ok):
        others = ok.copy()
        others[i] = False
        dominated = others & (c <= c[i]) & (e <= e[i]) & ((c < c[i]) | (e < e[i]))
        front[i] = not dominated.any()
    return front


def amplification(scheme: str, dt: float, alpha: float, beta: float) -> float:
    """Largest per-step growth factor of the linear velocity modes (friction + alignment).

    dv/dt = -(alpha + beta) v + beta mu v, mu in [-1, 1] the alignment eigenvalue (mu = -1: the
    alternating mode, rate alpha + 2 beta). Euler: |1 - z|; Heun: |1 - z + z^2/2| with z =
    (alpha + beta - beta mu) dt; exponential (friction exact, alignment held):
    |e^{-c dt} + (beta mu / c)(1 - e^{-c dt})|, c = alpha + beta. > 1 means a geometric blow-up.
    """
    c = alpha + beta
    out = 0.0
    for mu in (-1.0, 1.0):
        z = (c - beta * mu) * dt
        if scheme == "euler_maruyama":
            g = abs(1 - z)
        elif scheme == "heun":
            g = abs(1 - z + 0.5 * z * z)
        elif scheme == "exponential":
            e = math.exp(-c * dt)
            g = abs(e + (beta * mu / c) * (1 - e)) if c > 0 else 1.0
        else:
            raise ValueError(f"unknown scheme {scheme!r}")
        out = max(out, g)
    return out


def linear_rates(x: np.ndarray, p) -> np.ndarray:
    """Eigenvalues (1/h, complex) of the linear velocity operator of friction and alignment at
    positions x: L = -diag(alpha + beta [N_i > 0]) + beta A, A_ij = 1/N_i for the neighbours j
    of i (the simulator's neighbour rule). alpha + 2 beta bounds |L| from above (the eigenvalues
    of A lie in the unit disc); for a packed sheet A's most negative eigenvalue is near -1/2."""
    from .model.neighbours import find_neighbours

    x = np.asarray(x, float)
    nb, _ = find_neighbours(x, p)
    n = len(x)
    valid = nb >= 0
    count = valid.sum(axis=1)
    A = np.zeros((n, n))
    rows = np.repeat(np.arange(n), nb.shape[1]).reshape(nb.shape)
    np.add.at(A, (rows[valid], nb[valid]), (1.0 / np.maximum(count, 1))[:, None].repeat(
        nb.shape[1], axis=1)[valid])
    L = -np.diag(p.alpha + p.beta * (count > 0)) + p.beta * A
    return np.linalg.eigvals(L)


def linear_growth(scheme: str, dt: float, rates: np.ndarray) -> float:
    """Largest |amplification| per step over the eigenvalues `rates` of L (see linear_rates):
    Euler |1 + z|, Heun |1 + z + z^2/2|, z = dt lambda. NaN for the exponential scheme (its
    linear part contracts; see `amplification`)."""
    z = dt * np.asarray(rates, complex)
    if scheme == "euler_maruyama":
        return float(np.abs(1 + z).max(initial=0.0))
    if scheme == "heun":
        return float(np.abs(1 + z + 0.5 * z * z).max(initial=0.0))
    return float("nan")


def linear_bound(scheme: str, rates: np.ndarray) -> float:
    """Largest dt (h) with linear_growth < 1 (scanned on a geometric grid of 0.1 % steps from
    1e-4 h); NaN for the exponential scheme."""
    if scheme not in ("euler_maruyama", "heun"):
        return float("nan")
    grid = np.geomspace(1e-4, 10.0, 11600)
    for i, dt in enumerate(grid):
        if linear_growth(scheme, dt, rates) >= 1.0:
            return float(grid[i - 1]) if i else float("nan")
    return float(grid[-1])


def growth_factor(speed_trace: np.ndarray, last: int = 5) -> float:
    """Geometric-mean growth per step of the largest speed over the last `last` steps before a
    failure: exp(mean(diff(log v))). speed_trace: (steps, 2) of (t, max |v|); non-finite and
    non-positive speeds (the failing step may be NaN) are dropped. NaN with < 2 usable points."""
    tr = np.asarray(speed_trace, float).reshape(-1, 2)
    v = tr[:, 1]
    v = v[np.isfinite(v) & (v > 0)]
    if len(v) < 2:
        return float("nan")
    v = v[-(last + 1):]
    return float(np.exp(np.mean(np.diff(np.log(v)))))


def failure_info(err, last: int = 5) -> dict:
    """Columns of a failed run from its NumericalInstability (time to failure, growth factor)."""
    tr = np.asarray(getattr(err, "speed_trace", np.empty((0, 2))), float).reshape(-1, 2)
    finite = tr[np.isfinite(tr[:, 1]), 1] if len(tr) else np.empty(0)
    return {
        "stable": False,
        "fail_t_h": float(getattr(err, "t", np.nan)),
        "fail_step": int(getattr(err, "step", -1)),
        "fail_displacement_um": float(getattr(err, "max_displacement", np.nan)),
        "suggested_dt": float(getattr(err, "suggested_dt", np.nan)),
        "growth_factor": growth_factor(tr, last),
        "fail_speed_start": float(finite[0]) if len(finite) else np.nan,
        "fail_speed_end": float(finite[-1]) if len(finite) else np.nan,
        "failure": str(err).split(";")[0],
    }


def stability_summary(rows: pd.DataFrame) -> pd.DataFrame:
    """Per part x scheme x substrate: the largest stable and smallest failing dt of the ladder.

    rows: one row per run with columns part, scheme, substrate, dt, kind, stable, bound_dt,
    predicted_growth, fail_t_h, fail_step, growth_factor and optionally graph_bound_dt,
    graph_growth (from `linear_rates` at the seeding). Only kind == 'dt' rows count (the
    ladders); a dt is stable when every run at it ran. Returns columns part, scheme, substrate,
    bound_dt, graph_bound_dt (taken from the pathwise rows of the same scheme and substrate where
    a part lacks it), largest_stable_dt, smallest_failing_dt, stable_to_bound (largest stable /
    bound), n_dt, n_failed, and for the first failing run at the smallest failing dt: fail_t_h,
    fail_steps, growth_factor, predicted_growth, graph_growth.
    """
    out = []
    ladder = rows[rows["kind"] == "dt"]
    graph = {}
    if "graph_bound_dt" in ladder:
        pw = ladder[ladder["part"] == "pathwise"]
        graph = pw.groupby(["scheme", "substrate"])["graph_bound_dt"].first().to_dict()
    for (part, scheme, sub), g in ladder.groupby(["part", "scheme", "substrate"], sort=False):
        by_dt = g.groupby("dt")["stable"].agg(lambda v: bool(np.all(v.astype(bool))))
        stable = by_dt.index[by_dt.to_numpy(bool)]
        failing = by_dt.index[~by_dt.to_numpy(bool)]
        bound = float(g["bound_dt"].iloc[0]) if "bound_dt" in g else np.nan
        gb = g["graph_bound_dt"].iloc[0] if "graph_bound_dt" in g else np.nan
        if not np.isfinite(gb):
            gb = graph.get((scheme, sub), np.nan)
        rec = {"part": part, "scheme": scheme, "substrate": sub, "bound_dt": bound,
               "graph_bound_dt": gb,
               "largest_stable_dt": float(stable.max()) if len(stable) else np.nan,
               "smallest_failing_dt": float(failing.min()) if len(failing) else np.nan,
               "n_dt": len(by_dt), "n_failed": int(len(failing))}
        rec["stable_to_bound"] = (rec["largest_stable_dt"] / bound if np.isfinite(bound)
                                  else np.nan)
        if len(failing):
            f = g[np.isclose(g["dt"], failing.min()) & ~g["stable"].astype(bool)].iloc[0]
            rec.update(fail_t_h=f.get("fail_t_h", np.nan), fail_steps=f.get("fail_step", np.nan),
                       growth_factor=f.get("growth_factor", np.nan),
                       predicted_growth=f.get("predicted_growth", np.nan),
                       graph_growth=f.get("graph_growth", np.nan))
        out.append(rec)
    return pd.DataFrame(out)


# ---------------------------------------------------------------------------------------------
# Runners (call the simulator)


def _noise(plan: Plan, substrate: str, seed: int, n_cells: int) -> np.ndarray:
    """Standard normals on the finest dt for the pathwise window: (K, N, 2)."""
    ss = np.random.SeedSequence(entropy=int(seed),
                                spawn_key=(zlib.crc32(substrate.encode()), NOISE_STREAM))
    k = int(round(plan.window / plan.dt_fine))
    return np.random.default_rng(ss).standard_normal((k, n_cells, 2))


def _setting_columns(s: Setting, p) -> dict:
    from .integrators import stability_bound
    from .simulate import stiffest_rate

    cols = {"setting": s.name, "kind": s.kind, "shortcut": s.label, "scheme": s.scheme,
            "dt": s.dt, "dt_label": dt_label(s.dt)}
    for k in SHORTCUT_KEYS:
        cols[k] = getattr(p, k)
    cols["border_interval_h"] = p.border_interval * p.dt
    cols["density_interval_h"] = p.density_interval * p.dt
    bound = stability_bound(s.scheme, stiffest_rate(p))
    cols["bound_dt"] = np.nan if bound is None else bound
    cols["predicted_growth"] = amplification(s.scheme, s.dt, p.alpha, p.beta)
    return cols


def _simulate(substrate, seed, hours, p, record, noise_xi=None, stream=0):
    """One run: (Dataset or None, run columns, speed trace of a failure or None)."""
    from .simulate import NumericalInstability, simulate

    t0 = time.perf_counter()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            ds = simulate(substrate, seed, hours=hours, params=p, record=record,
                          noise_xi=noise_xi, stream=stream)
        except NumericalInstability as err:
            wall = time.perf_counter() - t0
            info = failure_info(err)
            info.update(hours=hours, wall_time_s=wall,
                        cost_s_per_h=np.nan, warned=bool(caught))
            trace = np.asarray(err.speed_trace, float).reshape(-1, 2)
            return None, info, trace
    cols = {"stable": True, "hours": hours, "wall_time_s": float(ds.attrs["wall_time_s"]),
            "cost_s_per_h": float(ds.attrs["wall_time_s"]) / hours, "steps": int(ds.attrs["steps"]),
            "warned": bool(caught)}
    for k, v in ds.attrs.items():
        if k.startswith("cost_") and k.endswith("_s"):
            cols[f"{k[:-2]}_s_per_h"] = float(v) / hours
    return ds, cols, None


def _end_state(ds, t):
    from .measure.observables import frame

    f = frame(ds, t)
    order = np.argsort(f["ids"])
    return f["xy"][order], f["v"][order]


def run_pathwise_group(config: Mapping, substrate: str, seed: int,
                       plan: Plan | None = None, log=print) -> tuple[pd.DataFrame, list]:
    """Every pathwise setting on one (substrate, seed): rows and the failure speed traces.

    Division off (T0 = 1e12); every run starts from the same Table 1 seeding (same seed and
    substrate) and sees the same OU noise path. Rows: one per setting with the run columns,
    pathwise_error_um / velocity_error_um_h against the full scene and pathwise_dt_error_um /
    velocity_dt_error_um_h against the ladder reference (NaN for a failed run).
    """
    from .simulate import coarse_noise

    plan = plan or study_plan(config)
    base = resolve_params(config, substrate, {"T0": PATHWISE_T0})
    xi_fine = _noise(plan, substrate, seed, base.n_cells)
    W = plan.window
    rows, traces, ends = [], [], {}
    rates = None  # of the linear velocity operator at the shared seeding
    for s in plan.pathwise:
        p = resolve_params(config, substrate, {**s.overrides(), "T0": PATHWISE_T0,
                                               "record_interval": W})
        m = int(round(s.dt / plan.dt_fine))
        xi = xi_fine if m == 1 else coarse_noise(xi_fine, m, plan.dt_fine, p.tau)
        ds, cols, trace = _simulate(substrate, seed, W, p, [0.0, W], xi)
        row = {"part": "pathwise", "substrate": substrate, "seed": seed,
               **_setting_columns(s, p), **cols}
        if ds is not None:
            ends[s.name] = _end_state(ds, W)
        else:
            traces.append({"part": "pathwise", "substrate": substrate, "seed": seed,
                           "setting": s.name, "scheme": s.scheme, "dt": s.dt,
                           "trace": trace.tolist()})
        if rates is None and ds is not None:
            rates = linear_rates(_end_state(ds, 0.0)[0], p)
        rows.append(row)
        log(f"{substrate} seed {seed} {s.name}: "
            + (f"{cols['cost_s_per_h']:.3g} s/h" if ds is not None
               else f"FAILED {cols['failure']}"))
    for row in rows:
        row["graph_bound_dt"] = linear_bound(row["scheme"], rates) if rates is not None else np.nan
        row["graph_growth"] = (linear_growth(row["scheme"], row["dt"], rates)
                               if rates is not None else np.nan)
        for ref, suffix in ((plan.full_scene.name, ""), (plan.ladder_reference.name, "_dt")):
            ok = row["setting"] in ends and ref in ends
            (x, v), (x_ref, v_ref) = (ends[row["setting"]], ends[ref]) if ok else ((0, 0), (1, 1))
            e = pathwise_error_stats(x, x_ref, plan.jump_um) if ok else {}
            row[f"pathwise{suffix}_error_um"] = e.get("rms", np.nan)
            row[f"pathwise{suffix}_median_um"] = e.get("median", np.nan)
            row[f"pathwise{suffix}_max_um"] = e.get("max", np.nan)
            row[f"n_jump{suffix}"] = e.get("n_jump", np.nan)
            row[f"velocity{suffix}_error_um_h"] = pathwise_error(v, v_ref) if ok else np.nan
    return pd.DataFrame(rows), traces


def run_statistical_job(config: Mapping, job: StatJob, plan: Plan | None = None,
                        log=print) -> tuple[pd.DataFrame, list]:
    """The seeds of one statistical setting: per seed the run columns and the measurements."""
    from .measure.observables import measure_run

    plan = plan or study_plan(config)
    s, sub = job.setting, plan.stat_substrate
    analysis = config.get("analysis") or {}
    rows, traces = [], []
    for seed in job.seeds:
        frames = stat_frames(plan, s.dt)
        p = resolve_params(config, sub, {**s.overrides(), "record_interval": plan.stat_hours})
        ds, cols, trace = _simulate(sub, seed, plan.stat_hours, p, frames,
                                    stream=stat_stream(s, plan))
        cols["stream"] = stat_stream(s, plan)
        row = {"part": "statistical", "substrate": sub, "seed": seed, **_setting_columns(s, p),
               **cols}
        if ds is not None:
            values = measure_run(ds, plan.measure_time, tuple(analysis.get("band", (50, 100))),
                                 frames[2] - frames[1], float(analysis.get("piv_grid", 16.0)))
            row.update({m: values[m] for m in plan.measurements})
            row["piv_dt_h"] = values["piv_dt_h"]
        else:
            traces.append({"part": "statistical", "substrate": sub, "seed": seed,
                           "setting": s.name, "scheme": s.scheme, "dt": s.dt,
                           "trace": trace.tolist()})
        rows.append(row)
        log(f"{s.name} seed {seed}: " + (f"{cols['cost_s_per_h']:.3g} s/h" if ds is not None
                                         else f"FAILED {cols['failure']}"))
    return pd.DataFrame(rows), traces


# ---------------------------------------------------------------------------------------------
# Tables


PATHWISE_COLUMNS = ["pathwise_error_um", "pathwise_median_um", "pathwise_max_um", "n_jump",
                    "velocity_error_um_h", "pathwise_dt_error_um", "pathwise_dt_median_um",
                    "pathwise_dt_max_um", "n_jump_dt", "velocity_dt_error_um_h"]
SETTING_COLUMNS = ["setting", "kind", "shortcut", "scheme", "dt", "dt_label", *SHORTCUT_KEYS,
                   "border_interval_h", "density_interval_h", "bound_dt", "predicted_growth",
                   "graph_bound_dt", "graph_growth"]


def _is_default(df: pd.DataFrame, default: Mapping) -> pd.Series:
    ok = (df["scheme"] == default["integrator"]) & np.isclose(df["dt"], default["dt"])
    for k in SHORTCUT_KEYS:
        ok &= df[k] == default[k]
    return ok


def with_statistical_errors(table: pd.DataFrame, plan: Plan) -> pd.DataFrame:
    """Add stat_error_<m>, stat_z_<m> (per setting, repeated on its seeds' rows), stat_resolution
    (the largest over measurements) and stat_consistent to the statistical rows."""
    table = table.copy()
    st = table[table["part"] == "statistical"]
    ref = st[st["setting"] == plan.stat_reference.name]
    M = len(plan.measurements)
    for name, g in st.groupby("setting", sort=False):
        res, consistent = [], True
        for m in plan.measurements:
            r = statistical_error(g[m].to_numpy(float) if m in g else [],
                                  ref[m].to_numpy(float) if m in ref else [],
                                  plan.significance, M)
            idx = g.index
            table.loc[idx, f"stat_error_{m}"] = r["error"]
            table.loc[idx, f"stat_z_{m}"] = r["z"]
            res.append(r["resolution"])
            consistent &= bool(r["consistent"])
        table.loc[g.index, "stat_resolution"] = np.nanmax(res) if np.isfinite(res).any() else np.nan
        table.loc[g.index, "stat_consistent"] = consistent and bool(g["stable"].all())
    return table


def settings_table(table: pd.DataFrame, plan: Plan) -> pd.DataFrame:
    """One row per setting: means over groups and seeds, the errors, the Pareto flag.

    cost_s_per_h: pathwise window cost (division off; mean over substrates and seeds);
    cost_16h_s_per_h: the statistical runs' cost; pathwise errors: means over groups; stat
    errors per measurement, their max, resolution and consistency; stable: every run of the
    setting ran; pareto: on the (cost_s_per_h, pathwise_error_um) front of the stable settings
    (the full scene, the reference, excluded), pareto_median: the same with the median error;
    default: the model's defaults.
    """
    keep = [c for c in SETTING_COLUMNS if c in table]
    rows = []
    for name, g in table.groupby("setting", sort=False):
        rec = {c: g[c].iloc[0] for c in keep
               if c not in ("bound_dt", "predicted_growth", "graph_bound_dt", "graph_growth")}
        pw, st = g[g["part"] == "pathwise"], g[g["part"] == "statistical"]
        rec["stable"] = bool(g["stable"].all())
        rec["stable_pathwise"] = bool(pw["stable"].all()) if len(pw) else np.nan
        rec["stable_statistical"] = bool(st["stable"].all()) if len(st) else np.nan
        pw_ok, st_ok = len(pw) and pw["stable"].all(), len(st) and st["stable"].all()
        rec["cost_s_per_h"] = pw["cost_s_per_h"].mean() if pw_ok else np.nan
        rec["cost_16h_s_per_h"] = st["cost_s_per_h"].mean() if st_ok else np.nan
        for c in PATHWISE_COLUMNS:
            rec[c] = pw[c].mean() if len(pw) and c in pw and pw["stable"].all() else np.nan
        if len(st):
            for m in plan.measurements:
                for pre in ("stat_error_", "stat_z_"):
                    col = pre + m
                    rec[col] = st[col].iloc[0] if col in st else np.nan
            errs = [rec.get(f"stat_error_{m}", np.nan) for m in plan.measurements]
            rec["stat_error_max"] = np.nanmax(errs) if np.isfinite(errs).any() else np.nan
            rec["stat_resolution"] = st["stat_resolution"].iloc[0]
            rec["stat_consistent"] = bool(st["stat_consistent"].iloc[0])
            rec["n_seeds"] = int(st["stable"].sum())
        rows.append(rec)
    out = pd.DataFrame(rows)
    out["default"] = _is_default(out, plan.default)
    roles = {plan.full_scene.name: "full_scene", plan.ladder_reference.name: "ladder_reference",
             plan.stat_reference.name: "stat_reference"}
    out["reference"] = out["setting"].map(roles).fillna("")
    ok = out["stable_pathwise"].eq(True) & (out["kind"] != "full_scene")
    for col, err in (("pareto", "pathwise_error_um"), ("pareto_median", "pathwise_median_um")):
        front = pareto_front(out.loc[ok, "cost_s_per_h"], out.loc[ok, err])
        out[col] = False
        out.loc[out.index[ok][front], col] = True
    return out


def orders_table(table: pd.DataFrame, plan: Plan) -> pd.DataFrame:
    """Observed order per scheme (per substrate, and all substrates pooled) on the pathwise ladder.

    Slopes of log error against log dt (`observed_order`) over the stable ladder runs with
    min_ratio x dt_fine <= dt <= max_dt (numerics.order_fit), the ladder reference excluded, for
    the RMS position error (`order`), the median over cells (`order_median`, robust to the few
    cells with a discontinuous force event) and the RMS velocity error (`order_velocity`), all
    against the ladder reference (the time step's error alone).
    """
    pw = table[(table["part"] == "pathwise") & (table["kind"] == "dt") & table["stable"]]
    sel = pw[(pw["dt"] >= plan.order_min_ratio * plan.dt_fine * (1 - 1e-9))
             & (pw["dt"] <= plan.order_max_dt * (1 + 1e-9))
             & (pw["setting"] != plan.ladder_reference.name)]
    out = []
    for scheme in dict.fromkeys(pw["scheme"]):
        g = sel[sel["scheme"] == scheme]
        for sub in ["all"] + list(dict.fromkeys(g["substrate"])):
            h = g if sub == "all" else g[g["substrate"] == sub]
            p, c, n = observed_order(h["dt"], h["pathwise_dt_error_um"])
            pm, cm, _ = observed_order(h["dt"], h["pathwise_dt_median_um"])
            pv, _, _ = observed_order(h["dt"], h["velocity_dt_error_um_h"])
            out.append({"scheme": scheme, "substrate": sub, "order": p, "prefactor_um": c,
                        "order_median": pm, "prefactor_median_um": cm, "order_velocity": pv,
                        "points": n, "dt_min": h["dt"].min() if len(h) else np.nan,
                        "dt_max": h["dt"].max() if len(h) else np.nan})
    return pd.DataFrame(out)


def build_tables(pathwise: Sequence[pd.DataFrame], statistical: Sequence[pd.DataFrame],
                 plan: Plan) -> dict[str, pd.DataFrame]:
    """table (one row per run), settings, orders and stability from the jobs' row tables."""
    table = pd.concat(list(pathwise) + list(statistical), ignore_index=True, sort=False)
    table["stable"] = table["stable"].astype(bool)
    table = with_statistical_errors(table, plan)
    table["default"] = _is_default(table, plan.default)
    first = ["part", "substrate", "seed", *SETTING_COLUMNS, "default", "stable", "cost_s_per_h",
             *PATHWISE_COLUMNS]
    stat_cols = [c for c in table if c.startswith("stat_")]
    rest = [c for c in table if c not in first and c not in stat_cols]
    table = table[[c for c in first if c in table] + stat_cols + rest]
    return {"table": table, "settings": settings_table(table, plan),
            "orders": orders_table(table, plan), "stability": stability_summary(table)}
