"""The calibration's figure (results/figures/calibration.png): the loss of every trial and the
best so far, the front of claims loss against the log distance from Table 2 (trial 0 is Table 2
itself, at distance 0), and each calibrated parameter's move from Table 2 per substrate. With the
`held` objective (`held_figure`): claims held per trial by stage, held against log distance,
claim 1's margin against claim 6's over every trial, the race's margins on new seeds against
the search's (the winner's curse) and the parameter moves."""

from __future__ import annotations

from collections.abc import Mapping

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
        n_m = len(block["loss"]["claims"])
        ax2.set_xlabel("log distance from Table 2, sqrt(Σ ln(value / Table 2)²) (1)")
        ax2.set_ylabel(f"claims loss (0: all {n_m} margins >= cap; {2 * n_m} x cap at most)")
        ax2.set_title("How far the parameters move against how much of the claims", fontsize=8)
        ax2.legend(fontsize=6)

        moves_panel(ax3, moves, "the best trial")
        return style.save_figure(fig, out_png, out_pdf)


def moves_panel(ax, moves: pd.DataFrame, which: str) -> None:
    """Each calibrated parameter's move, log2(calibrated / Table 2), one bar per substrate."""
    m = style.read_table(moves)
    params = list(dict.fromkeys(m["parameter"]))
    subs = [s for s in style.SUBSTRATE_ORDER if s in set(m["substrate"])]
    h = 0.8 / max(len(subs), 1)
    for k, sub in enumerate(subs):
        mine = m[m["substrate"] == sub].set_index("parameter")
        y = np.arange(len(params)) + (k - (len(subs) - 1) / 2) * h
        ax.barh(y, [mine["log2_ratio"].get(p, np.nan) for p in params], height=h,
                color=SUB_COLOURS.get(sub, "0.5"), label=sub)
    ax.axvline(0, color="k", lw=0.8)
    ax.set_yticks(range(len(params)), params)
    ax.set_xlabel("log2(calibrated / Table 2): 0 = Table 2, +-1 = doubled / halved")
    ax.set_title(f"Each parameter's move from Table 2 ({which})", fontsize=8)
    ax.legend(fontsize=6)


def curse_panel(ax, curse: pd.DataFrame, seeds) -> None:
    """The winner's curse (studies.calibration.curse): each candidate's Hedges-corrected margins on
    the seeds its race level adds against the same on the search's seeds; the selected filled,
    the references (unselected: Table 2, the start) open."""
    from ..studies.calibration.curse import curse_summary

    j_s = curse["n_search"].iloc[0]
    summary = curse_summary(curse).set_index(["level", "role"])
    marker = {0: "o", 1: "^", 2: "s"}
    for (level, role), part in curse.groupby(["level", "role"]):
        a = part["search"].to_numpy(float)
        b = part["race"].to_numpy(float)
        ok = np.isfinite(a) & np.isfinite(b)
        s = summary.loc[(level, role)]
        interval = f" [{s['low']:+.2f}, {s['high']:+.2f}]" if np.isfinite(s["low"]) else ""
        sel = role == "selected"
        ax.plot(np.clip(a[ok], -6, 6), np.clip(b[ok], -6, 6), marker.get(int(level), "D"), ms=4,
                color="k" if sel else "0.55", mfc="k" if sel else "none", alpha=0.8,
                label=f"level {int(level)} {role} ({int(s['candidates'])}; seeds {s['seeds_new']}): "
                      f"g change {s['mean']:+.2f}{interval} sd")
    ax.plot([-6, 6], [-6, 6], color="0.5", lw=0.8, ls=":")
    ax.set_xlim(-6.3, 6.3)
    ax.set_ylim(-6.3, 6.3)
    ax.set_xlabel(f"margin on the search's {seeds} seeds (pooled sd; clipped to +-6)")
    ax.set_ylabel("the same margin on the level's new seeds (pooled sd)")
    ax.set_title(f"Winner's curse on the selected (n = {int(j_s)} search seeds; mean of Hedges' g "
                 "change, 95 % t interval over candidates)", fontsize=7)
    ax.legend(fontsize=5.5, loc="upper left")


