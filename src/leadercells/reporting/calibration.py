"""The calibration's tables for docs/calibration.md and the README, each from a result table of
`snakemake --cores 2 calibrate` (results/calibration/: trials.csv, race.csv, race_means.csv,
curse.csv), of the final held-out look (results/reproduction/robustness_calibrated.csv and that
study's summaries) or of the held-out ledger (docs/heldout_ledger.csv)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from .formats import SHORT_VERDICT, format_share, format_value
from .tables import HELDOUT_MEANS, SUBSTRATES, heldout_margins

__all__ = ["curse_markdown", "heldout_final_markdown", "ledger_markdown", "race_markdown",
           "search_markdown", "winner_markdown"]

_SUB_ORDER = ("9.4kPa", "21kPa", "33kPa")


def _parts(table: pd.DataFrame) -> list[str]:
    return [c[len("margin_"):] for c in table if c.startswith("margin_")]


def search_markdown(trials: pd.DataFrame) -> str:
    """Per stage of results/calibration/trials.csv: trials, feasible, most parts held by a
    feasible trial (and how many feasible trials hold that many), runs and runs simulated."""
    done = trials[trials["state"] == "COMPLETE"]
    n_m = len(_parts(done))
    lines = ["| stage | trials | feasible | most held (feasible) | trials holding it | runs | "
             "simulated |", "|---|---|---|---|---|---|---|"]
    for stage, part in done.groupby("stage", sort=False):
        feas = part[part["feasible"].astype(bool)]
        top = int(feas["held"].max()) if len(feas) else 0
        lines.append(f"| {str(stage).split('.')[-1]} | {len(part)} | {len(feas)} | {top} of {n_m} | "
                     f"{int((feas['held'] == top).sum())} | {int(part['n_runs'].sum())} | "
                     f"{int(part['n_simulated'].sum())} |")
    feas = done[done["feasible"].astype(bool)]
    lines.append(f"| all | {len(done)} | {len(feas)} | {int(feas['held'].max()) if len(feas) else 0} "
                 f"of {n_m} | {int((feas['held'] == feas['held'].max()).sum()) if len(feas) else 0} | "
                 f"{int(done['n_runs'].sum())} | {int(done['n_simulated'].sum())} |")
    return "\n".join(lines)


def _role(r) -> str:
    if bool(r.get("table2", False)):
        return "Table 2"
    return "start" if bool(r.get("reference", False)) else "candidate"


def race_markdown(races: pd.DataFrame) -> str:
    """Every race row of results/calibration/race.csv: level, seeds, trial, role, parts held by
    their bounds, feasible, and each weighed part's one-sided bound (pooled sd)."""
    parts = _parts(races)
    lines = ["| level | seeds | trial | role | held | feasible | " + " | ".join(parts) + " |",
             "|---|---|---|---|---|---|" + "---|" * len(parts)]
    for _, r in races.iterrows():
        lines.append(f"| {int(r['level'])} | {r['seeds']} | {int(r['trial'])} | {_role(r)} | "
                     f"{int(r['held'])} of {len(parts)} | {'yes' if bool(r['feasible']) else 'no'} | "
                     + " | ".join(f"{r[f'margin_{p}']:+.2f}" for p in parts) + " |")
    lines += ["", "Bounds: one-sided 95 % lower bounds of each part's margin in pooled sd (held "
              "where > 0); feasible: every sanity check holds on every substrate (the seed means "
              "at the last level; before it as calibration.loss.sanity reads them)."]
    return "\n".join(lines)


