"""The tables the claims read (``ClaimInputs``) and the one builder of them, used by the claims
table (workflow/scripts/claims.py) and the robustness study (workflow/scripts/robustness.py).

The significance level of the claims is config ``analysis.alpha`` (``claims_alpha``; default
``ALPHA``), the event claims' run bootstrap config ``analysis.events`` ``bootstrap`` and ``seed``
(``claims_bootstrap``).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import pandas as pd

__all__ = ["ALPHA", "ClaimInputs", "claim_inputs", "claims_alpha", "claims_bootstrap"]

#: the claims' significance level where the config gives none (config analysis.alpha)
ALPHA = 0.05
#: the tables a ClaimInputs holds
TABLES = ("substrates", "fmax", "fcable", "table1", "onsets", "per_run", "regions")


@dataclass
class ClaimInputs:
    """The tables the claims read (None where the experiment or file is absent).

    substrates, fmax, fcable: summary.csv of the substrates, fmax_sweep and fcable_sweep
    experiments; table1: results/figures/table1.csv; onsets: results/events/leader_onsets.csv;
    per_run: results/events/per_run.csv; regions: results/events/order_regions.csv.
    blocks: experiment role ("substrates", "fmax", "fcable") -> the stats block ("seed" under
    common random numbers, else None), as stats.csv uses it. missing: role -> why it is absent
    (shown on the claims that need it). alpha: significance level; n_boot, boot_seed: the run
    bootstrap of the event claims (config analysis.events bootstrap and seed).
    """
    substrates: pd.DataFrame | None = None
    fmax: pd.DataFrame | None = None
    fcable: pd.DataFrame | None = None
    table1: pd.DataFrame | None = None
    onsets: pd.DataFrame | None = None
    per_run: pd.DataFrame | None = None
    regions: pd.DataFrame | None = None
    blocks: Mapping[str, str | None] = field(default_factory=dict)
    missing: Mapping[str, str] = field(default_factory=dict)
    alpha: float = ALPHA
    n_boot: int = 1000
    boot_seed: int = 0


def claims_alpha(config: Mapping) -> float:
    """The claims' significance level: config analysis.alpha, else ``ALPHA``."""
    return float((config.get("analysis") or {}).get("alpha", ALPHA))


def claims_bootstrap(config: Mapping) -> dict:
    """{bootstrap, seed} of config analysis.events (None where absent): the event claims' run
    bootstrap."""
    events = (config.get("analysis") or {}).get("events") or {}
    return {k: events.get(k) for k in ("bootstrap", "seed")}


def claim_inputs(tables: Mapping[str, pd.DataFrame], alpha: float,
                 blocks: Mapping[str, str | None] | None = None,
                 missing: Mapping[str, str] | None = None,
                 bootstrap: Mapping | None = None) -> ClaimInputs:
    """The ClaimInputs of ``tables`` (name -> table, names of ``TABLES``); alpha from
    ``claims_alpha``, bootstrap from ``claims_bootstrap`` (1000 resamples and seed 0 where None)."""
    unknown = [k for k in tables if k not in TABLES]
    if unknown:
        raise ValueError(f"claim_inputs: unknown tables {', '.join(unknown)} (expected some of "
                         f"{', '.join(TABLES)})")
    boot = bootstrap or {}
    return ClaimInputs(**tables, blocks=dict(blocks or {}), missing=dict(missing or {}),
                       alpha=float(alpha), n_boot=int(boot.get("bootstrap") or 1000),
                       boot_seed=int(boot.get("seed") or 0))
