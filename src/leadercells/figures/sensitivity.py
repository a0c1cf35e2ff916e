"""The sensitivity screen's heat map (results/figures/sensitivity.png).

One panel per substrate: parameters as rows, observables as columns, colour and number the Morris
mu_star of the observable over the parameter's whole range in units of the observable's sd over
the screen's runs on that substrate (so columns of different units compare). The cells where the
paper states an effect carry its word: Fcable on leader % "none" (claim 6), Fmax on leader %
"rises, n.s." and on the area "rises" (claim 5).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from ..measure.metadata import SENSITIVITY, label
from . import style

#: (parameter, observable) -> the paper's statement, written in the cell's corner
PAPER = {
    ("Fcable", "leader_pct_border"): "paper: none",
    ("Fmax", "leader_pct_border"): "paper: rises, n.s.",
    ("Fmax", "normalised_area"): "paper: rises",
}

def scaled(indices: pd.DataFrame, runs: pd.DataFrame) -> pd.DataFrame:
    """indices with `scale` (the observable's sd over the substrate's runs) and `mu_star_sd`."""
    out = indices.copy()
    sd = {}
    for (sub, obs), _ in out.groupby(["substrate", "observable"]):
        v = pd.to_numeric(runs.loc[runs["substrate"].astype(str) == sub, obs], errors="coerce")
        sd[(sub, obs)] = float(v.std(ddof=1)) if v.notna().sum() > 1 else np.nan
    out["scale"] = [sd[(s, o)] for s, o in zip(out["substrate"], out["observable"])]
    out["mu_star_sd"] = out["mu_star"] / out["scale"].where(out["scale"] > 0)
    # an observable that never changed over the screen: no effect, not an unknown one
    out.loc[(out["scale"] == 0) & (out["mu_star"] == 0), "mu_star_sd"] = 0.0
    return out


def heatmap(indices: pd.DataFrame, runs: pd.DataFrame, block: Mapping, out_png: str,
            out_pdf: str | None = None, measure_time: float = 16.0) -> list[str]:
    t = scaled(style.read_table(indices), style.read_table(runs))
    params = list(dict.fromkeys(t["parameter"]))
    obs = list(dict.fromkeys(t["observable"]))
    subs = [s for s in style.SUBSTRATE_ORDER if s in set(t["substrate"])] + \
        [s for s in dict.fromkeys(t["substrate"]) if s not in style.SUBSTRATE_ORDER]
    vmax = float(np.nanmax(t["mu_star_sd"])) if t["mu_star_sd"].notna().any() else 1.0
    with style.style():
        fig = style.new_figure((4.2 * len(subs) + 1.0, 0.32 * len(params) + 2.4))
        axes = [fig.add_subplot(1, len(subs), i + 1) for i in range(len(subs))]
        for ax, sub in zip(axes, subs):
            mine = t[t["substrate"] == sub].set_index(["parameter", "observable"])
            grid = np.array([[mine["mu_star_sd"].get((p, o), np.nan) for o in obs] for p in params])
            im = ax.imshow(grid, cmap="viridis", vmin=0, vmax=vmax, aspect="auto")
            for i, p in enumerate(params):
                for j, o in enumerate(obs):
                    v = grid[i, j]
                    ax.text(j, i, "" if np.isnan(v) else f"{v:.1f}", ha="center", va="center",
                            fontsize=5.5, color="white" if v < 0.6 * vmax else "black")
                    if (p, o) in PAPER:
                        ax.add_patch(_box(i, j))
                        ax.text(j + 0.45, i - 0.45, PAPER[(p, o)], ha="right", va="top",
                                fontsize=3.8, color=style.EXP_COLOR)
            ax.set_xticks(range(len(obs)), [label(o, SENSITIVITY) for o in obs], rotation=90, fontsize=6.5)
            ax.set_yticks(range(len(params)), params, fontsize=7)
            lo = int(mine["n_trajectories"].min()) if len(mine) else 0
            n_traj = int(mine["n_trajectories"].max()) if len(mine) else 0
            n_runs = int(mine["n_runs"].max()) if len(mine) else 0
            fewer = f"\n({lo} trajectories where a run left an observable undefined)" \
                if lo < n_traj else ""
            ax.set_title(f"{sub}\n{n_runs} runs: {n_traj} trajectories x {len(params) + 1} points "
                         f"x {block.get('seeds', 1)} seed{fewer}", fontsize=7.5)
        fig.colorbar(im, ax=axes, shrink=0.8, label="μ* / sd over the screen (1)")
        fig.suptitle(f"Sensitivity screen at {measure_time:g} h: Morris μ*, the mean |change| of "
                     "each observable as a parameter moves across its range\n(factor ranges "
                     "log-uniform around Table 2), in units of the observable's sd over the screen's "
                     "runs", fontsize=8.5)
        fig.text(0.01, 0.002, "red boxes: the paper's statement for that pair (claims 5 and 6); "
                 "indices.csv has μ*, σ and the bootstrap interval of μ* in the observable's units",
                 fontsize=6, color=style.NOTE_COLOR, ha="left", va="bottom")
        return style.save_figure(fig, out_png, out_pdf)


def _box(i: int, j: int):
    from matplotlib.patches import Rectangle

    return Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, edgecolor=style.EXP_COLOR, lw=1.2)
