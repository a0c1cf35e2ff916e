"""Fig. 2 (leadercells.figures.fig2) from the sweeps' tables, and Figs 3-4 from the substrates'."""
from __future__ import annotations

from testkit.figures import SUBSTRATES, assert_figure, make_stats, make_summary

from leadercells.figures import fig2, fig3, fig4
from leadercells.measure.reference import (
    default_reference,
)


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
