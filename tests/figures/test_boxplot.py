"""Figures layer: every writer makes a non-empty 200-dpi PNG and a PDF; Table 1 numbers are right
on a hexagonal lattice; the reference file loads and rejects bad values by name.

Inputs are hand-built: summary/stats tables shaped like the measurement layer's, and tiny run
Datasets following docs/netcdf.md.
"""

from __future__ import annotations

import itertools
import json
import math
import os
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr
from conftest import hex_disc
from PIL import Image

from leadercells.figures import boxplot, fig1, fig2, fig3, fig4
from leadercells.measure import TABLE1_COLUMNS, neighbour_stats, table1
from leadercells.measure.reference import (
    ReferenceValueError,
    default_reference,
    load_reference,
    validate_reference,
)

ROOT = next(p for p in Path(__file__).resolve().parents if (p / "pyproject.toml").is_file())
SUBSTRATES = ["9.4kPa", "21kPa", "33kPa"]
MEASUREMENTS = list(boxplot.DEFAULT_MEASUREMENTS)


# --------------------------------------------------------------------------- hand-built inputs
def make_summary(experiment, group, levels, n_seeds=3, seed=0):
    rng = np.random.default_rng(seed)
    rows = []
    for i, level in enumerate(levels):
        for s in range(n_seeds):
            row = {"experiment": experiment, "seed": s,
                   "substrate": level if group == "substrate" else "33kPa"}
            if group != "substrate":
                row[group] = level
            row.update(leader_pct_border=5 + i + rng.normal(0, 1), leader_pct_all=1.0,
                       normalised_area=1.5 + 0.2 * i + rng.normal(0, 0.02), area_um2=1e5,
                       radial_velocity=8 + 2 * i + rng.normal(0, 0.5),
                       piv_velocity=12 + 2 * i + rng.normal(0, 0.5),
                       n_cells=500 + 40 * i + int(rng.integers(0, 5)), n_detached=0,
                       detached_pct=0.1 * i + abs(rng.normal(0, 0.05)), n_border=100,
                       n_leaders=5, time_h=16.0)
            rows.append(row)
    return pd.DataFrame(rows)


def make_stats(summary, group, nan_anova_for=()):
    """A stats table in the leadercells.stats layout (values need not be right, only well formed)."""
    levels = list(dict.fromkeys(summary[group]))
    pairs = list(itertools.combinations(levels, 2))
    rows = []
    for m in MEASUREMENTS:
        nan = m in nan_anova_for
        rows.append(dict(measurement=m, test="anova", group_a=np.nan, group_b=np.nan,
                         statistic=np.nan if nan else 12.3, df=f"{len(levels) - 1}, 6",
                         p=np.nan if nan else 0.004, p_bonferroni=np.nan, significant=False,
                         note="fewer than two finite values per level" if nan else ""))
        for k, (a, b) in enumerate(pairs):
            pb = 0.01 if k == 0 else 0.6
            rows.append(dict(measurement=m, test="pairwise", group_a=a, group_b=b,
                             statistic=3.0, df=4.0, p=pb / len(pairs), p_bonferroni=pb,
                             significant=pb < 0.05, note=""))
    return pd.DataFrame(rows)



def _border(xy, shell):
    """border_rank for cells in the outer shell, counter-clockwise by polar angle."""
    r = np.hypot(xy[:, 0], xy[:, 1])
    on = np.flatnonzero(r > r.max() - shell)
    rank = np.full(len(xy), -1, dtype=np.int16)
    rank[on[np.argsort(np.arctan2(xy[on, 1], xy[on, 0]))]] = np.arange(len(on))
    return rank


