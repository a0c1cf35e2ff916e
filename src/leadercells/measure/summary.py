"""The default summary's measurement: one summary.csv row's measurement columns for one run (the
section-9 observables of ``observables.measure_run``, the morphology columns of
``morphology.morphology_of_run`` and the finger measure's ``finger_run.fingers_of_run``), as the workflow's summary rule, the searches and the time-step
check measure a run."""

from __future__ import annotations

from collections.abc import Mapping

__all__ = ["measure_summary"]


def measure_summary(ds, analysis: Mapping) -> dict:
    """The measurement columns of a summary.csv row for one run Dataset (as the summary rule)."""
    # here, not at import: the planners that import the searches stay light (scipy)
    from .finger_run import fingers_of_run
    from .morphology import morphology_of_run
    from .observables import measure_run

    t = float(analysis["measure_time"])
    values = measure_run(ds, t, tuple(analysis["band"]), float(analysis["piv_interval"]),
                         float(analysis["piv_grid"]))
    values.update(morphology_of_run(ds, t, analysis))
    values.update(fingers_of_run(ds, t, analysis))
    return values
