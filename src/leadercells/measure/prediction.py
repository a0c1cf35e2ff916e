"""How well a score tells positives from negatives, with intervals over whole runs: ROC AUC and
average precision of samples grouped in runs, and their percentile bootstrap over runs.

The samples of a run are not independent (a cell is a sample at every frame), so the unit of
resampling is the run: a resample draws R runs with replacement (``stats.run_weights``) and pools
their samples, each as many times as its run was drawn. The AUC of any such pool follows from
one (R, R) table of pair counts (``pair_counts``), so a thousand resamples cost nothing; the
average precision is recomputed per resample on one sort of the scores (``weighted_ap``).
"""

from __future__ import annotations

import numpy as np

from .stats import run_weights


def pair_counts(score, label, group, n_groups: int):
    """``(U (R, R), P (R,), N (R,))``: U[r, s] = the pairs (positive of group r, negative of group
    s) the score orders right (the positive higher; a tie counts 1/2); P, N the positives and
    negatives per group. ``score`` (S,), ``label`` (S,) 0/1, ``group`` (S,) int in [0, R)."""
    score, label = np.asarray(score, float), np.asarray(label).astype(bool)
    group = np.asarray(group, np.int64)
    if not np.isfinite(score).all():
        raise ValueError("scores must be finite")
    R = int(n_groups)
    U = np.zeros((R, R))
    pos = [np.sort(score[(group == r) & label]) for r in range(R)]
    neg = [np.sort(score[(group == s) & ~label]) for s in range(R)]
    for s in range(R):
        for r in range(R):
            if pos[r].size and neg[s].size:
                below = np.searchsorted(neg[s], pos[r], side="left")
                upto = np.searchsorted(neg[s], pos[r], side="right")
                U[r, s] = below.sum() + 0.5 * (upto - below).sum()
    return U, np.array([p.size for p in pos], float), np.array([n.size for n in neg], float)


def pooled_auc(U, P, N, weights=None) -> np.ndarray:
    """ROC AUC of the pooled samples of the groups weighted by ``weights`` ((R,) or (B, R)
    multiplicities; None: each group once), from ``pair_counts``. NaN without a positive or a
    negative."""
    w = np.ones(len(P)) if weights is None else np.asarray(weights, float)
    w2 = np.atleast_2d(w)
    num = np.einsum("br,rs,bs->b", w2, U, w2)
    with np.errstate(invalid="ignore", divide="ignore"):
        out = num / ((w2 @ P) * (w2 @ N))
    return out if w.ndim == 2 else out[0]


def weighted_ap(score, label, group, weights, chunk: int = 64) -> np.ndarray:
    """Average precision (sum over thresholds of the recall step times the precision, as
    ``sklearn.metrics.average_precision_score``) of the pooled samples for each row of
    ``weights`` (B, R) group multiplicities. ``score`` (S,), ``label`` (S,), ``group`` (S,).
    Returns (B,); NaN for a resample without a positive."""
    score, label = np.asarray(score, float), np.asarray(label, float)
    group = np.asarray(group, np.int64)
    order = np.argsort(-score, kind="stable")
    s, y, g = score[order], label[order], group[order]
    ends = np.r_[np.flatnonzero(np.diff(s) != 0), s.size - 1]      # last sample of each tie
    weights = np.atleast_2d(np.asarray(weights, float))
    out = np.empty(weights.shape[0])
    for a in range(0, weights.shape[0], chunk):
        w = weights[a:a + chunk][:, g]                              # (b, S)
        tp = np.cumsum(w * y, axis=1)[:, ends]
        fp = np.cumsum(w * (1.0 - y), axis=1)[:, ends]
        with np.errstate(invalid="ignore", divide="ignore"):
            precision = tp / (tp + fp)
            recall = tp / tp[:, -1:]
        step = np.diff(np.concatenate([np.zeros((w.shape[0], 1)), recall], axis=1), axis=1)
        out[a:a + chunk] = np.where(tp[:, -1] > 0, np.nansum(step * precision, axis=1), np.nan)
    return out


def interval(values, confidence: float) -> tuple[float, float]:
    """The central ``confidence`` percentile interval of the finite ``values``."""
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    if not v.size:
        return float("nan"), float("nan")
    lo, hi = np.percentile(v, [50 * (1 - confidence), 50 * (1 + confidence)])
    return float(lo), float(hi)


def score_summary(score, label, group, n_groups: int, weights, confidence: float) -> dict:
    """AUC and average precision of ``score`` on the pooled samples, each with its percentile
    bootstrap interval over the resamples of groups ``weights`` (B, R): keys ``auc``, ``auc_low``,
    ``auc_high``, ``ap``, ``ap_low``, ``ap_high``, ``prevalence`` (the AP of a score that knows
    nothing), ``brier`` (mean squared error of ``score`` read as a probability; NaN if it is not
    one), ``U``, ``P``, ``N`` (``pair_counts``, for paired differences)."""
    U, P, N = pair_counts(score, label, group, n_groups)
    ones = np.ones((1, n_groups))
    auc = float(pooled_auc(U, P, N))
    ap = float(weighted_ap(score, label, group, ones)[0])
    auc_lo, auc_hi = interval(pooled_auc(U, P, N, weights), confidence)
    ap_lo, ap_hi = interval(weighted_ap(score, label, group, weights), confidence)
    s = np.asarray(score, float)
    brier = float(np.mean((s - np.asarray(label, float)) ** 2)) if ((s >= 0) & (s <= 1)).all() \
        else float("nan")
    return {"auc": auc, "auc_low": auc_lo, "auc_high": auc_hi, "ap": ap, "ap_low": ap_lo,
            "ap_high": ap_hi, "prevalence": float(P.sum() / (P.sum() + N.sum())), "brier": brier,
            "U": U, "P": P, "N": N}


def paired_difference(a: dict, b: dict, weights, confidence: float) -> dict:
    """AUC(a) - AUC(b) of two scores of the same samples (``score_summary`` results), with the
    percentile interval over the same resamples of runs (a paired bootstrap)."""
    d = pooled_auc(a["U"], a["P"], a["N"], weights) - pooled_auc(b["U"], b["P"], b["N"], weights)
    lo, hi = interval(d, confidence)
    return {"difference": float(pooled_auc(a["U"], a["P"], a["N"])
                                - pooled_auc(b["U"], b["P"], b["N"])), "low": lo, "high": hi}


__all__ = ["interval", "paired_difference", "pair_counts", "pooled_auc", "run_weights",
           "score_summary", "weighted_ap"]