def synthetic_run(substrate="21kPa", seed=0, spacing=18.0, radius=90.0, n_born=25):
    """A run file per docs/netcdf.md: frames at 0 and 16 h, a hexagonal disc of seeded cells
    (expanded by 1.3 at 16 h), some born cells, some leaders, border_rank set."""
    rng = np.random.default_rng(seed)
    xy0 = hex_disc(spacing, radius, 10.0)  # off the sector edges
    n0 = len(xy0)
    xy16 = 1.3 * xy0 + rng.normal(0, 0.5, xy0.shape)
    mothers = rng.choice(np.flatnonzero(np.hypot(*xy0.T) < radius - 2 * spacing), n_born,
                         replace=False)
    angle = np.radians(40.0)
    born = xy16[mothers] + 0.5 * 1.3 * spacing * np.array([math.cos(angle), math.sin(angle)])
    n = n0 + n_born
    x = np.full((2, n), np.nan, np.float32)
    y = np.full((2, n), np.nan, np.float32)
    x[0, :n0], y[0, :n0] = xy0.T
    x[1, :n0], y[1, :n0] = xy16.T
    x[1, n0:], y[1, n0:] = born.T
    rank = np.full((2, n), -1, np.int16)
    rank[0, :n0] = _border(xy0, 0.6 * spacing)
    rank[1] = _border(np.column_stack([x[1], y[1]]), 0.6 * 1.3 * spacing)
    border = (rank >= 0).astype(np.int8)
    leader = np.zeros((2, n), np.int8)
    leader[1, np.flatnonzero(rank[1] % 5 == 0)] = 1
    leader[1, rank[1] < 0] = 0
    zeros = np.zeros((2, n), np.int8)
    vel = np.where(np.isfinite(x), 1.0, np.nan).astype(np.float32)
    H = np.where(rank >= 0, -0.01, np.nan).astype(np.float32)
    params = {"diameter": 2 * radius + 10.0, "n_cells": n0, "r_cut": 25.0}
    return xr.Dataset(
        {"x": (("time", "cell"), x), "y": (("time", "cell"), y),
         "vx": (("time", "cell"), vel), "vy": (("time", "cell"), vel),
         "border": (("time", "cell"), border), "border_rank": (("time", "cell"), rank),
         "leader": (("time", "cell"), leader), "detached": (("time", "cell"), zeros),
         "H": (("time", "cell"), H),
         "density": (("time", "cell"), np.where(np.isfinite(x), 0.004, np.nan)),
         "parent": ("cell", np.r_[np.full(n0, -1), mothers].astype(np.int64)),
         "birth_time": ("cell", np.r_[np.zeros(n0), np.full(n_born, 8.0)])},
        coords={"time": [0.0, 16.0], "cell": np.arange(n)},
        attrs={"params": json.dumps(params), "substrate": substrate, "seed": seed},
    )


def assert_figure(png, pdf=None):
    assert os.path.getsize(png) > 10_000
    with Image.open(png) as im:
        dpi = im.info["dpi"]
        assert im.format == "PNG"
    assert dpi == pytest.approx((200, 200), abs=0.5)
    if pdf is not None:
        with open(pdf, "rb") as fh:
            assert fh.read(5) == b"%PDF-"
        assert os.path.getsize(pdf) > 5_000
    leftovers = [f for f in os.listdir(os.path.dirname(png)) if ".tmp" in f]
    assert not leftovers, leftovers


# --------------------------------------------------------------------------- reference file
def test_shipped_reference_loads_with_table1_and_null_figure_values():
    ref = load_reference(ROOT / "config" / "reference.yaml")
    assert ref == default_reference()
    assert ref["seeding"]["21kPa"]["distance_mean_um"] == 17.69
    assert ref["seeding"]["9.4kPa"]["n_cells"] == 325
    leaves = [v for m in ref["experiment"].values() for s in m.values() for v in s.values()]
    leaves += [v for e in ref["sweeps"].values() for m in e.values() for v in m.values()]
    assert leaves and all(v is None for v in leaves)


