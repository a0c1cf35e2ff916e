"""measure/metadata.py: every summary column is an observable with its metadata, or is declared
as none with why; every observable a figure or a document's table labels has metadata; each
observable's metadata is coherent (its axis label ends in its unit, its formats format a number,
the runs it has a value in are one of the named kinds, and the measurements said to have a value
in every run have one)."""

from __future__ import annotations

import math

import pytest
import yaml
from conftest import CONFIG

from leadercells.config.params import default_config
from leadercells.measure import columns
from leadercells.measure import metadata as meta
from leadercells.planning.experiments import experiment_block, meta_columns

RUNS = (meta.EVERY_RUN, meta.WITH_LEADERS, meta.WITH_PROTRUSIONS, meta.WITH_FINGERS)


@pytest.fixture(scope="module")
def summary_row():
    """One summary row's measurement columns, as the summary rule measures them (a 1 h run)."""
    import leadercells as lc
    from leadercells.measure.summary import measure_summary
    from leadercells.planning.experiments import snapshot_times

    a = {**default_config()["analysis"], "measure_time": 1.0}
    ds = lc.simulate("9.4kPa", seed=1, hours=1.0, record=snapshot_times({"analysis": a}, 1.0))
    return measure_summary(ds, a)


def test_every_measured_summary_column_has_metadata_and_no_entry_is_stale(summary_row):
    assert set(summary_row) == set(meta.METADATA)
    assert set(meta.METADATA) == set(columns.MEASUREMENTS + columns.BOOKKEEPING
                                     + columns.MORPHOLOGY + columns.FINGER_COLUMNS)
    assert all(o.name == name for name, o in meta.METADATA.items())


def test_every_identifying_summary_column_is_declared_as_none_with_why():
    cfg = yaml.safe_load(CONFIG.read_text())
    assert not set(meta.NO_METADATA) & set(meta.METADATA)
    assert all(why.strip() for why in meta.NO_METADATA.values())
    for exp in cfg["experiments"]:
        grid = set(experiment_block(cfg, exp).get("grid") or {})
        for c in meta_columns(cfg, exp) + ["dt_min"]:   # the summary rule adds the time step
            assert c in meta.NO_METADATA or c in grid, (exp, c)
            assert c not in meta.METADATA, (exp, c)


def _labelled():
    """place -> the observables it labels (as each module lists them)."""
    from leadercells.figures import boxplot, fig3, variants
    from leadercells.reporting import tables
    from leadercells.studies.calibration.summaries import MEAN_COLUMNS
    from leadercells.studies.search.evaluate import OBSERVABLES

    return {
        "boxplot panels": boxplot.DEFAULT_MEASUREMENTS + columns.TESTED,
        "fig2": ("leader_pct_border", "detached_pct"),
        "fig3": tuple(m for _, m in fig3.PANELS),
        "fig4": ("radial_velocity", "piv_velocity", "n_cells"),
        meta.SENSITIVITY: OBSERVABLES,
        meta.VARIANT_MAP: tuple(variants.SANITY),
        meta.VARIANTS: tables.VARIANT_COLUMNS,
        meta.SUMMARY: columns.QUOTED,
        meta.HELDOUT: tuple(c for c, _, _ in tables.HELDOUT_MEANS),
        "race means": tuple(MEAN_COLUMNS),
    }


def test_every_observable_a_figure_or_a_table_labels_has_metadata():
    for place, names in _labelled().items():
        assert names, place
        missing = [n for n in names if n not in meta.METADATA]
        assert not missing, (place, missing)


def test_the_tables_heads_and_formats_come_from_the_metadata():
    from leadercells.reporting import tables

    assert tables.HELDOUT_MEANS == [(c, meta.label(c, meta.HELDOUT),
                                     meta.value_format(c, meta.HELDOUT)) for c in columns.QUOTED]
    o = meta.METADATA["psi6"]
    assert meta.label("psi6", meta.VARIANTS) == "psi6" != o.short == meta.label("psi6", meta.VARIANT_MAP)
    assert meta.value_format("psi6", meta.SUMMARY) == o.fmt != meta.value_format("psi6", meta.VARIANTS)
    assert meta.label("n_cells", meta.SENSITIVITY) == "cells"            # the short head
    assert meta.label("finger_mean_depth", meta.SENSITIVITY) == "finger_mean_depth"  # its name
    assert meta.label("not_a_column", meta.SUMMARY) == "not_a_column"
    with pytest.raises(ValueError, match="unknown place"):
        meta.label("psi6", "poster")
    with pytest.raises(ValueError, match="unknown place"):
        meta.Observable("x", "X", "x (1)", "1", ".1f", words={"poster": "x"})


def test_each_observables_metadata_is_coherent():
    for name, o in meta.METADATA.items():
        assert o.title and o.axis and o.unit and o.short, name
        assert o.axis.endswith(f"({o.unit})") or o.axis.endswith(f", {o.unit})"), name
        assert o.runs in RUNS, name
        for spec in (o.fmt, *o.formats.values()):
            assert format(1.25, spec) and format(float("nan"), spec) == "nan", (name, spec)
        assert set(o.words) | set(o.formats) <= set(meta.PLACES), name


def test_the_measurements_said_to_have_a_value_in_every_run_have_one(summary_row):
    for name in columns.IN_EVERY_RUN + columns.TESTED:
        assert meta.METADATA[name].runs == meta.EVERY_RUN, name
    for name, o in meta.METADATA.items():
        if o.runs == meta.EVERY_RUN:
            assert math.isfinite(float(summary_row[name])), name
