"""The calibration's figure (leadercells.figures.calibration): the Pareto front (known answer),
the loss history and front from a hand-built trials table (best feasible so far, Table 2, the
best trial), the parameter moves, and the `held` figure with its race; PNG and PDF written
atomically, stating units and n (seeds)."""

import numpy as np
import pandas as pd
from testkit.figures import assert_figure, capture_figures, texts

from leadercells.figures import calibration

BLOCK = {"seeds": 3, "loss": {"claims": ["a", "b", "c", "d"], "distance_weight": 0.1,
                              "tolerance": 1.0}}


def by_label(ax, label):
    lines = [ln for ln in ax.get_lines() if ln.get_label() == label]
    assert len(lines) == 1, [ln.get_label() for ln in ax.get_lines()]
    return lines[0]


def trials():
    """Six trials: trial 0 is Table 2; trial 3 failed (not drawn); 2 and 5 infeasible."""
    return pd.DataFrame({
        "trial": [0, 1, 2, 3, 4, 5, 6],
        "state": ["COMPLETE"] * 3 + ["FAIL"] + ["COMPLETE"] * 3,
        "feasible": [True, True, False, True, True, False, True],
        "loss": [3.0, 2.5, 0.1, 0.0, 2.8, 0.2, 1.0],
        "claims_loss": [3.0, 2.0, 0.0, 0.0, 2.5, 0.1, 0.5],
        "distance": [0.0, 0.8, 0.3, 0.1, 0.4, 0.2, 1.5],
        "stage": ["s.one"] * 4 + ["s.two"] * 3,
        "held": [1, 2, 4, 0, 2, 3, 3],
        "best": [False, False, False, False, False, False, True],
        "table2": [True, False, False, False, False, False, False],
        "estimate_claim1_top": [-0.5, 0.2, 0.4, 0.0, 0.3, -0.1, 0.6],
        "estimate_claim6_flat": [0.4, 0.1, -0.2, 0.0, 0.5, 0.3, 0.2],
    })


def moves():
    return pd.DataFrame({"parameter": ["Fmax", "T0", "Fmax", "T0"],
                         "substrate": ["33kPa", "33kPa", "21kPa", "21kPa"],
                         "log2_ratio": [1.0, -0.5, 0.25, 0.0]})


def test_pareto_front_is_the_points_no_other_beats_in_both():
    x = np.array([0.0, 1.0, 2.0, 3.0, 1.0, 4.0, 0.5])
    y = np.array([5.0, 3.0, 4.0, 1.0, 3.5, 1.0, 6.0])
    assert calibration.pareto(x, y).tolist() == [0, 1, 3]   # (4, 1) ties (3, 1): beaten in x
    assert calibration.pareto(np.array([2.0]), np.array([7.0])).tolist() == [0]
    assert calibration.pareto(np.array([]), np.array([])).tolist() == []


def test_history_draws_the_loss_the_front_and_the_moves(tmp_path, monkeypatch):
    figs = capture_figures(monkeypatch)
    png, pdf = tmp_path / "calibration.png", tmp_path / "calibration.pdf"
    assert calibration.history(trials(), moves(), BLOCK, str(png), str(pdf)) == [str(png), str(pdf)]
    assert_figure(png, pdf)
    ax1, ax2, ax3 = figs[0].axes
    # the best feasible loss so far, trial by trial (the failed trial 3 is not drawn)
    best = by_label(ax1, "best feasible")
    assert list(best.get_xdata()) == [0, 1, 2, 4, 5, 6]
    assert list(best.get_ydata()) == [3.0, 2.5, 2.5, 2.5, 2.5, 1.0]
    assert list(by_label(ax1, "infeasible").get_xdata()) == [2, 5]
    assert by_label(ax1, "Table 2 (trial 0)").get_ydata()[0] == 3.0
    assert ax1.get_title() == "Loss of 6 trials (3 seeds per condition, w = 0.1)"
    assert ax1.get_ylabel().endswith("(1)")
    # the front of the feasible trials in (distance, claims loss), the best of them starred
    front = by_label(ax2, "front (feasible)")
    assert list(zip(front.get_xdata(), front.get_ydata(), strict=True)) == [(0.0, 3.0), (0.4, 2.5),
                                                                              (0.8, 2.0), (1.5, 0.5)]
    star = by_label(ax2, "best (trial 6)")
    assert (star.get_xdata()[0], star.get_ydata()[0]) == (1.5, 0.5)
    assert ax2.get_ylabel() == "claims loss (0: all 4 margins >= cap; 8 x cap at most)"
    # the moves: one bar per parameter and substrate, substrates in order
    assert [t.get_text() for t in ax3.get_legend().get_texts()] == ["21kPa", "33kPa"]
    widths = [[b.get_width() for b in c] for c in ax3.containers]
    assert widths == [[0.25, 0.0], [1.0, -0.5]]
    assert [t.get_text() for t in ax3.get_yticklabels()] == ["Fmax", "T0"]
    assert ax3.get_xlabel().startswith("log2(calibrated / Table 2)")


