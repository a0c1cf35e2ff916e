"""The figures' shared style (leadercells.figures.style): the time step the runs took."""
from __future__ import annotations

from testkit.figures import SUBSTRATES, make_stats, make_summary

from leadercells.figures import fig2, fig3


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
