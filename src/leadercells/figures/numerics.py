"""Figures of the numerics study (docs/numerics.md), drawn from its tables (results/numerics/).

* :func:`speed_accuracy`: (a) cost per simulated hour against the pathwise error of every
  scheme, dt and shortcut, the Pareto front and the default marked; (b) the pathwise error of the
  time step against dt per scheme, with the observed orders; (c) cost against the statistical
  error (measurements at analysis.measure_time over seeds), with the resolution of the ensemble.
* :func:`stability`: (a) the largest stable and smallest failing dt per scheme and substrate
  against the analytic bound 2/(alpha + 2 beta); (b) the largest speed before each failure;
  (c) its growth per step against the linear prediction.

Both take a mapping of input paths (the workflow's `snakemake.input`: settings, orders, table,
and for stability also stability and traces) or DataFrames, and write PNG and PDF atomically.
"""

from __future__ import annotations

import json
import math
from typing import NamedTuple

import numpy as np
import pandas as pd

from ..studies.numerics.plan import dt_label
from . import style

# one colour and one label per integrator (leadercells.core.integrators.SCHEME_NAMES; a test checks the keys)
SCHEME_COLORS = {"exponential": "#1f77b4", "euler_maruyama": "#d62728", "heun": "#2ca02c"}
SCHEME_LABELS = {"exponential": "exponential Euler", "euler_maruyama": "Euler-Maruyama",
                "heun": "Heun"}
SHORTCUT_COLOR = "#9467bd"
SUBSTRATE_MARKERS = {"9.4kPa": "o", "21kPa": "s", "33kPa": "^"}


def _read(inputs, key):
    v = inputs[key]
    if isinstance(v, (pd.DataFrame, list)):
        return v
    if str(v).endswith(".json"):
        with open(v) as fh:
            return json.load(fh)
    return pd.read_csv(v)


def _as_bool(s: pd.Series) -> pd.Series:
    """True/False from a CSV column; missing stays missing (pd.NA), so `eq(False)` is False."""
    def conv(v):
        if v is None or (isinstance(v, float) and math.isnan(v)):
            return pd.NA
        return str(v).strip().lower() in ("true", "1", "1.0")
    return s.map(conv).astype("boolean")


def _short(label: str) -> str:
    return (str(label).replace("border_interval", "border").replace("density_interval", "density")
            .replace("density_method=pairs", "pair density").replace("neighbour_skin", "skin")
            .replace("bending=false", "no bending"))


def _order_text(orders: pd.DataFrame, scheme: str) -> str:
    row = orders[(orders["scheme"] == scheme) & (orders["substrate"] == "all")]
    if not len(row):
        return ""
    r = row.iloc[0]
    return f"order {r['order']:.2f} (RMS), {r['order_median']:.2f} (median)"


def speed_accuracy(inputs, out_png, out_pdf=None, significance: float = 0.05) -> list[str]:
    """Write the speed-accuracy chart (PNG at 200 dpi, PDF). Returns the written paths.
    significance: of the ensemble's resolution band (config numerics.statistical.significance)."""
    settings = _read(inputs, "settings").copy()
    orders = _read(inputs, "orders")
    table = _read(inputs, "table") if "table" in inputs else None
    lab = _durations(table)
    for c in ("stable", "default", "pareto", "pareto_median", "stable_pathwise",
              "stable_statistical", "stat_consistent"):
        if c in settings:
            settings[c] = _as_bool(settings[c])
    with style.style():
        fig = style.new_figure((13.0, 10.5))
        (ax_a, ax_b), (ax_c, ax_d) = fig.subplots(2, 2)
        _panel_cost_error(ax_a, settings, "pathwise_error_um", "pareto", "RMS over cells", lab)
        _panel_cost_error(ax_b, settings, "pathwise_median_um", "pareto_median",
                          "median over cells", lab)
        handles, labels = ax_a.get_legend_handles_labels()
        ax_b.legend(handles, labels, loc="upper right", fontsize=6.5, frameon=False, ncol=1)
        _panel_error_dt(ax_c, settings, orders, lab)
        _panel_statistical(ax_d, settings, lab, significance)
        for ax, letter in zip((ax_a, ax_b, ax_c, ax_d), "abcd"):
            style.panel_label(ax, letter)
        fig.suptitle("Speed against accuracy: time step, integrator and step shortcuts")
        return style.save_figure(fig, out_png, out_pdf)


