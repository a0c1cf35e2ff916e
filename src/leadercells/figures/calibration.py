"""The calibration's figure (results/figures/calibration.png): the loss of every trial and the
best so far, the front of claims loss against the log distance from Table 2 (trial 0 is Table 2
itself, at distance 0), and each calibrated parameter's move from Table 2 per substrate."""

from __future__ import annotations

from typing import Mapping

import numpy as np
import pandas as pd

from . import style

SUB_COLOURS = {"9.4kPa": "#1b9e77", "21kPa": "#d95f02", "33kPa": "#7570b3"}


def pareto(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Indices of the points no other point beats in both x and y (both minimised), by x."""
    order = np.lexsort((y, x))
    front, best = [], np.inf
    for i in order:
        if y[i] < best:
            front.append(i)
            best = y[i]
    return np.array(front, dtype=int)


def history(trials: pd.DataFrame, moves: pd.DataFrame, block: Mapping, out_png: str,
            out_pdf: str | None = None) -> list[str]:
    trials = style.read_table(trials)
    done = trials[trials["state"] == "COMPLETE"].sort_values("trial")
    feas = done["feasible"].astype(bool).to_numpy()
    with style.style():
        fig = style.new_figure((13.0, 4.2))
        ax1, ax2, ax3 = (fig.add_subplot(1, 3, i) for i in (1, 2, 3))
        n, loss = done["trial"].to_numpy(), done["loss"].to_numpy(float)
        ax1.plot(n[~feas], loss[~feas], "o", mfc="none", mec="0.6", ms=4, label="infeasible")
        ax1.plot(n[feas], loss[feas], "o", color="k", ms=4, label="feasible")
        run = np.minimum.accumulate(np.where(feas, loss, np.inf))
        ok = np.isfinite(run)
        if ok.any():
            ax1.step(n[ok], run[ok], where="post", color=style.EXP_COLOR, label="best feasible")
        t2 = done[done["trial"] == 0]
        if len(t2):
            ax1.axhline(float(t2["loss"].iloc[0]), color="0.4", ls=":", lw=1, label="Table 2 (trial 0)")
        ax1.set_xlabel("trial")
        ax1.set_ylabel("loss = claims loss + w x log distance (1)")
        ax1.set_title(f"Loss of {len(done)} trials ({block.get('seeds')} seeds per condition, "
                      f"w = {block['loss'].get('distance_weight', 0)})", fontsize=8)
        ax1.legend(fontsize=6)

        d, c = done["distance"].to_numpy(float), done["claims_loss"].to_numpy(float)
        ax2.plot(d[~feas], c[~feas], "o", mfc="none", mec="0.6", ms=4, label="infeasible")
        ax2.plot(d[feas], c[feas], "o", color="k", ms=4, label="feasible")
        if feas.any():
            idx = np.flatnonzero(feas)[pareto(d[feas], c[feas])]
            ax2.step(d[idx], c[idx], where="post", color=style.EXP_COLOR, label="front (feasible)")
        if len(t2):
            ax2.plot([0], [float(t2["claims_loss"].iloc[0])], "s", color=style.EXP_COLOR, ms=7,
                     mfc="none", label="Table 2")
        best = done.loc[done["loss"].where(done["feasible"].astype(bool)).idxmin()] \
            if feas.any() else None
        if best is not None:
            ax2.plot([best["distance"]], [best["claims_loss"]], "*", color=style.EXP_COLOR, ms=12,
                     label=f"best (trial {int(best['trial'])})")
        n_m = len(block["loss"]["margins"])
        ax2.set_xlabel("log distance from Table 2, sqrt(Σ ln(value / Table 2)²) (1)")
        ax2.set_ylabel(f"claims loss (0: all {n_m} margins >= cap; {2 * n_m} x cap at most)")
        ax2.set_title("How far the parameters move against how much of the claims", fontsize=8)
        ax2.legend(fontsize=6)

        m = style.read_table(moves)
        params = list(dict.fromkeys(m["parameter"]))
        subs = [s for s in style.SUBSTRATE_ORDER if s in set(m["substrate"])]
        h = 0.8 / max(len(subs), 1)
        for k, sub in enumerate(subs):
            mine = m[m["substrate"] == sub].set_index("parameter")
            y = np.arange(len(params)) + (k - (len(subs) - 1) / 2) * h
            ax3.barh(y, [mine["log2_ratio"].get(p, np.nan) for p in params], height=h,
                     color=SUB_COLOURS.get(sub, "0.5"), label=sub)
        ax3.axvline(0, color="k", lw=0.8)
        ax3.set_yticks(range(len(params)), params)
        ax3.set_xlabel("log2(calibrated / Table 2): 0 = Table 2, +-1 = doubled / halved")
        ax3.set_title("Each parameter's move from Table 2 (the best trial)", fontsize=8)
        ax3.legend(fontsize=6)
        return style.save_figure(fig, out_png, out_pdf)
