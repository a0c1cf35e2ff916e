"""The numerics study's plan: its settings (scheme, dt, shortcut knobs) and seeds from the
config's `numerics:` block, checked before any job (ConfigError naming the key).

On the dt ladders the border and density refresh intervals are held at the default's *physical*
interval (model.border_interval x model.dt, 5 min by default), converted to whole steps
(`refresh_steps`); a dt that does not divide it gets the nearest whole number of steps (at least
one), and the table says which (`border_interval_h`).
Units: h.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from ...config.params import ConfigError, parse_number, resolve_params
from ...core.frames import record_frames
from ...core.integrators import SCHEME_NAMES
from ...measure.columns import IN_EVERY_RUN
from ...model.streams import NUMERICS_NOISE, named_stream
from ...planning.fingerprint import fingerprint, section

SCHEMES = SCHEME_NAMES
#: The step shortcuts the study varies (model knobs); the table has one column each.
SHORTCUT_KEYS = ("border_interval", "border_method", "density_interval", "density_method",
                 "density_grid", "neighbour_skin", "bending")
#: Knobs that hold a physical interval in steps: converted on the dt ladders.
INTERVAL_KEYS = ("border_interval", "density_interval")
#: the numerics noise stream (disjoint from the simulator's): ``leadercells.model.streams``
NOISE_STREAM = NUMERICS_NOISE
PATHWISE_T0 = 1e12  # h: division off in the pathwise window (fixed cell count)
#: what the statistical part compares by default (``measure.columns.IN_EVERY_RUN``)
STAT_MEASUREMENTS = IN_EVERY_RUN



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
    subs = list(config.get("substrates") or {})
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
        measurements=list(st.get("measurements", STAT_MEASUREMENTS)),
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
    kind, _, rest = job.partition(":")
    if kind == "pathwise":
        sub, seed = rest.rsplit(":", 1)
        return fingerprint(model=section(config, "model"),
                           substrate=section(config, "substrates", sub), seed=int(seed),
                           window=plan.window, noise_dt=plan.dt_fine, jump_um=plan.jump_um,
                           settings=[_setting_spec(s) for s in plan.pathwise],
                           full_scene=plan.full_scene.name,
                           ladder_reference=plan.ladder_reference.name)
    j = plan.stat_job(rest)
    return fingerprint(model=section(config, "model"),
                       substrate=section(config, "substrates", plan.stat_substrate),
                       setting=_setting_spec(j.setting), seeds=list(j.seeds),
                       stream=stat_stream(j.setting, plan), hours=plan.stat_hours,
                       frames=stat_frames(plan, j.setting.dt), analysis=section(config, "analysis"),
                       measurements=plan.measurements)


def stat_stream(s: Setting, plan: Plan) -> int:
    """The random stream of a statistical setting's runs: 0 for the reference, else a number
    from the setting's name, so every setting's ensemble is independent of the others (settings
    at the same dt would otherwise share their noise and division draws)."""
    return 0 if s == plan.stat_reference else named_stream(s.name)


def stat_frames(plan: Plan, dt: float) -> list[float]:
    """Frames of a statistical run: 0, t - piv_interval and t on the dt grid (nearest), hours."""
    return record_frames(plan.stat_hours, plan.measure_time, plan.piv_interval, dt)


def validate_study(config: Mapping) -> Plan:
    """Check the study's part of the `numerics:` block: ConfigError naming the key. Returns the
    plan. (`numerics.validate_numerics` checks this and the time-step check's block.)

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


