"""The ledger of looks at the held-out seeds (docs/heldout_ledger.csv).

A look is each writing of a verdict table on verdict seeds (`seed_ranges.verdict`): the robustness
studies (rule robustness_claims: robustness, robustness_<overlay>), the leader study on their runs
(leaders_robustness), any other that judges on held-out seeds. Each appends one row (``record``):

    date, commit, tree, parameter_set, study, seeds, n_seeds, kind, verdicts, source, note

date (UTC), the checkout's commit and whether its tracked files were clean when the row was
written (tree: clean | dirty), a fingerprint of the parameter set judged (``parameter_set``: the
model and substrate blocks and the overlay), the study, its seed range ('first-last'), the look's
kind (`look`, or `final`: the one look a fresh range gives, below), the verdict counts
(``verdict_counts``), and source (`run`: written by the run; `backfilled`: a look made before the
ledger existed, entered from the history with what is known of it).

A final look (config `robustness.final: true`) is refused (``check_final``, ConfigError, before any
job) when the ledger holds any row whose seeds overlap the study's: a range gives one final verdict
once, and only if no look, final or not, has seen it. After it, any look at those seeds, final or
not, is refused (``check_closed``): the range is spent.

Where: the environment variable ``LEADERCELLS_HELDOUT_LEDGER`` (the tests point it at a temporary
file, so no test writes the repository's), else `docs/heldout_ledger.csv` under the working
directory (the checkout the workflow runs in). Written atomically (read, append, replace).
"""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
from collections.abc import Mapping, Sequence
from datetime import UTC, datetime
from pathlib import Path

import pandas as pd

from ..config.params import ConfigError
from ..core.io import write_csv
from .fingerprint import fingerprint, section

__all__ = ["COLUMNS", "ENV", "check_closed", "check_final", "checkout_state", "ledger_path", "parameter_set",
           "read_ledger", "record", "seed_span", "verdict_counts"]

ENV = "LEADERCELLS_HELDOUT_LEDGER"
DEFAULT = Path("docs") / "heldout_ledger.csv"
COLUMNS = ["date", "commit", "tree", "parameter_set", "study", "seeds", "n_seeds", "kind",
           "verdicts", "source", "note"]


def ledger_path() -> Path:
    """The ledger file: $LEADERCELLS_HELDOUT_LEDGER, else docs/heldout_ledger.csv here."""
    return Path(os.environ.get(ENV) or DEFAULT)


def read_ledger(path: str | Path | None = None) -> pd.DataFrame:
    """The ledger's rows (an empty table with `COLUMNS` where there is no file)."""
    path = ledger_path() if path is None else Path(path)
    if not path.is_file():
        return pd.DataFrame(columns=COLUMNS)
    return pd.read_csv(path, dtype=str, keep_default_na=False)


#: model keys that change only what a run file keeps, never a number of the run: a set judged
#: keeps its name (and its rows in the ledger) when they change
FILE_ONLY_KEYS = ("checkpoint_interval",)


def parameter_set(config: Mapping, overlay: Mapping | None = None) -> str:
    """12 hex digits naming the parameter set judged: the model block (less `FILE_ONLY_KEYS`),
    the substrates block and the overlay's values (a robustness overlay: `robustness.overlays`)."""
    model = {k: v for k, v in dict(section(config, "model")).items() if k not in FILE_ONLY_KEYS}
    fp = fingerprint(model=model, substrates=section(config, "substrates"),
                     overlay=dict(overlay or {}))
    return hashlib.sha256(json.dumps(fp, sort_keys=True).encode()).hexdigest()[:12]


def seed_span(seeds: Sequence[int]) -> str:
    """'first-last' of a look's seeds."""
    seeds = sorted(int(s) for s in seeds)
    return f"{seeds[0]}-{seeds[-1]}"


def _span(text: str) -> tuple[int, int] | None:
    try:
        a, b = str(text).split("-")
        return int(a), int(b)
    except ValueError:
        return None


