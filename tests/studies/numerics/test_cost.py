"""leadercells.studies.numerics.cost: the step cost scales the disc and reports every part of
the loop."""

from __future__ import annotations

import pytest
from testkit import CONFIG

import leadercells as lc


def test_step_cost_scales_the_disc_and_reports_every_part_of_the_loop():
    from leadercells.studies.numerics.cost import scaled, step_cost_report
    p = lc.resolve_params(CONFIG, "33kPa")
    assert scaled(p.n_cells, "33kPa", CONFIG)["diameter"] == pytest.approx(p.diameter)
    assert scaled(4 * p.n_cells, "33kPa", CONFIG, dt=0.01) == {
        "n_cells": 4 * p.n_cells, "diameter": pytest.approx(2 * p.diameter), "dt": 0.01}
    parts = ("neighbours", "density", "border", "forces", "integrator", "division", "recording")
    lines = []
    rows = step_cost_report([60, 120], 3, 2, "33kPa", CONFIG, out=lines.append)
    assert len(lines) == 4 and lines[1].split() == ["N", *parts, "total", "plain", "ratio", "as",
                                                    "written", "ratio"]
    assert lines[3].split()[0] == "120"
    for row, n, line in zip(rows, (60, 120), lines[2:]):
        assert row["n"] == n and tuple(row)[1:] == (*parts, "total", "reference_plain",
                                                    "reference_as_written")
        assert 0 < sum(row[k] for k in parts) <= 1.05 * row["total"]   # the parts add up
        cols = line.split()
        # the printed ratios are the reference's total over the step's
        assert float(cols[-3]) == pytest.approx(row["reference_plain"] / row["total"], abs=0.06)
        assert float(cols[-1]) == pytest.approx(row["reference_as_written"] / row["total"], abs=0.06)