def test_history_without_a_feasible_trial_draws_no_front(tmp_path, monkeypatch):
    figs = capture_figures(monkeypatch)
    t = trials().assign(feasible=False)
    calibration.history(t, moves(), BLOCK, str(tmp_path / "c.png"))
    assert_figure(tmp_path / "c.png")
    labels = {ln.get_label() for ax in figs[0].axes[:2] for ln in ax.get_lines()}
    assert not labels & {"best feasible", "front (feasible)"}
    assert not any(lab.startswith("best (trial") for lab in labels)


def test_held_figure_counts_claims_held_and_draws_the_race(tmp_path, monkeypatch):
    figs = capture_figures(monkeypatch)
    races = pd.DataFrame({"trial": [6, 6, 0, 0], "n_seeds": [6, 12, 6, 12],
                          "held": [3, 2, 1, 1], "table2": [False, False, True, True]})
    png, pdf = tmp_path / "held.png", tmp_path / "held.pdf"
    calibration.held_figure(trials(), moves(), races, BLOCK, str(png), str(pdf))
    assert_figure(png, pdf)
    axes = figs[0].axes
    assert axes[0].get_title() == "Claims held per trial, 3 seeds per condition"
    assert axes[0].get_ylabel() == "claim margins held of 4 (95 % lower bound > 0)"
    assert by_label(axes[0], "chosen (trial 6)").get_ydata().tolist() == [3]
    assert by_label(axes[0], "Table 2").get_xdata().tolist() == [0]
    assert {"one", "two"} <= set(texts(figs[0]))             # the stages, by their last name
    # 6 drawn trials, 4 of them within log distance 0.5 (0, 0.3, 0.4, 0.2)
    assert axes[1].get_title() == "4 trials within log distance 0.5 of Table 2"
    # claim 1 against claim 6: trials 1, 4 and 6 hold both
    assert axes[2].get_title() == "Claim 1 against claim 6 (point estimates, 3 seeds): 3 of 6 trials hold both"
    assert not axes[3].axison                              # no curse table: the panel is off
    # the race: each candidate from the search's 3 seeds on, Table 2 in its colour
    race = {ln.get_label(): ln for ln in axes[4].get_lines()}
    assert race["Table 2"].get_xdata().tolist() == [3, 6, 12]
    assert race["Table 2"].get_ydata().tolist() == [1.0, 1.0, 1.0]
    others = [ln for ln in axes[4].get_lines() if ln.get_label() != "Table 2"]
    assert [ln.get_ydata().tolist() for ln in others] == [[3.0, 3.0, 2.0]]
    assert axes[4].get_xlabel() == "seeds per condition"


def test_held_figure_says_why_the_claim_plane_is_missing(tmp_path, monkeypatch):
    figs = capture_figures(monkeypatch)
    t = trials().drop(columns=["estimate_claim6_flat"])
    calibration.held_figure(t, moves(), None, BLOCK, str(tmp_path / "held.png"))
    assert_figure(tmp_path / "held.png")
    axes = figs[0].axes
    assert any("This search weighs no part claim6_flat" in s for s in texts(figs[0]))
    assert not axes[2].axison and not axes[4].axison       # no plane, no race


def test_held_figure_draws_the_winners_curse_clipped_and_summarised(tmp_path, monkeypatch):
    figs = capture_figures(monkeypatch)
    rows = []
    for trial, search, race in ((6, [1.0, 9.0], [0.5, 7.0]), (4, [2.0, 1.0], [1.0, 0.0]),
                                (1, [0.5, 0.5], [0.5, 0.5])):
        for s, r in zip(search, race, strict=True):
            rows.append(dict(level=1, role="selected", trial=trial, search=s, race=r,
                             curse_g=r - s, seeds_new="3-5", n_search=3))
    rows.append(dict(level=1, role="unselected", trial=0, search=-1.0, race=-1.5, curse_g=-0.5,
                     seeds_new="3-5", n_search=3))
    calibration.held_figure(trials(), moves(), None, BLOCK, str(tmp_path / "held.png"),
                            curse=pd.DataFrame(rows))
    assert_figure(tmp_path / "held.png")
    ax = figs[0].axes[3]
    assert ax.axison
    sel, ref = ax.get_lines()[:2]
    assert sel.get_xdata().max() == 6.0 and sel.get_ydata().max() == 6.0   # 9 and 7 clipped
    assert len(sel.get_xdata()) == 6 and len(ref.get_xdata()) == 1
    # the selected: mean over 3 candidates of their mean change (-1.25, -1, 0) = -0.75, with a
    # t interval; one unselected: no interval
    assert sel.get_label().startswith("level 1 selected (3; seeds 3-5): g change -0.75 [")
    assert ref.get_label() == "level 1 unselected (1; seeds 3-5): g change -0.50 sd"
    assert ax.get_title().startswith("Winner's curse on the selected (n = 3 search seeds")
    assert ax.get_xlabel() == "margin on the search's 3 seeds (pooled sd; clipped to +-6)"
