"""The sensitivity screen's heat map (leadercells.figures.sensitivity): mu_star in units of the
observable's sd over the substrate's runs (known answers, the no-change and one-run cases), and
the figure drawn from hand-built indices: panels in substrate order, one colour scale, the paper's
words on their cells, n of runs, trajectories and seeds; PNG and PDF written atomically."""

import math

import numpy as np
import pandas as pd
import pytest
from testkit.figures import assert_figure, capture_figures

from leadercells.figures import sensitivity

PARAMS, OBS = ["Fmax", "Fcable"], ["leader_pct_border", "normalised_area"]
MU = {("9.4kPa", "Fmax", "leader_pct_border"): 0.5, ("9.4kPa", "Fmax", "normalised_area"): 0.0,
      ("9.4kPa", "Fcable", "leader_pct_border"): 2.0, ("9.4kPa", "Fcable", "normalised_area"): 0.2,
      ("33kPa", "Fmax", "leader_pct_border"): 4.0, ("33kPa", "Fmax", "normalised_area"): 0.35,
      ("33kPa", "Fcable", "leader_pct_border"): 1.0, ("33kPa", "Fcable", "normalised_area"): 0.7}


def indices():
    # 33 kPa listed first: the panels still go by substrate order
    rows = [dict(substrate=s, parameter=p, observable=o, mu_star=MU[(s, p, o)],
                 n_trajectories=4 if (s, p) != ("33kPa", "Fcable") else 3, n_runs=12)
            for s in ("33kPa", "9.4kPa") for p in PARAMS for o in OBS]
    return pd.DataFrame(rows)


def runs():
    return pd.DataFrame({"substrate": ["9.4kPa"] * 3 + ["33kPa"] * 2,
                         "leader_pct_border": [1.0, 2.0, 3.0, 2.0, 6.0],     # sd 1 and 2 sqrt 2
                         "normalised_area": [1.5, 1.5, 1.5, 1.0, 2.0]})      # sd 0 and 1/sqrt 2


def test_mu_star_is_scaled_by_the_observables_sd_over_the_substrates_runs():
    t = sensitivity.scaled(indices(), runs()).set_index(["substrate", "parameter", "observable"])
    assert t.loc[("9.4kPa", "Fcable", "leader_pct_border"), "scale"] == pytest.approx(1.0)
    assert t.loc[("9.4kPa", "Fcable", "leader_pct_border"), "mu_star_sd"] == pytest.approx(2.0)
    assert t.loc[("33kPa", "Fmax", "leader_pct_border"), "mu_star_sd"] == pytest.approx(4 / math.sqrt(8))
    assert t.loc[("33kPa", "Fcable", "normalised_area"), "mu_star_sd"] == pytest.approx(
        0.7 * math.sqrt(2))
    # an observable that never changed: no effect where mu_star is 0, unknown where it is not
    assert t.loc[("9.4kPa", "Fmax", "normalised_area"), "mu_star_sd"] == 0.0
    assert np.isnan(t.loc[("9.4kPa", "Fcable", "normalised_area"), "mu_star_sd"])
    # one run: no sd, no scale
    one = sensitivity.scaled(indices(), runs().iloc[[0, 3, 4]])
    assert one.loc[one["substrate"] == "9.4kPa", "mu_star_sd"].isna().all()
    assert list(one.columns[:6]) == list(indices().columns)       # the input's columns kept


def test_heatmap_panels_numbers_and_the_papers_words(tmp_path, monkeypatch):
    figs = capture_figures(monkeypatch)
    png, pdf = tmp_path / "sensitivity.png", tmp_path / "sensitivity.pdf"
    got = sensitivity.heatmap(indices(), runs(), {"seeds": 2}, str(png), str(pdf), measure_time=16.0)
    assert got == [str(png), str(pdf)]
    assert_figure(png, pdf)
    fig = figs[0]
    panels = [a for a in fig.axes if a.images]
    assert [a.get_title().split("\n")[0] for a in panels] == ["9.4kPa", "33kPa"]
    assert panels[0].get_title() == "9.4kPa\n12 runs: 4 trajectories x 3 points x 2 seed"
    assert panels[1].get_title().endswith(
        "\n(3 trajectories where a run left an observable undefined)")
    # one colour scale over both panels, up to the largest scaled mu_star (2.0 at 9.4 kPa)
    assert [a.images[0].get_clim() for a in panels] == [(0.0, pytest.approx(2.0))] * 2
    np.testing.assert_allclose(np.ma.filled(panels[0].images[0].get_array(), np.nan),
                               [[0.5, 0.0], [2.0, np.nan]])
    numbers = [t.get_text() for t in panels[0].texts if not t.get_text().startswith("paper")]
    assert numbers == ["0.5", "0.0", "2.0", ""]
    # the paper's statement on its three pairs, boxed, in each panel
    for ax in panels:
        words = sorted(t.get_text() for t in ax.texts if t.get_text().startswith("paper"))
        assert words == ["paper: none", "paper: rises", "paper: rises, n.s."]
        assert len(ax.patches) == 3
    assert [t.get_text() for t in panels[0].get_yticklabels()] == PARAMS
    bar = [a for a in fig.axes if not a.images]
    assert bar and bar[0].get_ylabel() == "μ* / sd over the screen (1)"
    assert fig.get_suptitle().startswith("Sensitivity screen at 16 h")
