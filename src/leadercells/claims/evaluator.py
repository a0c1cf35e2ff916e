"""The one evaluator of a claim defined by its parts (``claims.definitions``: claims 1-6): each
group of parts tested as one, each part by its kind (``claims.kinds``), the claim's words from
its templates. Entry point: ``evaluate_claim(claim, inputs)`` -> (claims.csv row, evidence rows).
"""

from __future__ import annotations

from string import Formatter
from types import SimpleNamespace

import pandas as pd

from .definitions import Claim
from .evidence import STRICT, WORDED, claim_row, part_row, untestable
from .inputs import ClaimInputs
from .kinds import KIND, Context, describe, part_words

__all__ = ["evaluate_claim"]


def _table(inp: ClaimInputs, p) -> pd.DataFrame | None:
    df = getattr(inp, p.experiment)
    if df is not None and KIND[p.kind].sweep and p.x in df:
        df = df.assign(**{p.x: pd.to_numeric(df[p.x])})
    return df


def _why(inp: ClaimInputs, p) -> str:
    return inp.missing.get(p.experiment) or KIND[p.kind].why(getattr(inp, p.experiment), p)


def _format(template: str, ns: dict) -> str | None:
    """The template filled from ``ns``; None where it names a part or a fact ``ns`` lacks."""
    try:
        return Formatter().vformat(template, (), ns)
    except (KeyError, AttributeError):
        return None


def evaluate_claim(claim: Claim, inp: ClaimInputs) -> tuple[dict, list[dict]]:
    """One claim on ``inp``: its claims.csv row and its evidence rows (``claims.verdicts``)."""
    n, alpha = claim.number, inp.alpha
    words = {p.part: SimpleNamespace(**part_words(p)) for p in claim.all_parts}
    test = claim.test.format(alpha=alpha, **words)
    test_strict = claim.test_strict.format(alpha=alpha, **words)
    rows, notes, facts, caches = [], [], {}, {}
    for group in claim.parts:
        why = next((w for w in (_why(inp, p) for p in group) if w), "")
        if why:
            if len(claim.parts) == 1 or any(p.part in claim.central for p in group):
                return untestable(n, why, test, test_strict)
            for p in group:
                what = p.untestable.format(why=why)
                rows += [part_row(n, p.part, rd, what, None) for rd in (WORDED, STRICT)]
                notes += [what] if p.note_untestable else []
            continue
        group_facts, worded, strict = {}, [], []
        for p in group:
            ctx = Context(n, _table(inp, p), inp.blocks.get(p.experiment), alpha, inp.substrates,
                          group_facts, caches.setdefault((p.experiment, p.x), {}))
            w, s, f = KIND[p.kind].rows(ctx, p)
            worded += w
            strict += s
            group_facts[p.part] = {**f, "kind": p.kind, "observable": p.observable}
        rows += worded + strict
        facts.update(group_facts)
    ns = {"alpha": alpha, "n_parts": len(claim.all_parts)}
    for rd, key in ((WORDED, "held_worded"), (STRICT, "held_strict")):
        ns[key] = sum(bool(r["holds"]) for r in rows if r["reading"] == rd and not pd.isna(r["holds"]))
    for p in claim.all_parts:
        mine = {**part_words(p), **facts.get(p.part, {})}
        text = describe(_table(inp, p), p) if not inp.missing.get(p.experiment) else None
        if text is not None:
            mine["describe"] = text
        ns[p.part] = SimpleNamespace(**mine)
    ours = claim.join.join(t for t in (_format(o, ns) for o in claim.ours) if t is not None)
    detail = _format(claim.detail, ns) or ""
    return claim_row(n, rows, test, test_strict, ours, detail, central=claim.central,
                     note="; ".join(notes), alpha=alpha), rows
