"""Box plots over seeds, one panel per measurement, with the statistics written on each panel.

:func:`draw_panel` is the building block of Figs 2-4; :func:`experiment_boxplot` draws one
figure per experiment for every measurement of its summary table.

Inputs are the measurement layer's tables: a summary table (one row per run: experiment,
substrate, seed, grid keys, and the ``measure_run`` keys) and a stats table (``leadercells.stats``:
columns measurement, test ('anova' | 'pairwise'), group_a, group_b, statistic, df, p,
p_bonferroni, significant, note).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import seaborn as sns

from ..measure import reference as refs
from ..measure.columns import IN_EVERY_RUN
from ..measure.reference import EXP_LABEL, NO_VALUES_NOTE
from . import style

#: the panels of an experiment's boxplot sheet (``measure.columns.IN_EVERY_RUN``)
DEFAULT_MEASUREMENTS = IN_EVERY_RUN
ALPHA = 0.05
LEVEL = "_level"


def prepare(summary_df: pd.DataFrame, group: str) -> tuple[pd.DataFrame, list[str]]:
    """Copy of the summary with a canonical level-key column, and the levels in display order."""
    if group not in summary_df.columns:
        raise KeyError(f"summary table has no column {group!r} (columns: {list(summary_df.columns)})")
    df = summary_df.copy()
    df = df[~df[group].isna()]
    df[LEVEL] = [style.level_key(v) for v in df[group]]
    return df, style.order_levels(df[group], group)


def _rows(stats_df: pd.DataFrame | None, measurement: str, test: str) -> pd.DataFrame:
    if stats_df is None or len(stats_df) == 0 or "measurement" not in stats_df.columns:
        return pd.DataFrame()
    sel = stats_df[(stats_df["measurement"] == measurement)
                   & (stats_df["test"].astype(str).str.lower() == test)]
    return sel


def _num(v) -> float:
    try:
        f = float(v)
    except (TypeError, ValueError):
        return float("nan")
    return f


def _text(v) -> str:
    return "" if v is None or (isinstance(v, float) and math.isnan(v)) else str(v).strip()


def _format_df(df) -> str:
    """Degrees of freedom as given ('2, 15', (2, 15), 2.0) -> '2, 15' / '2'; '' if missing."""
    if isinstance(df, (tuple, list, np.ndarray)):
        return ", ".join(f"{_num(d):g}" for d in df)
    f = _num(df)
    if math.isfinite(f):
        return f"{f:g}"
    return _text(df).strip("()[] ")


def anova_text(stats_df: pd.DataFrame | None, measurement: str) -> tuple[str, float]:
    """'ANOVA F(2, 15) = 3.21, p = 0.068 (n.s.)' or 'ANOVA n/a: <note>', and the p value
    ('RM ANOVA' for a design blocked by seed)."""
    rows = _rows(stats_df, measurement, "anova")
    if len(rows) == 0:
        return "ANOVA n/a: no stats row", float("nan")
    row = rows.iloc[0]
    name = "RM ANOVA" if _text(row.get("design")) == "blocked by seed" else "ANOVA"
    F, p = _num(row.get("statistic")), _num(row.get("p"))
    if not (math.isfinite(F) and math.isfinite(p)):
        note = _text(row.get("note")) or "not computed"
        return f"{name} n/a: {note}", float("nan")
    dof = _format_df(row.get("df"))
    resid = _num(row.get("df_resid"))  # leadercells.stats writes the residual df in its own column
    if dof and math.isfinite(resid):
        dof = f"{dof}, {resid:g}"
    dof = f"({dof})" if dof else ""
    return f"{name} F{dof} = {F:.3g}, {style.format_p(p)} ({style.stars(p)})", p


def detectable_text(stats_df: pd.DataFrame | None, measurement: str) -> str:
    """What the tests that are not significant could have detected at 80 % power, in the y
    axis' units, e.g. 'n.s. tests, 80 % power at Δ ≥ 2.1 (ANOVA), 3-3.4 (3 pairs)', or '' if every
    test is significant.

    From the stats table's min_detectable column (absent in older tables: '')."""
    if stats_df is None or "min_detectable" not in getattr(stats_df, "columns", ()):
        return ""
    parts = []
    anova = _rows(stats_df, measurement, "anova")
    if len(anova):
        v = _num(anova.iloc[0].get("min_detectable"))
        if math.isfinite(v):
            parts.append(f"{v:.3g} (ANOVA)")
    pw = pd.to_numeric(_rows(stats_df, measurement, "pairwise").get("min_detectable",
                                                                    pd.Series(dtype=float)),
                       errors="coerce").dropna()
    if len(pw):
        lo, hi = float(pw.min()), float(pw.max())
        parts.append(f"{lo:.3g}" + (f"-{hi:.3g}" if hi > lo * 1.005 else "")
                     + f" ({len(pw)} pair{'s' if len(pw) > 1 else ''})")
    return ("n.s. tests, 80 % power at Δ ≥ " + ", ".join(parts)) if parts else ""