def checkout_state(path: str | Path = ".") -> tuple[str, str]:
    """(commit, tree) of the git checkout at `path`: the short hash and 'clean' or 'dirty' (a
    tracked file other than the ledger itself, docs/heldout_ledger.csv, differs from the commit:
    the rows a look writes one after another must not make its later rows dirty);
    ('unknown', 'unknown') outside a checkout."""
    def git(*args):
        return subprocess.run(["git", "-C", str(path), *args], capture_output=True, text=True,
                              timeout=30)
    try:
        head = git("rev-parse", "--short", "HEAD")
        if head.returncode != 0:
            return "unknown", "unknown"
        dirty = git("status", "--porcelain", "--untracked-files=no", "--", ":(top)",
                    f":(top,exclude){DEFAULT.as_posix()}")
    except (OSError, subprocess.SubprocessError):
        return "unknown", "unknown"
    return head.stdout.strip(), "dirty" if dirty.stdout.strip() else "clean"


#: a verdict table's words -> the ledger's
SHORT = {"reproduced": "yes", "partly": "partly", "not reproduced": "no", "not testable": "n/t"}


def verdict_counts(table: pd.DataFrame, column: str = "verdict") -> str:
    """'yes 6, partly 3, no 2' (as worded; a robustness table's reproduced / partly / not
    reproduced / not testable) and the strict reading where the table has it."""
    def counts(col):
        c = table[col].astype(str).map(lambda v: SHORT.get(v, v)).value_counts()
        keys = ["yes", "partly", "no", "n/t"] + sorted(k for k in c.index if k not in SHORT.values())
        return ", ".join(f"{k} {int(c[k])}" for k in keys if k in c)
    out = counts(column)
    strict = f"{column}_strict"
    if strict in table:
        out += f"; strict {counts(strict)}"
    return out


def check_final(study: str, seeds: Sequence[int], path: str | Path | None = None) -> None:
    """ConfigError where the ledger holds a look whose seeds overlap `seeds`: a final look needs a
    range no look has seen, and a range gives its final verdict once."""
    lo, hi = min(seeds), max(seeds)
    rows = read_ledger(path)
    for _, row in rows.iterrows():
        span = _span(row["seeds"])
        if span and span[0] <= hi and lo <= span[1]:
            what = "its final look" if row["kind"] == "final" else "a look"
            raise ConfigError(
                f"robustness.final: seeds {lo}-{hi} had {what} already ({row['study']}, seeds "
                f"{row['seeds']}, {row['date']}, commit {row['commit']}; ledger "
                f"{ledger_path() if path is None else path}): a final look needs a range no look "
                "has seen, once; choose robustness.first_seed outside every range in the ledger")


def check_closed(study: str, seeds: Sequence[int], path: str | Path | None = None) -> None:
    """ConfigError where the ledger holds a final look whose seeds overlap `seeds`: a range that
    gave its final verdict is not looked at again."""
    lo, hi = min(seeds), max(seeds)
    for _, row in read_ledger(path).iterrows():
        span = _span(row["seeds"])
        if row["kind"] == "final" and span and span[0] <= hi and lo <= span[1]:
            raise ConfigError(
                f"robustness.first_seed: seeds {lo}-{hi} overlap {row['seeds']}, which gave its final "
                f"look ({row['study']}, {row['date']}, commit {row['commit']}; ledger "
                f"{ledger_path() if path is None else path}): a spent range is not looked at again; "
                "choose seeds outside it")


def record(study: str, seeds: Sequence[int], verdicts: str, parameter_set: str,
           kind: str = "look", note: str = "", checkout: str | Path = ".",
           path: str | Path | None = None, date: str | None = None) -> dict:
    """Append one look to the ledger (atomically) and return its row."""
    path = ledger_path() if path is None else Path(path)
    commit, tree = checkout_state(checkout)
    row = {"date": date or datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC"),
           "commit": commit, "tree": tree, "parameter_set": parameter_set, "study": study,
           "seeds": seed_span(seeds), "n_seeds": str(len(list(seeds))), "kind": kind,
           "verdicts": verdicts, "source": "run", "note": note}
    table = pd.concat([read_ledger(path), pd.DataFrame([row])], ignore_index=True)[COLUMNS]
    path.parent.mkdir(parents=True, exist_ok=True)
    write_csv(table, path)
    return row