class Labels(NamedTuple):
    """How the labels name the durations: the pathwise window ('1 h') and the statistical runs
    ('16 h'), from the numerics table (``_durations``)."""
    window: str = "the window end"
    hours: str = "the measurement time"


def _durations(table) -> Labels:
    """The Labels ('1 h', '16 h') from the table's hours per part."""
    if table is None or "hours" not in table:
        return Labels()
    out = []
    for part, fallback in (("pathwise", Labels().window), ("statistical", Labels().hours)):
        h = table.loc[table["part"] == part, "hours"].dropna()
        out.append(f"{h.iloc[0]:g} h" if len(h) else fallback)
    return Labels(*out)


SHORTCUT_MARKERS = ["P", "X", "D", "v", "^", "<", ">", "h", "p", "8"]


def _shortcut_marker(label: str, labels: list[str]) -> str:
    return SHORTCUT_MARKERS[labels.index(label) % len(SHORTCUT_MARKERS)]


def _panel_cost_error(ax, s: pd.DataFrame, err: str, front_col: str, what: str, lab: Labels) -> None:
    pw = s[s["stable_pathwise"].fillna(False) & s["cost_s_per_h"].notna() & s[err].notna()
           & (s[err] > 0) & (s["kind"] != "full_scene")]
    for scheme, g in pw[pw["kind"] == "dt"].groupby("scheme", sort=False):
        g = g.sort_values("dt")
        col = SCHEME_COLORS.get(scheme)
        ax.plot(g["cost_s_per_h"], g[err], "-o", color=col, ms=4, lw=0.8, alpha=0.85,
                label=f"{SCHEME_LABELS.get(scheme, scheme)}, dt ladder")
        for k, (_, r) in enumerate(g.iterrows()):
            if scheme == "exponential" or k in (0, len(g) - 1):
                ax.annotate(r["dt_label"], (r["cost_s_per_h"], r[err]),
                            textcoords="offset points", xytext=(3, 3), fontsize=6.5, color=col)
    sc = pw[pw["kind"] == "shortcut"]
    labels = list(dict.fromkeys(s.loc[s["kind"] == "shortcut", "shortcut"]))
    for _, r in sc.iterrows():
        ax.plot(r["cost_s_per_h"], r[err], _shortcut_marker(r["shortcut"], labels),
                color=SHORTCUT_COLOR, ms=6, label=f"default but {_short(r['shortcut'])}")
    front = pw[pw[front_col].fillna(False)].sort_values("cost_s_per_h")
    if len(front):
        ax.step(front["cost_s_per_h"], front[err], where="post", color="0.3", lw=1.4, ls="--",
                zorder=0, label="Pareto front (circled)")
        ax.plot(front["cost_s_per_h"], front[err], "o", mfc="none", mec="0.2", ms=10, mew=1.0)
    d = pw[pw["default"].fillna(False)]
    if len(d):
        ax.plot(d["cost_s_per_h"], d[err], "*", color="gold", mec="black", ms=16, zorder=5,
                label="default: exponential, 1/60 h, shortcuts on")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("cost (s of time-loop wall time per simulated h, 1 core)")
    ax.set_ylabel(f"pathwise position error at {lab.window},\n{what} (µm)")
    ax.set_title(f"Cost against pathwise error ({what}) vs the full scene\n"
                 "(finest dt, no shortcut); mean over substrates, labels: dt (h)")
    full = s[s["kind"] == "full_scene"]
    if len(full) and np.isfinite(full["cost_s_per_h"]).any():
        ax.text(0.01, 0.01, f"the full scene itself costs "
                f"{float(full['cost_s_per_h'].iloc[0]):.3g} s/h",
                transform=ax.transAxes, ha="left", va="bottom", fontsize=6.5, color="0.3")