def test_bad_reference_value_names_the_key(tmp_path):
    bad = tmp_path / "reference.yaml"
    bad.write_text("experiment:\n  n_cells:\n    21kPa: {mean: lots, sd: null}\n")
    with pytest.raises(ReferenceValueError, match=r"experiment\.n_cells\.21kPa\.mean"):
        load_reference(bad)
    with pytest.raises(ReferenceValueError, match=r"seeding\.33kPa\.n_cells"):
        validate_reference({"seeding": {"33kPa": {"n_cells": 406.5}}})
    with pytest.raises(ReferenceValueError, match=r"experiment\.leader_pct\b"):
        validate_reference({"experiment": {"leader_pct": {}}})
    with pytest.raises(ReferenceValueError, match=r"sweeps\.fmax_sweep\.leader_pct_border\.sd"):
        validate_reference({"sweeps": {"fmax_sweep": {"leader_pct_border": {"sd": 1.0}}}})


# --------------------------------------------------------------------------- box plots
def test_experiment_boxplot_handles_nan_stats(tmp_path):
    summary = make_summary("substrates", "substrate", SUBSTRATES)
    stats = make_stats(summary, "substrate", nan_anova_for=("detached_pct",))
    png, pdf = tmp_path / "box.png", tmp_path / "box.pdf"
    written = boxplot.experiment_boxplot(summary, stats, "substrate", str(png), str(pdf))
    assert written == [str(png), str(pdf)]
    assert_figure(str(png), str(pdf))
    text, p = boxplot.anova_text(stats, "detached_pct")
    assert text == "ANOVA n/a: fewer than two finite values per level" and math.isnan(p)
    assert boxplot.anova_text(stats, "n_cells")[0].startswith("ANOVA F(2, 6) = 12.3")
    pairs, n_tested = boxplot.significant_pairs(stats, "n_cells", SUBSTRATES)
    assert pairs == [("9.4kPa", "21kPa", 0.01)] and n_tested == 3


def test_levels_match_across_number_formats():
    summary = make_summary("fmax_sweep", "Fmax", [1600.0, 1700.0])
    stats = make_stats(summary, "Fmax").astype({"group_a": str, "group_b": str})
    df, order = boxplot.prepare(summary, "Fmax")
    assert order == ["1600", "1700"]
    assert boxplot.significant_pairs(stats, "leader_pct_border", order)[0] == [
        ("1600", "1700", 0.01)]


def test_fig2_fig3_fig4(tmp_path):
    fmax = make_summary("fmax_sweep", "Fmax", [1600.0, 1900.0, 2200.0, 2500.0])
    fcable = make_summary("fcable_sweep", "Fcable", [100.0, 500.0, 900.0])
    paths = {}
    for name, df, group in (("fmax", fmax, "Fmax"), ("fcable", fcable, "Fcable")):
        paths[name] = (tmp_path / f"{name}_summary.csv", tmp_path / f"{name}_stats.csv")
        df.to_csv(paths[name][0], index=False)
        make_stats(df, group).to_csv(paths[name][1], index=False)
    out = tmp_path / "figs"
    fig2.make(*paths["fmax"], *paths["fcable"], str(out / "fig2.png"), str(out / "fig2.pdf"))
    assert_figure(str(out / "fig2.png"), str(out / "fig2.pdf"))
    # the workflow's generic call: lists of summaries and stats (here in the other order)
    fig2.make([paths["fcable"][0], paths["fmax"][0]], [paths["fcable"][1], paths["fmax"][1]],
              str(out / "fig2b.png"), str(out / "fig2b.pdf"), None)
    assert_figure(str(out / "fig2b.png"), str(out / "fig2b.pdf"))
    assert fig2._match_sweeps([fcable, fmax], [fcable, fmax])["fmax_sweep"][0].equals(fmax)

    summary = make_summary("substrates", "substrate", SUBSTRATES)
    stats = make_stats(summary, "substrate")
    ref = default_reference()
    ref["experiment"]["leader_pct_border"]["21kPa"] = {"mean": 8.0, "sd": 1.0}
    ref["experiment"]["n_cells"]["33kPa"] = {"mean": 560.0, "sd": None}
    for mod in (fig3, fig4):
        png, pdf = out / f"{mod.__name__[-4:]}.png", out / f"{mod.__name__[-4:]}.pdf"
        assert mod.make(summary, stats, str(png), str(pdf), reference=ref) == [str(png), str(pdf)]
        assert_figure(str(png), str(pdf))


