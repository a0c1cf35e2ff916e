"""The box plots (leadercells.figures.boxplot): NaN stats, levels across number formats, the
detectable difference of tests that are not significant (Figs 1-3 and the reference file: their
own test modules).

Inputs are hand-built: summary/stats tables shaped like the measurement layer's, and tiny run
Datasets following docs/netcdf.md.
"""

from __future__ import annotations

import math

import numpy as np
from testkit.figures import SUBSTRATES, assert_figure, make_stats, make_summary

from leadercells.figures import boxplot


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