def _panel_error_dt(ax, s: pd.DataFrame, orders: pd.DataFrame, lab: Labels) -> None:
    lad = s[(s["kind"] == "dt") & s["pathwise_dt_error_um"].notna()
            & (s["pathwise_dt_error_um"] > 0)]
    for scheme, g in lad.groupby("scheme", sort=False):
        g = g.sort_values("dt")
        col = SCHEME_COLORS.get(scheme)
        name = SCHEME_LABELS.get(scheme, scheme)
        ax.plot(g["dt"], g["pathwise_dt_error_um"], "-o", color=col, ms=4, lw=1.0,
                label=f"{name}: {_order_text(orders, scheme)}")
        ax.plot(g["dt"], g["pathwise_dt_median_um"], "--", color=col, marker="o", mfc="white",
                ms=4, lw=0.8)
    failed = s[(s["kind"] == "dt") & s["stable_pathwise"].eq(False)]
    y0 = np.nanmin(lad["pathwise_dt_median_um"]) if len(lad) else 1e-3
    for scheme, g in failed.groupby("scheme", sort=False):
        ax.plot(g["dt"], np.full(len(g), y0 / 2), "x", color=SCHEME_COLORS.get(scheme), ms=6)
    if len(failed):
        ax.text(0.02, 0.02, "x: unstable on some substrate", transform=ax.transAxes,
                ha="left", fontsize=6.5, color="0.3")
    rng = orders[orders["substrate"] == "all"] if "substrate" in orders else orders.iloc[:0]
    if len(rng) and np.isfinite(rng["dt_min"]).any():
        ax.axvspan(rng["dt_min"].min(), rng["dt_max"].max(), color="0.92", zorder=0)
    ax.plot([], [], "k-o", ms=4, label="RMS over cells (solid)")
    ax.plot([], [], "k--o", mfc="white", ms=4, label="median over cells (dashed)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("time step dt (h)")
    ax.set_ylabel(f"pathwise position error at {lab.window} vs the finest dt (µm)")
    ax.set_title("Error of the time step alone: vs the finest dt with the same shortcuts\n"
                 "(same noise path; mean over substrates; orders fitted on the marked range)")
    ax.legend(loc="lower right", fontsize=6.5, frameon=False)


def _panel_statistical(ax, s: pd.DataFrame, lab: Labels, significance: float) -> None:
    if "stat_error_max" not in s:
        ax.text(0.5, 0.5, "no statistical runs", transform=ax.transAxes, ha="center")
        return
    is_ref = s.get("reference", pd.Series("", index=s.index)).eq("stat_reference")
    st = s[s["cost_16h_s_per_h"].notna() & s["stat_error_max"].notna() & ~is_ref]
    labels = list(dict.fromkeys(s.loc[s["kind"] == "shortcut", "shortcut"]))
    for _, r in st.iterrows():
        shortcut = r["kind"] == "shortcut"
        col = SHORTCUT_COLOR if shortcut else SCHEME_COLORS.get(r["scheme"])
        filled = bool(r.get("stat_consistent", False))
        if r["default"]:
            marker, ms = "*", 15
        elif shortcut:
            marker, ms = _shortcut_marker(r["shortcut"], labels), 7
        else:
            marker, ms = "o", 7
        ax.plot(r["cost_16h_s_per_h"], r["stat_error_max"], marker, color=col,
                mfc=("gold" if r["default"] else col) if filled else "white", ms=ms,
                mec="black" if r["default"] else col)
        text = (f"{SCHEME_LABELS.get(r['scheme'], r['scheme'])} {r['dt_label']}" if not shortcut
                else _short(r["shortcut"]))
        ax.annotate(text, (r["cost_16h_s_per_h"], r["stat_error_max"]),
                    textcoords="offset points", xytext=(5, 3), fontsize=6.5, color=col)
    res = float(np.nanmedian(st["stat_resolution"])) if len(st) else float("nan")
    n = int(np.nanmax(s["n_seeds"])) if "n_seeds" in s and s["n_seeds"].notna().any() else 0
    if np.isfinite(res):
        zc = _zcrit(s, significance)
        ax.axhline(res, color="0.4", lw=0.9, ls="--",
                   label=f"resolution (standard error of the ratio) ≈ {res:.2f}, n = {n} seeds")
        ax.axhline(zc * res, color="0.4", lw=0.9, ls=":",
                   label=f"consistency bound (Bonferroni): {zc:.2f} x resolution")
        ax.axhline(0.1, color="#d62728", lw=0.7, ls="-.",
                   label="a tenth of the spread: not resolvable with these seeds")
    ref = s[is_ref]
    if len(ref):
        r = ref.iloc[0]
        ax.text(0.99, 0.02, f"reference: {SCHEME_LABELS.get(r['scheme'], r['scheme'])} "
                f"{r['dt_label']} h, {r['cost_16h_s_per_h']:.3g} s/h",
                transform=ax.transAxes, ha="right", fontsize=6.5, color="0.3")
    unstable = s[s["stable_statistical"].eq(False)] if "stable_statistical" in s else s.iloc[:0]
    if len(unstable):
        names = ", ".join(f"{SCHEME_LABELS.get(r['scheme'], r['scheme'])} {r['dt_label']}"
                          for _, r in unstable.iterrows())
        ax.text(0.99, 0.06, f"failed within {lab.hours}: {names}", transform=ax.transAxes,
                ha="right", va="bottom", fontsize=6.5, color="0.3")
    ax.plot([], [], "o", color="0.5", label="filled: every measurement consistent")
    ax.plot([], [], "o", color="0.5", mfc="white", label="open: some measurement differs")
    ax.set_xscale("log")
    ax.set_yscale("log")
    # an error over a reference without spread (sd_ref = 0, e.g. no detached cell in any seed) is
    # infinite: it is not drawn (log axis) and does not set the axis
    finite = st["stat_error_max"].to_numpy(float)
    finite = finite[np.isfinite(finite)]
    top = float(finite.max()) if finite.size else 1.0
    ax.set_ylim(0.05, max(top, 3.0) * 2.0)
    ax.set_xlabel(f"cost of a {lab.hours} run (s of time-loop wall time per simulated h, 1 core)")
    ax.set_ylabel("largest |mean - mean_ref| / sd_ref over the measurements")
    ax.set_title(f"Cost against statistical error of the measurements at {lab.hours}\n"
                 "(seeds against the reference ensemble; independent random streams)")
    ax.legend(loc="lower left", fontsize=6.5, frameon=False, bbox_to_anchor=(0, 0.1))


def _zcrit(s: pd.DataFrame, significance: float) -> float:
    """The two-sided normal quantile at ``significance``, Bonferroni over the measurements."""
    from scipy.stats import norm

    m = len([c for c in s.columns if c.startswith("stat_error_") and c != "stat_error_max"])
    return float(norm.ppf(1 - significance / (2 * max(1, m))))


def stability(inputs, out_png, out_pdf=None) -> list[str]:
    """Write the stability figure (PNG at 200 dpi, PDF). Returns the written paths."""
    stab = _read(inputs, "stability")
    traces = _read(inputs, "traces")
    table = _read(inputs, "table")
    lab = _durations(table)
    with style.style():
        fig = style.new_figure((15.0, 5.2))
        ax_a, ax_b, ax_c = fig.subplots(1, 3)
        _panel_limits(ax_a, stab, lab)
        _panel_traces(ax_b, stab, traces)
        _panel_growth(ax_c, table)
        for ax, letter in zip((ax_a, ax_b, ax_c), "abc"):
            style.panel_label(ax, letter)
        fig.suptitle("Stability: where each scheme fails and how the failure looks")
        return style.save_figure(fig, out_png, out_pdf)


def _panel_limits(ax, stab: pd.DataFrame, lab: Labels) -> None:
    pw = stab[stab["part"] == "pathwise"]
    subs = [s for s in style.SUBSTRATE_ORDER if s in set(pw["substrate"])] + sorted(
        set(pw["substrate"]) - set(style.SUBSTRATE_ORDER))
    schemes = list(dict.fromkeys(pw["scheme"]))
    width = 0.8 / max(1, len(schemes))
    for j, scheme in enumerate(schemes):
        col = SCHEME_COLORS.get(scheme)
        for i, sub in enumerate(subs):
            r = pw[(pw["scheme"] == scheme) & (pw["substrate"] == sub)]
            if not len(r):
                continue
            r = r.iloc[0]
            x = i - 0.4 + width * (j + 0.5)
            if np.isfinite(r["bound_dt"]):
                ax.hlines(r["bound_dt"], x - width / 2, x + width / 2, color="black", lw=2)
            if np.isfinite(r.get("graph_bound_dt", np.nan)):
                ax.hlines(r["graph_bound_dt"], x - width / 2, x + width / 2, color="black",
                          lw=1.2, ls="--")
            ax.plot(x, r["largest_stable_dt"], "o", color=col, ms=7,
                    label=SCHEME_LABELS.get(scheme, scheme) if i == 0 else None)
            if np.isfinite(r["smallest_failing_dt"]):
                ax.plot(x, r["smallest_failing_dt"], "x", color=col, ms=8, mew=2)
    st = stab[stab["part"] == "statistical"]
    for _, r in st.iterrows():
        if r["substrate"] not in subs or r["scheme"] not in schemes:
            continue
        i, j = subs.index(r["substrate"]), schemes.index(r["scheme"])
        x = i - 0.4 + width * (j + 0.5) + width * 0.3
        ax.plot(x, r["largest_stable_dt"], "D", color=SCHEME_COLORS.get(r["scheme"]), ms=4,
                mfc="white")
        if np.isfinite(r["smallest_failing_dt"]):
            ax.plot(x, r["smallest_failing_dt"], "+", color=SCHEME_COLORS.get(r["scheme"]), ms=7)
    ax.plot([], [], "ko", ms=6, label=f"largest stable dt over {lab.window}")
    ax.plot([], [], "kx", ms=7, mew=2, label=f"smallest failing dt over {lab.window}")
    ax.plot([], [], "kD", ms=4, mfc="white", label=f"{lab.hours} runs: stable / + failing")
    ax.plot([], [], "k-", lw=2, label="bound 2/(alpha + 2 beta)")
    ax.plot([], [], "k--", lw=1.2, label="bound of the neighbour graph at the seeding")
    ax.set_xticks(range(len(subs)), [style.level_tick(s, "substrate") for s in subs])
    ax.set_yscale("log")
    ax.set_ylabel("time step dt (h)")
    ax.set_xlabel("substrate")
    ax.set_title("Largest stable dt on the ladder vs the linear bound\n"
                 "(exponential Euler has no linear bound)")
    ax.legend(loc="upper left", fontsize=6.5, frameon=False, ncol=2)
    ax.set_ylim(top=ax.get_ylim()[1] * 4)


def _panel_traces(ax, stab: pd.DataFrame, traces: list) -> None:
    """The failure at the smallest failing dt of each scheme x substrate (pathwise window)."""
    shown, longest = 0, 10
    for _, r in stab[stab["part"] == "pathwise"].iterrows():
        if not np.isfinite(r.get("smallest_failing_dt", np.nan)):
            continue
        tr = [t for t in traces if t["part"] == "pathwise" and t["scheme"] == r["scheme"]
              and t["substrate"] == r["substrate"]
              and math.isclose(t["dt"], r["smallest_failing_dt"])]
        if not tr:
            continue
        a = np.asarray(tr[0]["trace"], float).reshape(-1, 2)
        a = a[np.isfinite(a[:, 1]) & (a[:, 1] > 0)]
        if not len(a):
            continue
        steps = np.arange(len(a)) - (len(a) - 1)
        longest = max(longest, len(a))
        ax.plot(steps, a[:, 1], "-", marker=SUBSTRATE_MARKERS.get(r["substrate"], "o"), ms=3,
                color=SCHEME_COLORS.get(r["scheme"]), lw=1.0,
                label=f"{SCHEME_LABELS.get(r['scheme'], r['scheme'])}, {r['substrate']}, "
                      f"dt {dt_label(r['smallest_failing_dt'])} h: fails at {r['fail_t_h']:.2f} h")
        shown += 1
    ax.set_yscale("log")
    ax.set_xlabel("steps before the failure (0 = the step the guard stopped)")
    ax.set_ylabel("largest cell speed |v| (µm/h)")
    ax.set_title("How a failure looks: the largest speed, smallest failing dt\n"
                 "(markers: substrate)")
    if shown:
        ax.legend(loc="upper left", fontsize=6, frameon=False)
    ax.set_xlim(left=-(longest + 1), right=1)


def _panel_growth(ax, table: pd.DataFrame) -> None:
    t = table.copy()
    t["stable"] = _as_bool(t["stable"]).fillna(True)
    pred = "graph_growth" if "graph_growth" in t else "predicted_growth"
    if pred == "graph_growth":   # statistical rows lack it: take the pathwise value of the setting
        fill = t[t["part"] == "pathwise"].groupby(["scheme", "substrate", "dt"])[pred].first()
        idx = pd.MultiIndex.from_frame(t[["scheme", "substrate", "dt"]])
        t[pred] = t[pred].fillna(pd.Series(fill.reindex(idx).to_numpy(), index=t.index))
    f = t[~t["stable"] & t["growth_factor"].notna() & t[pred].notna()]
    for (scheme, sub), g in f.groupby(["scheme", "substrate"], sort=False):
        ax.plot(g[pred], g["growth_factor"], SUBSTRATE_MARKERS.get(sub, "o"),
                color=SCHEME_COLORS.get(scheme), ms=6, mfc="white" if sub != "33kPa" else None,
                label=f"{SCHEME_LABELS.get(scheme, scheme)}, {sub}")
    if len(f):
        lo = min(f[pred].min(), f["growth_factor"].min()) / 1.3
        hi = max(f[pred].max(), f["growth_factor"].max()) * 1.3
        ax.plot([lo, hi], [lo, hi], "k:", lw=0.8, label="observed = predicted")
        ax.axhline(1.0, color="0.6", lw=0.6)
    ex = t[~t["stable"] & (t["scheme"] == "exponential")]
    if len(ex):
        lines = ["exponential Euler failures (a step moved a cell over half a",
                 "spacing; no linear growth), at time (h), growth per step:"]
        for (part, sub, dt), g in ex.groupby(["part", "substrate", "dt"], sort=False):
            n = int((t["part"].eq(part) & t["substrate"].eq(sub) & np.isclose(t["dt"], dt)
                     & (t["scheme"] == "exponential")).sum())
            tt, gf = g["fail_t_h"], g["growth_factor"]
            lines.append(f"{part} {sub} {dt_label(dt)} h: {len(g)}/{n} runs, "
                         f"t {tt.min():.2f}-{tt.max():.2f}, x{gf.min():.2f}-{gf.max():.2f}")
        ax.text(0.99, 0.02, "\n".join(lines), transform=ax.transAxes, ha="right", va="bottom",
                fontsize=6, color="0.3")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("predicted growth per step: largest |R(dt λ)| over the eigenvalues λ\n"
                  "of friction + alignment at the seeding (R(z) = 1 + z; 1 + z + z²/2)")
    from matplotlib.ticker import NullFormatter
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_ylabel("observed growth per step of the largest speed\n(geometric mean, last 5 steps)")
    ax.set_title("Growth of the failures of the explicit schemes\nagainst the linear prediction")
    ax.legend(loc="upper left", fontsize=6, frameon=False)


def timestep_figure(verdicts, plan, out_png, out_pdf=None) -> list[str]:
    """The time-step check: per candidate and substrate, each observable's difference from the
    1-minute reference in pooled run-to-run sds, with the smallest difference its test could
    detect at the corrected level (bars) and the effect the check must see (grey lines).
    `verdicts` from `numerics.timestep.timestep_verdicts` (a DataFrame or CSV path)."""
    v = style.read_table(verdicts)
    cands = list(dict.fromkeys(v["setting"]))
    subs = list(dict.fromkeys(v["substrate"]))
    obs = list(dict.fromkeys(v["observable"]))
    colors = dict(zip(subs, ("#1b9e77", "#d95f02", "#7570b3", "#e7298a")))
    with style.style():
        fig = style.new_figure((4.2 * len(cands), 0.32 * len(obs) + 1.6))
        axes = np.atleast_1d(fig.subplots(1, len(cands), sharey=True))
        y = np.arange(len(obs))
        for ax, cand in zip(axes, cands):
            part = v[v["setting"] == cand]
            for k, sub in enumerate(subs):
                rows = part[part["substrate"] == sub].set_index("observable").reindex(obs)
                yy = y + (k - (len(subs) - 1) / 2) * 0.22
                ax.errorbar(rows["diff_sd"], yy, xerr=rows["detectable_sd"], fmt="o", ms=3.5,
                            lw=0.9, capsize=2, color=colors.get(sub), label=sub)
                bad = rows["rejects"].astype(bool).to_numpy()
                ax.plot(rows["diff_sd"][bad], yy[bad], "x", color="k", ms=7)
            for x in (-plan.effect_sd, plan.effect_sd):
                ax.axvline(x, color="0.6", lw=0.8, ls="--")
            ax.axvline(0, color="0.3", lw=0.6)
            r = part.iloc[0]
            ax.set_title(f"{cand} ({r['verdict']}, cost x{r['cost_ratio']:.2f})", fontsize=9)
            ax.set_xlabel("difference from the 1-min reference (pooled sd)")
        axes[0].set_yticks(y)
        axes[0].set_yticklabels(obs)
        axes[0].invert_yaxis()
        n = int(v["n"].max())
        handles, labels = axes[0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="outside lower center", ncol=len(subs), fontsize=8,
                   frameon=False, title=f"substrate; n = {n} runs per arm and substrate",
                   title_fontsize=8)
        fig.suptitle(f"Time-step check at 16 h: bars = smallest difference detectable at 80 % "
                     f"power, alpha {plan.alpha:g} / {len(obs) * len(subs)}; x = rejected")
        return style.save_figure(fig, out_png, out_pdf)
