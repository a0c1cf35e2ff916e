"""Fig. 2: leader cells at 16 h against Fmax (a, Fcable 800) and Fcable (b, Fmax 1900) on 33 kPa
(paper Fig. 2), each with the detached-cell percentage of the same runs underneath (the paper
attributes the drop in leaders at high Fmax to detachment).

Model: boxes and points over seeds (black); the 33 kPa experiment: a red dashed line and band
from config/reference.yaml (null by default, so the panels print the paper's claims 5 and 6).
"""

from __future__ import annotations

from ..measure import reference as refs
from . import boxplot, style

SWEEPS = (("a", "fmax_sweep", "Fmax", "$F_{max}$ sweep at $F_{cable}$ = 800 µm h$^{-2}$, 33 kPa"),
          ("b", "fcable_sweep", "Fcable", "$F_{cable}$ sweep at $F_{max}$ = 1900 µm h$^{-2}$, 33 kPa"))


def make(fmax_summary_csv, fmax_stats_csv, fcable_summary_csv, fcable_stats_csv, out_png=None,
         out_pdf=None, reference=None) -> list[str]:
    """Write Fig. 2 (PNG at 200 dpi and PDF, atomically); returns the written paths.

    The four tables are the sweeps' summary and stats (paths or DataFrames); the summaries need
    the grid column (Fmax, Fcable), leader_pct_border and detached_pct. reference: None (the
    shipped defaults), a reference.yaml path, or its dict.

    Also accepted, as the workflow's generic figure script calls every figure:
    ``make([fmax_summary, fcable_summary], [fmax_stats, fcable_stats], out_png, out_pdf,
    reference)``; the tables are matched to the sweeps by their ``experiment`` column, else
    taken in that order.
    """
    if isinstance(fmax_summary_csv, (list, tuple)):
        out_png, out_pdf, reference = fcable_summary_csv, fcable_stats_csv, out_png
        tables = _match_sweeps(list(fmax_summary_csv), list(fmax_stats_csv))
    else:
        tables = {"fmax_sweep": (style.read_table(fmax_summary_csv),
                                 style.read_table(fmax_stats_csv)),
                  "fcable_sweep": (style.read_table(fcable_summary_csv),
                                   style.read_table(fcable_stats_csv))}
    if out_png is None:
        raise TypeError("fig2.make: out_png is required")
    ref = refs.as_reference(reference)
    any_ref = False
    with style.style():
        fig = style.new_figure((15.0, 7.6))
        subfigs = fig.subfigures(1, len(SWEEPS))
        for sub, (label, sweep, group, title) in zip(subfigs, SWEEPS):
            summary, stats = tables[sweep]
            df, order = boxplot.prepare(summary, group)
            ax_l, ax_d = sub.subplots(2, 1, height_ratios=[1.0, 0.62])
            line = refs.sweep_value(ref, sweep, "leader_pct_border")
            info = boxplot.draw_panel(ax_l, df, stats, group, "leader_pct_border", order,
                                      ref_line=line, expect_reference=True,
                                      claim=refs.claim(sweep, "leader_pct_border"))
            any_ref |= info["has_reference"]
            boxplot.draw_panel(ax_d, df, stats, group, "detached_pct", order,
                               title="Detached cells at 16 h (same runs)",
                               claim=refs.claim(sweep, "detached_pct"))
            dt = style.time_step_label(summary)
            sub.suptitle(f"{label}   {title}" + (f", {dt}" if dt else ""), x=0.02, ha="left",
                         fontweight="bold")
        boxplot.figure_legend(fig, "line" if any_ref else None,
                              reference_label="experiment (paper), 33 kPa, mean ± sd")
        fig.suptitle("Fig. 2 (reproduction): leader cells against the border forces on 33 kPa")
        return style.save_figure(fig, out_png, out_pdf)


def _match_sweeps(summaries: list, stats: list) -> dict:
    """{sweep: (summary, stats)} from parallel lists, by the summaries' experiment column."""
    if len(summaries) != len(SWEEPS) or len(stats) != len(SWEEPS):
        raise ValueError(f"fig2.make: expected {len(SWEEPS)} summaries and {len(SWEEPS)} stats "
                         f"tables (fmax_sweep, fcable_sweep), got {len(summaries)} and {len(stats)}")
    pairs = [(style.read_table(a), style.read_table(b)) for a, b in zip(summaries, stats)]
    names = [set(p[0]["experiment"].dropna().astype(str)) if "experiment" in p[0] else set()
             for p in pairs]
    sweeps = [s for _, s, _, _ in SWEEPS]
    if all(len(n) == 1 for n in names) and {next(iter(n)) for n in names} == set(sweeps):
        return {next(iter(n)): p for n, p in zip(names, pairs)}
    return dict(zip(sweeps, pairs))
