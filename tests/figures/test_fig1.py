"""Fig. 1 and Table 1 (leadercells.figures.fig1) on a hexagonal lattice; the README's sheet."""
from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from conftest import hex_disc
from testkit.figures import assert_figure
from testkit.runs import synthetic_run

from leadercells.figures import fig1
from leadercells.measure import TABLE1_COLUMNS, neighbour_stats, table1
from leadercells.measure.reference import (
    default_reference,
)


# --------------------------------------------------------------------------- Fig 1, Table 1
def test_table1_and_fig1_on_a_hexagonal_lattice(tmp_path):
    runs = {s: [synthetic_run(s, seed=k) for k in range(2)] for s in ("21kPa", "33kPa")}
    nc = tmp_path / "run.nc"
    runs["33kPa"][0].to_netcdf(nc)  # one run from a file, as the workflow passes them
    runs["33kPa"][0] = str(nc)
    png, pdf, csv = tmp_path / "fig1.png", tmp_path / "fig1.pdf", tmp_path / "table1.csv"
    paper = default_reference()["seeding"]
    table1(runs, paper).to_csv(csv, index=False)             # as the table1 rule writes it
    assert fig1.make(runs, str(png), str(pdf), str(csv)) == [str(png), str(pdf)]
    assert_figure(str(png), str(pdf))
    with pytest.raises(ValueError, match="33kPa"):           # a table of other substrates
        fig1.make(runs, str(png), str(pdf), pd.read_csv(csv).iloc[:1])
    # a flat list of runs (as the workflow passes them) is grouped by the substrate attribute
    flat = [r for rs in runs.values() for r in rs][::-1]
    pd.testing.assert_frame_equal(table1(flat, paper), pd.read_csv(csv))

    table = pd.read_csv(csv)
    assert list(table.columns) == TABLE1_COLUMNS
    assert list(table["substrate"]) == ["21kPa", "33kPa"]
    row = table.set_index("substrate").loc["21kPa"]
    lattice = hex_disc(18.0, 90.0, 10.0)
    assert row["n_seeds"] == 2
    assert row["n_cells_t0"] == len(lattice) == row["n_cells_config"]
    # every sector neighbour of a hexagonal lattice (r_cut 25 um from params) is at the spacing
    assert row["distance_mean_um"] == pytest.approx(18.0, abs=1e-3)
    assert row["distance_sd_um"] == pytest.approx(0.0, abs=1e-3)
    assert row["n_distances"] == 2 * len(neighbour_stats(lattice, r_cut=25.0)["distances"])
    assert row["angle_mean_deg"] == pytest.approx(60.0, abs=1e-3)
    assert row["angle_sd_deg"] == pytest.approx(0.0, abs=1e-3)
    assert row["distance_mean_paper_um"] == 17.69 and row["angle_sd_paper_deg"] == 18.65
    assert row["diameter_paper_um"] == 356.0 and row["diameter_config_um"] == 190.0
    # the border polygon runs through the outer cell centres (radius <= 90 um), inside the disc
    assert 150.0 < row["diameter_border_um"] < 180.0
    assert row["diameter_border_sd_um"] == pytest.approx(0.0, abs=1e-3)


def test_sheet_states_its_run_and_the_seeding_beside_table1(tmp_path, monkeypatch):
    """The README's picture: one run's frame nearest t, its substrate, seed and time in the
    title, its seeded count beside Table 1's, written from a run file."""
    import matplotlib.axes
    import matplotlib.figure

    titles = []
    for cls, name in ((matplotlib.figure.Figure, "suptitle"), (matplotlib.axes.Axes, "set_title")):
        orig = getattr(cls, name)

        def spy(self, t, *a, _orig=orig, **kw):
            titles.append(t)
            return _orig(self, t, *a, **kw)
        monkeypatch.setattr(cls, name, spy)
    run = synthetic_run("33kPa", seed=4)
    nc = tmp_path / "run.nc"
    run.to_netcdf(nc)
    png = tmp_path / "sheet.png"
    assert fig1.sheet(str(nc), str(png), t=15.0) == [str(png)]
    assert_figure(str(png))
    n0, n16 = (int(np.isfinite(run["x"].values[k]).sum()) for k in (0, 1))
    panel = next(t for t in titles if t.startswith("33 kPa"))
    assert panel.startswith("33 kPa, t = 16 h, seed 4 (one run)") and f"{n16} cells" in panel
    assert titles[-1] == (f"A simulated sheet at 16 h (model, one run, as the paper's Fig. 1a)\n"
                          f"seeded {n0} cells at 0 h (Table 1 of the paper: 406 cells in a 354 µm disc)")
