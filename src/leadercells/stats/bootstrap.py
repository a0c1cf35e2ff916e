"""The run bootstrap (``leadercells.stats``): whole runs resampled with replacement
(``run_weights``) on the bootstrap's own random stream (``bootstrap_rng``), and the pooled mean
(``bootstrap_mean``) or event-minus-control difference (``bootstrap_difference``) with its
percentile interval."""

from __future__ import annotations

import numpy as np

from ..model import streams

#: spawn-key tag of the bootstrap's stream (``leadercells.model.streams`` holds every tag)
STREAM_BOOTSTRAP = streams.BOOTSTRAP


def bootstrap_rng(seed: int, label: str) -> np.random.Generator:
    """The bootstrap's generator for one set of runs (``label``, e.g. the substrate):
    ``SeedSequence(seed, spawn_key=(2, crc32 of label))``, a stream no control draw shares."""
    return streams.tagged_rng(seed, STREAM_BOOTSTRAP, streams.name_number(label))


def run_weights(n_runs: int, n_boot: int, rng) -> np.ndarray:
    """(n_boot, n_runs) multiplicities of ``n_runs`` runs drawn with replacement, ``n_boot`` times."""
    if n_runs == 0:
        return np.zeros((n_boot, 0))
    return rng.multinomial(n_runs, np.full(n_runs, 1.0 / n_runs), size=n_boot).astype(np.float64)


def bootstrap_difference(event_sum, event_n, control_sum, control_n, weights) -> dict:
    """Event mean, control mean, their difference and its 95 % bootstrap interval over runs.

    ``event_sum``, ``event_n``, ``control_sum``, ``control_n`` (R,): per run, the sum and number of
    the finite sample values; ``weights`` (B, R): run multiplicities of B resamples of the runs
    (``run_weights``). Means pool the samples of the (resampled) runs. The interval is the 2.5 and
    97.5 percentiles of the resampled differences (resamples with an empty group left out); NaN
    when a group has no sample."""
    es, en, cs, cn = (np.asarray(a, float) for a in (event_sum, event_n, control_sum, control_n))
    with np.errstate(invalid="ignore", divide="ignore"):
        e_mean = es.sum() / en.sum() if en.sum() else np.nan
        c_mean = cs.sum() / cn.sum() if cn.sum() else np.nan
        diff = (weights @ es) / (weights @ en) - (weights @ cs) / (weights @ cn)
    diff = diff[np.isfinite(diff)]
    lo, hi = np.percentile(diff, [2.5, 97.5]) if diff.size else (np.nan, np.nan)
    return {"event_mean": float(e_mean), "control_mean": float(c_mean),
            "difference": float(e_mean - c_mean), "ci_low": float(lo), "ci_high": float(hi)}


def bootstrap_mean(total, n, weights) -> dict:
    """One group's pooled mean and its 95 % bootstrap interval over runs: ``total``, ``n`` (R,) per
    run sums and counts, ``weights`` (B, R) as in ``bootstrap_difference``."""
    t, c = np.asarray(total, float), np.asarray(n, float)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = t.sum() / c.sum() if c.sum() else np.nan
        boot = (weights @ t) / (weights @ c)
    boot = boot[np.isfinite(boot)]
    lo, hi = np.percentile(boot, [2.5, 97.5]) if boot.size else (np.nan, np.nan)
    return {"mean": float(mean), "ci_low": float(lo), "ci_high": float(hi)}