def significant_pairs(stats_df: pd.DataFrame | None, measurement: str,
                      order: list[str]) -> tuple[list[tuple[str, str, float]], int]:
    """Bonferroni-significant pairs (level_a, level_b, p_bonferroni), most significant first,
    and the number of pairwise tests with a finite corrected p."""
    rows = _rows(stats_df, measurement, "pairwise")
    pairs, n_tested = [], 0
    for _, row in rows.iterrows():
        a, b = style.level_key(row.get("group_a")), style.level_key(row.get("group_b"))
        pb = _num(row.get("p_bonferroni"))
        if not math.isfinite(pb):
            continue
        n_tested += 1
        sig = row.get("significant")
        if isinstance(sig, str):
            sig = sig.strip().lower() in ("true", "1", "yes")
        elif sig is None or (isinstance(sig, float) and math.isnan(sig)):
            sig = pb < ALPHA
        if bool(sig) and a in order and b in order:
            pairs.append((a, b, pb))
    pairs.sort(key=lambda t: t[2])
    return pairs, n_tested


#: Seed of the sideways jitter of the seed points (any fixed value: the figures repeat bit for bit).
JITTER_SEED = 0


def draw_panel(ax, df: pd.DataFrame, stats_df: pd.DataFrame | None, group: str,
               measurement: str, order: list[str], *, title: str | None = None,
               ref_by_level: dict[str, tuple[float, float]] | None = None,
               ref_line: tuple[float, float] | None = None,
               expect_reference: bool = False, claim: str | None = None,
               max_brackets: int = 3, xlabel: str | None = None) -> dict:
    """One measurement against the levels of ``group``: boxes over seeds, seeds as points.

    ``df`` comes from :func:`prepare`. Experimental values are drawn in red: ``ref_by_level``
    ({level key: (mean, sd)}) as markers beside the boxes, ``ref_line`` (mean, sd) as a
    horizontal line and band. With ``expect_reference`` and no experimental value, the panel says
    so (and shows ``claim``, the paper's trend, if given). Returns what was drawn.
    """
    default_title, ylabel = style.measurement_labels(measurement)
    title = title or default_title
    if measurement in df.columns:
        vals = pd.to_numeric(df[measurement], errors="coerce")
        data = pd.DataFrame({LEVEL: df[LEVEL].values, "value": vals.values})
        data = data[np.isfinite(data["value"])]
    else:
        data = pd.DataFrame({LEVEL: [], "value": []})
    counts = data.groupby(LEVEL)["value"].size().reindex(order, fill_value=0)
    pos = {lvl: i for i, lvl in enumerate(order)}

    if len(data):
        sns.boxplot(data=data, x=LEVEL, y="value", order=order, ax=ax, color="0.9",
                    linecolor=style.MODEL_COLOR, linewidth=1.0, width=0.55, showfliers=False)
        # one point per seed, jittered sideways by a seeded generator (same figure every run;
        # seaborn's stripplot draws its jitter from numpy's global random state)
        jitter = np.random.default_rng(JITTER_SEED).uniform(-0.15, 0.15, len(data))
        ax.scatter(data[LEVEL].map(pos).to_numpy(float) + jitter, data["value"].to_numpy(float),
                   s=3.5 ** 2, color=style.MODEL_COLOR, alpha=0.85, zorder=3, linewidths=0)
    else:
        why = "not in the summary table" if measurement not in df.columns else "no finite values"
        ax.text(0.5, 0.5, f"{measurement}: {why}", transform=ax.transAxes,
                ha="center", va="center", color=style.NOTE_COLOR)
    ax.set_xlim(-0.6, len(order) - 0.4)
    ax.set_xticks(range(len(order)))
    ax.set_xticklabels([f"{style.level_tick(lv, group)}\nn={counts[lv]}" for lv in order],
                       fontsize=8 if len(order) <= 6 else 7)
    ax.set_xlabel(xlabel or style.group_label(group) + "   (n = seeds per level)")
    ax.set_ylabel(ylabel)

    has_ref = False
    if ref_by_level:
        for lvl, (mean, sd) in ref_by_level.items():
            if lvl not in pos:
                continue
            ax.errorbar(pos[lvl] + 0.36, mean, yerr=sd if math.isfinite(sd) else None,
                        fmt="D", color=style.EXP_COLOR, ms=5, capsize=3, zorder=4)
            has_ref = True
    if ref_line is not None:
        mean, sd = ref_line
        ax.axhline(mean, color=style.EXP_COLOR, ls="--", lw=1.2, zorder=1)
        if math.isfinite(sd):
            ax.axhspan(mean - sd, mean + sd, color=style.EXP_COLOR, alpha=0.12, lw=0, zorder=0)
        has_ref = True

    # statistics
    a_text, _ = anova_text(stats_df, measurement)
    pairs, n_tested = significant_pairs(stats_df, measurement, order)
    lines = [title, a_text]
    if n_tested:
        shown = "bracketed" if 0 < len(pairs) <= max_brackets else ""
        lines.append(f"Bonferroni: {len(pairs)} of {n_tested} pairs p < {ALPHA:g}"
                     + (f" ({shown})" if shown else ""))
    power = detectable_text(stats_df, measurement)
    if power:
        lines.append(power)
    ax.set_title("\n".join(lines))
    if len(data):
        lo, hi = float(data["value"].min()), float(data["value"].max())
        if ref_by_level:
            for mean, sd in ref_by_level.values():
                hi = max(hi, mean + (sd if math.isfinite(sd) else 0.0))
                lo = min(lo, mean - (sd if math.isfinite(sd) else 0.0))
        if ref_line is not None:
            hi, lo = max(hi, ref_line[0]), min(lo, ref_line[0])
        span = (hi - lo) or max(abs(hi), 1.0)
        step = 0.11 * span
        if 0 < len(pairs) <= max_brackets:
            # short brackets low, long ones above, so no line crosses another's asterisks
            pairs_drawn = sorted(pairs, key=lambda t: (abs(pos[t[0]] - pos[t[1]]),
                                                       min(pos[t[0]], pos[t[1]])))
            for j, (a, b, pb) in enumerate(pairs_drawn):
                y = hi + (j + 1) * step
                xa, xb = sorted((pos[a], pos[b]))
                ax.plot([xa, xa, xb, xb], [y - step * 0.3, y, y, y - step * 0.3],
                        color=style.MODEL_COLOR, lw=0.9)
                ax.text((xa + xb) / 2, y, style.stars(pb), ha="center", va="bottom", fontsize=9)
            hi = hi + (len(pairs) + 0.6) * step
        ax.set_ylim(lo - 0.08 * span, hi + 0.08 * span)

    # notes under the axis: the paper's trend, and that no experimental value was transcribed
    anchor = ax.xaxis.label
    notes = []
    if claim:
        notes.append((claim, style.CLAIM_COLOR))
    if expect_reference and not has_ref:
        notes.append((NO_VALUES_NOTE, style.NOTE_COLOR))
    for text, colour in notes:
        anchor = ax.annotate(text, xy=(0.5, 0.0), xycoords=anchor, xytext=(0, -2),
                             textcoords="offset points", ha="center", va="top", fontsize=7.5,
                             color=colour, style="italic")
    return {"counts": counts.to_dict(), "anova": a_text, "pairs": pairs, "has_reference": has_ref}


