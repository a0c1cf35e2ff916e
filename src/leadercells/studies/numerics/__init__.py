"""The numerics study: speed against accuracy of the time step, the integrator and the shortcuts.

Declared by the `numerics:` block of the config (config/README.md) and run by the workflow
(workflow/rules/numerics.smk); what it found is docs/numerics.md. Three measurements:

* **pathwise error** (all substrates of `numerics.pathwise`): every scheme x dt of the ladder, and
  every shortcut variant at the default dt, runs over a short window (division off, T0 = 1e12, so
  the cell count is fixed) from the same Table 1 seeding and with the *same* Ornstein-Uhlenbeck
  noise path (standard normals drawn on the finest dt, combined by `model.noise.coarse_noise` for a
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
interval, converted to whole steps (`plan.refresh_steps`).

Stability: the largest stable dt of each ladder against 2/(alpha + 2 beta) and against the bound
of the actual neighbour graph, and each failure's time and growth per step of the largest speed
against the linear prediction (`stability`).

One module per concern:

* `plan`: the study's settings and seeds from the config, validated before any job
  (`study_plan`, `validate_numerics`, `parse_dt`, `refresh_steps`, `job_fingerprint`, ...);
* `errors`: the error metrics (`pathwise_error(_stats)`, `statistical_error`, `observed_order`,
  `pareto_front`);
* `stability`: the linear stability theory, the one place for it (`stiffest_rate`,
  `stability_bound`, `check_time_step`, `velocity_operator`, `linear_rates`, `linear_bound`,
  `linear_growth`, `amplification`, `growth_factor`, `failure_info`);
* `tables`: the tables from the jobs' rows (`build_tables`, `settings_table`, `orders_table`,
  `stability_summary`);
* `runners`: the jobs that call the simulator (`run_pathwise_group`, `run_statistical_job`);
* `cost`: the cost of one step by part against N (`step_cost`, `step_cost_report`).

The first four are pure (no simulation) and sit below the simulator, which reads its stability
bound from `stability`; they are re-exported here. `runners` and `cost` sit at the run layer
(they import the simulator) and are imported as `leadercells.studies.numerics.runners` / `.cost`.
Units: um, h.
"""

from .plan import (
    SCHEMES,
    SHORTCUT_KEYS,
    STAT_MEASUREMENTS,
    Plan,
    Setting,
    StatJob,
    dt_label,
    job_fingerprint,
    parse_dt,
    refresh_steps,
    stat_frames,
    stat_stream,
    study_plan,  # light: the config only
    validate_study,
)
from .timestep import timestep_plan  # light: the config only


def validate_numerics(config) -> Plan:
    """Check the whole `numerics:` block before any job (ConfigError naming the key): the
    time-step check's part (`timestep_plan`), then the study's (`plan.validate_study`). Returns
    the study's plan."""
    timestep_plan(config)
    return validate_study(config)


# The rest on first use (PEP 562): `stability` loads the simulator's model, `tables` pandas; the
# workflow reads the plan at parse time and should not pay for them.
_LAZY = {
    "observed_order": "errors",
    "pareto_front": "errors",
    "pathwise_error": "errors",
    "pathwise_error_stats": "errors",
    "statistical_error": "errors",
    "amplification": "stability",
    "check_time_step": "stability",
    "failure_info": "stability",
    "growth_factor": "stability",
    "linear_bound": "stability",
    "linear_growth": "stability",
    "linear_rates": "stability",
    "stability_bound": "stability",
    "stiffest_rate": "stability",
    "velocity_operator": "stability",
    "build_tables": "tables",
    "orders_table": "tables",
    "settings_table": "tables",
    "stability_summary": "tables",
    "with_statistical_errors": "tables",
}


def __getattr__(name):
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "SCHEMES", "STAT_MEASUREMENTS", "SHORTCUT_KEYS", "Plan", "Setting", "StatJob", "amplification",
    "build_tables", "check_time_step", "dt_label", "failure_info", "growth_factor",
    "job_fingerprint", "linear_bound", "linear_growth", "linear_rates", "observed_order",
    "orders_table", "parse_dt", "pareto_front", "pathwise_error", "pathwise_error_stats",
    "refresh_steps", "settings_table", "stability_bound", "stability_summary", "stat_frames",
    "stat_stream", "statistical_error", "stiffest_rate", "study_plan", "validate_numerics",
    "velocity_operator", "with_statistical_errors",
]