def held_figure(trials: pd.DataFrame, moves: pd.DataFrame, races: pd.DataFrame | None,
                block: Mapping, out_png: str, out_pdf: str | None = None,
                curse: pd.DataFrame | None = None) -> list[str]:
    """The figure of a `held` calibration (module docstring); `races`: the race table or None;
    `curse`: results/calibration/curse.csv (studies.calibration.curse) or None."""
    trials = style.read_table(trials)
    done = trials[trials["state"] == "COMPLETE"].sort_values("trial")
    feas = done["feasible"].astype(bool).to_numpy()
    n_m = len(block["loss"]["claims"])
    seeds = block.get("seeds")
    best = done[done["best"].astype(bool)] if "best" in done else done.iloc[:0]
    t2 = done[done["table2"].astype(bool)] if "table2" in done else done[done["trial"] == 0]

    def marks(ax, x, y):
        if len(t2):
            ax.plot(t2[x], t2[y], "s", mfc="none", mec=style.EXP_COLOR, ms=8, label="Table 2")
        if len(best):
            ax.plot(best[x], best[y], "*", color=style.EXP_COLOR, ms=13,
                    label=f"chosen (trial {int(best['trial'].iloc[0])})")

    with style.style():
        fig = style.new_figure((15.0, 8.6))
        axes = [fig.add_subplot(2, 3, i) for i in range(1, 7)]
        ax = axes[0]
        held = done["held"].to_numpy(float)
        ax.plot(done["trial"][~feas], held[~feas], "o", mfc="none", mec="0.6", ms=4, label="infeasible")
        ax.plot(done["trial"][feas], held[feas], "o", color="k", ms=4, label="feasible")
        for stage, part in done.groupby("stage", sort=False):
            ax.axvline(part["trial"].min() - 0.5, color="0.8", lw=0.8)
            ax.text(part["trial"].min(), n_m + 0.3, str(stage).split(".")[-1], fontsize=6, rotation=90,
                    va="top")
        marks(ax, "trial", "held")
        ax.set_ylim(-0.3, n_m + 0.5)
        ax.set_xlabel("trial (stages in order)")
        ax.set_ylabel(f"claim margins held of {n_m} (95 % lower bound > 0)")
        ax.set_title(f"Claims held per trial, {seeds} seeds per condition", fontsize=8)
        ax.legend(fontsize=6, loc="lower right")

        ax = axes[1]
        d = done["distance"].to_numpy(float)
        ax.plot(d[~feas], held[~feas], "o", mfc="none", mec="0.6", ms=4, label="infeasible")
        ax.plot(d[feas], held[feas], "o", color="k", ms=4, label="feasible")
        ax.axvline(0.5, color="0.5", ls=":", lw=1, label="log distance 0.5")
        marks(ax, "distance", "held")
        ax.set_ylim(-0.3, n_m + 0.5)
        ax.set_xlabel("log distance from Table 2, sqrt(Σ ln(value / Table 2)²) (1)")
        ax.set_ylabel(f"claim margins held of {n_m}")
        ax.set_title(f"{int((d <= 0.5).sum())} trials within log distance 0.5 of Table 2", fontsize=8)
        ax.legend(fontsize=6)

        ax = axes[2]
        x, y = "estimate_claim1_top", "estimate_claim6_flat"
        if x in done and y in done:
            ax.plot(done[x][~feas], done[y][~feas], "o", mfc="none", mec="0.6", ms=4, label="infeasible")
            ax.plot(done[x][feas], done[y][feas], "o", color="k", ms=4, label="feasible")
            ax.axhline(0, color="k", lw=0.6)
            ax.axvline(0, color="k", lw=0.6)
            marks(ax, x, y)
            tol = float(block["loss"].get("tolerance", 1.0))
            ax.set_xlabel("claim 1: 21 kPa's leader % above the next substrate's (pooled sd)")
            ax.set_ylabel(f"claim 6: {tol:g} - leader % spread over Fcable 100-900 (pooled sd)")
            both = int(((done[x] > 0) & (done[y] > 0)).sum())
            ax.set_title(f"Claim 1 against claim 6 (point estimates, {seeds} seeds): "
                         f"{both} of {len(done)} trials hold both", fontsize=8)
            ax.legend(fontsize=6)
        else:
            missing = [c.removeprefix("estimate_") for c in (x, y) if c not in done]
            ax.axis("off")
            ax.text(0.5, 0.5, "Claim 1 against claim 6: not drawn.\n"
                    f"This search weighs no part {' or '.join(missing)}\n"
                    "(calibration.loss.claims), so its trials carry no such estimate;\n"
                    "docs/calibration.md, \"Which claims conflict\", gives the plane\n"
                    "of a search that weighed claims 1-6.",
                    ha="center", va="center", fontsize=8, transform=ax.transAxes)

        ax = axes[3]
        if curse is not None and len(curse):
            curse_panel(ax, curse, seeds)
        else:
            ax.set_axis_off()

        ax = axes[4]
        if races is not None and len(races):
            for trial, part in races.groupby("trial"):
                row = done[done["trial"] == trial]
                xs = [int(seeds)] + list(part["n_seeds"])
                ys = [float(row["held"].iloc[0])] + list(part["held"].astype(float))
                is_t2 = bool(part["table2"].astype(bool).iloc[0])
                ax.plot(xs, ys, "-o", ms=4, color=style.EXP_COLOR if is_t2 else "0.3",
                        lw=2 if is_t2 else 0.8, label="Table 2" if is_t2 else None)
                ax.text(xs[-1], ys[-1], f" {int(trial)}", fontsize=6, va="center")
            ax.set_xlabel("seeds per condition")
            ax.set_ylim(-0.3, n_m + 0.5)
            ax.set_ylabel(f"claim margins held of {n_m}")
            ax.set_title("The race: claims held as seeds are added (candidate trial numbers)",
                         fontsize=8)
            ax.legend(fontsize=6)
        else:
            ax.set_axis_off()

        moves_panel(axes[5], moves, "the chosen trial")
        return style.save_figure(fig, out_png, out_pdf)