def winner_markdown(trials: pd.DataFrame, races: pd.DataFrame, means: pd.DataFrame) -> str:
    """The chosen trial (trials.csv `best`) at the race's last level that ran it: each weighed
    part's estimate and bound and how it holds (by its bound, by its means only, not), and its
    16 h means per substrate on those seeds; the references beside it."""
    best = int(trials.loc[trials["best"].astype(bool), "trial"].iloc[0])
    last = races[races["level"] == races[races["trial"] == best]["level"].max()]
    parts = _parts(races)
    lines = ["| trial | role | " + " | ".join(parts) + " |", "|---|---|" + "---|" * len(parts)]
    for _, r in last.iterrows():
        cells = []
        for p in parts:
            b, e = r[f"margin_{p}"], r[f"estimate_{p}"]
            how = "held" if b > 0 else "means only" if e > 0 else "not held"
            cells.append(f"{e:+.2f} ({b:+.2f}, {how})")
        mark = " (chosen)" if int(r["trial"]) == best else ""
        lines.append(f"| {int(r['trial'])}{mark} | {_role(r)} | " + " | ".join(cells) + " |")
    m = means[means["level"] == int(last["level"].iloc[0])]
    cols = [c for c in HELDOUT_MEANS if c[0] in m]
    subs = [s for s in _SUB_ORDER if s in set(m["substrate"])]
    lines += ["", "| trial | " + " | ".join(c[1] for c in cols) + " |", "|---|" + "---|" * len(cols)]
    for trial, part in m.groupby("trial", sort=False):
        part = part.set_index("substrate")
        cells = [" / ".join(format_value(part.loc[s, c], f) for s in subs) for c, _, f in cols]
        lines.append(f"| {int(trial)} | " + " | ".join(cells) + " |")
    r0 = last.iloc[0]
    lines += ["", f"Seeds {r0['seeds']} ({int(r0['n_seeds'])} per condition, the race's last level); "
              "parts: estimate in pooled sd (one-sided 95 % bound; held by the bound, by the means "
              f"only, or not); means at 16 h per substrate ({' / '.join(s.replace('kPa', ' kPa') for s in subs)})."]
    return "\n".join(lines)


def curse_markdown(summary: pd.DataFrame, n_search: int, n_new: Sequence[int]) -> str:
    """results/calibration/curse.csv summarised (studies.calibration.curse.curse_summary): per
    race level and role, candidates, parts, the mean and median Hedges-corrected change (race on
    the level's new seeds less search) and its 95 % t interval over candidates."""
    lines = ["| level | role | candidates | parts | new seeds | mean change (sd) | 95 % interval | "
             "median |", "|---|---|---|---|---|---|---|---|"]
    for _, r in summary.iterrows():
        ci = f"[{r['low']:+.2f}, {r['high']:+.2f}]" if np.isfinite(r["low"]) else "-"
        lines.append(f"| {int(r['level'])} | {r['role']} | {int(r['candidates'])} | {int(r['parts'])} | "
                     f"{r['seeds_new']} | {r['mean']:+.2f} | {ci} | {r['median']:+.2f} |")
    lines += ["", f"Change: Hedges' g on the level's new seeds ({', '.join(str(n) for n in n_new)} per "
              f"condition) less g on the search's {n_search}; selected: ranked into the level by the "
              "search (level 0) or the level before; references (Table 2, the start) unselected."]
    return "\n".join(lines)


def heldout_final_markdown(rob: pd.DataFrame, tables: Mapping[str, pd.DataFrame],
                           parts: Sequence[str], tolerance: float = 1.0,
                           alpha: float = 0.05) -> str:
    """One set's held-out look (a robustness study's table and summaries): each claim's verdicts
    with the share of six-seed sets giving them, each claim part's estimate and bound, the 16 h
    means per substrate."""
    lines = ["| claim | as worded (six seeds give it) | strict |", "|---|---|---|"]
    for _, r in rob.iterrows():
        lines.append(f"| {r['claim']} | {SHORT_VERDICT.get(r['verdict'], r['verdict'])} "
                     f"({format_share(r['share'])}) | {SHORT_VERDICT.get(r['verdict_strict'], r['verdict_strict'])} "
                     f"({format_share(r['share_strict'])}) |")
    m = heldout_margins(tables, parts, tolerance, alpha)
    lines += ["", f"| claim part | kind | estimate (sd) | {100 * (1 - alpha):.0f} % bound |",
              "|---|---|---|---|"]
    for _, r in m.iterrows():
        lines.append(f"| {r['part']} | {r['kind']} | {r['estimate']:+.2f} | {r['bound']:+.2f} "
                     f"{'held' if r['held'] else 'not held'} |")
    subs = [s for s in SUBSTRATES if s in set(tables["substrates"]["substrate"])]
    cols = [c for c in HELDOUT_MEANS if c[0] in tables["substrates"]]
    means = tables["substrates"].assign(psi6=tables["substrates"].get("psi6", np.nan)) \
        .groupby("substrate").mean(numeric_only=True)
    lines += ["", "| " + " | ".join(c[1] for c in cols) + " |", "|" + "---|" * len(cols),
              "| " + " | ".join(" / ".join(format_value(means.loc[s, c], f) for s in subs)
                               for c, _, f in cols) + " |"]
    r0 = rob.iloc[0]
    lines += ["", f"Seeds {r0['seeds']} ({int(r0['n_seeds'])} per condition; commit {r0['commit']}); "
              f"bounds one-sided at {alpha:g}, the similar and flat parts as equivalence within "
              f"+-{tolerance:g} pooled sd; means at 16 h ({' / '.join(s.replace('kPa', ' kPa') for s in subs)})."]
    return "\n".join(lines)