def test_figures_state_the_time_step_the_runs_took(tmp_path, monkeypatch):
    import matplotlib.figure

    from leadercells.figures import style

    fmax = make_summary("fmax_sweep", "Fmax", [1600.0, 2500.0])
    assert style.time_step_label(fmax) == ""                       # a summary without dt_min
    assert style.time_step_label(fmax.assign(dt_min=2.5)) == "dt 2.5 min"
    assert style.time_step_label(fmax.assign(dt_min=[1.0] * 3 + [2.5] * 3)) == "dt 1-2.5 min"
    titles = []
    for cls in (matplotlib.figure.Figure, matplotlib.figure.SubFigure):
        def spy(self, t, *a, _orig=cls.suptitle, **kw):
            titles.append(t)
            return _orig(self, t, *a, **kw)
        monkeypatch.setattr(cls, "suptitle", spy)
    fmax, fcable = fmax.assign(dt_min=2.5), make_summary("fcable_sweep", "Fcable", [100.0, 900.0])
    fig2.make(fmax, make_stats(fmax, "Fmax"), fcable.assign(dt_min=2.5), make_stats(fcable, "Fcable"),
              str(tmp_path / "fig2.png"))
    assert sum("dt 2.5 min" in t for t in titles) == 2              # both sweep panels
    subs = make_summary("substrates", "substrate", SUBSTRATES).assign(dt_min=1.0)
    fig3.make(subs, make_stats(subs, "substrate"), str(tmp_path / "fig3.png"), None)
    assert titles[-1].endswith("(dt 1 min)")


def test_the_same_tables_give_the_same_figure_bytes(tmp_path):
    """Seed points are jittered by a seeded generator and PDFs carry no date: a figure repeats
    bit for bit (matplotlib's global random state is stirred in between)."""
    subs = make_summary("substrates", "substrate", SUBSTRATES)
    stats = make_stats(subs, "substrate")
    out = []
    for k in range(2):
        np.random.seed(k)
        png, pdf = tmp_path / f"fig3_{k}.png", tmp_path / f"fig3_{k}.pdf"
        fig3.make(subs, stats, str(png), str(pdf))
        out.append((png.read_bytes(), pdf.read_bytes()))
    assert out[0] == out[1]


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


def test_panels_state_the_detectable_difference_of_tests_that_are_not_significant():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    summary = make_summary("fmax_sweep", "Fmax", [1600, 1700, 1800])
    stats = make_stats(summary, "Fmax")
    stats["min_detectable"] = np.nan
    stats["design"] = "blocked by seed"
    ns = (stats["measurement"] == "n_cells") & (stats["test"] == "pairwise") & \
        (stats["p_bonferroni"] > 0.05)
    stats.loc[ns, "min_detectable"] = [31.0, 47.5]
    stats.loc[(stats["measurement"] == "n_cells") & (stats["test"] == "anova"),
              "min_detectable"] = 22.0
    assert boxplot.detectable_text(stats, "n_cells") == \
        "n.s. tests, 80 % power at Δ ≥ 22 (ANOVA), 31-47.5 (2 pairs)"
    assert boxplot.detectable_text(stats, "piv_velocity") == ""
    assert boxplot.detectable_text(stats.drop(columns="min_detectable"), "n_cells") == ""
    df, order = boxplot.prepare(summary, "Fmax")
    fig, ax = plt.subplots()
    boxplot.draw_panel(ax, df, stats, "Fmax", "n_cells", order)
    assert "Δ ≥ 22 (ANOVA)" in ax.get_title() and ax.get_title().splitlines()[1].startswith("RM ANOVA")
    plt.close(fig)