def substrate_panels(axes_and_measurements, df: pd.DataFrame, stats_df: pd.DataFrame | None,
                     order: list[str], ref: dict) -> bool:
    """Per-substrate panels (Figs 3 and 4) with the experiment's values from ``ref`` as red
    markers, or, where none is transcribed, the paper's claim. Returns whether any experimental
    value was drawn."""
    drawn = False
    for ax, m in axes_and_measurements:
        info = draw_panel(ax, df, stats_df, "substrate", m, order,
                          ref_by_level=refs.experiment_values(ref, m), expect_reference=True,
                          claim=refs.claim("experiment", m))
        drawn |= info["has_reference"]
    return drawn


def figure_legend(fig, reference: str | None = None, reference_label: str = EXP_LABEL) -> None:
    """One legend for the whole figure, under the panels: the model's boxes and points, and the
    experiment's red markers (``reference='marker'``) or line (``'line'``) if any was drawn."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    handles = [Patch(facecolor="0.9", edgecolor=style.MODEL_COLOR,
                     label="model (this work): box = quartiles over seeds"),
               Line2D([], [], ls="", marker="o", ms=4, color=style.MODEL_COLOR,
                      label="model: one point per seed")]
    if reference == "marker":
        handles.append(Line2D([], [], ls="", marker="D", ms=5, color=style.EXP_COLOR,
                              label=reference_label))
    elif reference == "line":
        handles.append(Line2D([], [], ls="--", color=style.EXP_COLOR, label=reference_label))
    fig.legend(handles=handles, loc="outside lower center", ncols=len(handles), frameon=False)


def experiment_boxplot(summary_df, stats_df, group: str, out_png: str, out_pdf: str | None = None,
                       measurements=None) -> list[str]:
    """One panel per measurement against the levels of ``group`` (e.g. 'substrate', 'Fmax').

    ``summary_df`` / ``stats_df``: DataFrames or CSV paths (stats may be None). Each panel: seaborn
    boxes over seeds with the seeds as points, n per level on the axis, ANOVA F and p in the
    title, brackets and asterisks for up to three Bonferroni-significant pairs (else their count),
    and for the tests that are not significant the difference they could have detected.
    Writes ``out_png`` at 200 dpi (and ``out_pdf``) atomically; returns the written paths.
    """
    summary = style.read_table(summary_df)
    stats = None if stats_df is None else style.read_table(stats_df)
    measurements = list(measurements or DEFAULT_MEASUREMENTS)
    df, order = prepare(summary, group)
    ncols = min(3, len(measurements))
    nrows = math.ceil(len(measurements) / ncols)
    panel_w = max(3.8, 0.42 * len(order) + 1.8)
    with style.style():
        fig = style.new_figure((panel_w * ncols, 3.9 * nrows))
        axes = fig.subplots(nrows, ncols, squeeze=False).ravel()
        for ax, m in zip(axes, measurements):
            draw_panel(ax, df, stats, group, m, order)
        for ax in axes[len(measurements):]:
            ax.set_visible(False)
        figure_legend(fig)
        exps = [str(e) for e in summary.get("experiment", pd.Series(dtype=str)).dropna().unique()]
        name = ", ".join(exps) if exps else "experiment"
        dt = style.time_step_label(summary)
        fig.suptitle(f"{name}: model measurements per {group} level "
                     f"(boxes and points over seeds; n seeds per level under each box"
                     f"{'; ' + dt if dt else ''})")
        return style.save_figure(fig, out_png, out_pdf)