def ledger_markdown(ledger: pd.DataFrame) -> str:
    """docs/heldout_ledger.csv in short: every look, numbered, and per parameter set and seed
    range how many looks it had."""
    lines = ["| # | date | study | seeds | parameter set | commit (tree) | kind | source | verdicts |",
             "|---|---|---|---|---|---|---|---|---|"]
    for i, r in enumerate(ledger.itertuples(index=False), 1):
        lines.append(f"| {i} | {r.date} | {r.study} | {r.seeds} | {r.parameter_set} | {r.commit} "
                     f"({r.tree}) | {r.kind} | {r.source} | {r.verdicts} |")
    counts = ledger.groupby(["parameter_set", "seeds"], sort=False).size()
    lines += ["", "Looks per parameter set and seed range: " + "; ".join(
        f"{ps} on {seeds}: {n}" for (ps, seeds), n in counts.items()) + "."]
    return "\n".join(lines)


def cost_markdown(trials: pd.DataFrame, jobs: Mapping[str, pd.DataFrame]) -> str:
    """The calibration's cost from its jobs' benchmark files (results/benchmarks/calibration/):
    wall time and CPU time per job, the search's runs and runs simulated (trials.csv)."""
    def mmss(s):
        return f"{int(s // 60)} min {int(round(s % 60)):02d} s"
    done = trials[trials["state"] == "COMPLETE"]
    lines = ["| job | wall | CPU (s) | mean load (%) |", "|---|---|---|---|"]
    total = 0.0
    for name, t in jobs.items():
        r = t.iloc[0]
        total += float(r["s"])
        lines.append(f"| {name} | {mmss(float(r['s']))} | {float(r['cpu_time']):.0f} | "
                     f"{float(r['mean_load']):.0f} |")
    lines.append(f"| all | {mmss(total)} | | |")
    lines += ["", f"{len(done)} trials, {int(done['n_runs'].sum())} runs of which "
              f"{int(done['n_simulated'].sum())} simulated (the run cache re-used the rest); "
              "wall times of this checkout's run on 2 cores (snakemake benchmark files)."]
    return "\n".join(lines)


def final_short_markdown(rob: pd.DataFrame, ledger: pd.DataFrame) -> str:
    """The README's held-out table: the shipped set's verdicts (as worded, strict) on its final
    look's seeds (results/reproduction/robustness_calibrated.csv), with the ledger's count of the
    looks its parameter set had (docs/heldout_ledger.csv)."""
    lines = ["| claim | as worded | strict |", "|---|---|---|"]
    lines += [f"| {r['claim']} | {r['verdict']} | {r['verdict_strict']} |" for _, r in rob.iterrows()]
    seeds = str(rob["seeds"].iloc[0])
    look = ledger[(ledger["seeds"] == seeds) & (ledger["study"] == "robustness_calibrated")]
    if len(look):
        row = look.iloc[-1]
        n_here = int((ledger["seeds"] == seeds).sum())
        n_set = int((ledger["parameter_set"] == row["parameter_set"]).sum())
        lines += ["", f"Seeds {seeds} ({int(rob['n_seeds'].iloc[0])} per condition): the {row['kind']} "
                  f"look (docs/heldout_ledger.csv row {int(look.index[-1]) + 1}, {row['date']}, commit "
                  f"{row['commit']}, {row['tree']} tree); looks at these seeds: {n_here}; looks at "
                  f"held-out seeds by this parameter set ({row['parameter_set']}): {n_set}."]
    else:
        lines += ["", f"Seeds {seeds}: no row of the held-out ledger names this look."]
    return "\n".join(lines)
