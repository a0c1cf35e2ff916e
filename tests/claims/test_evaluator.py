"""A claim is its definition: one added on an existing experiment (claims.definitions) is decided
(claims.verdicts, by the one evaluator of claims.evaluator), gets its margins (claims.kinds: the
calibration's), its variant columns and its report rows, and needs its docs line: two files."""
import dataclasses
import hashlib
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from leadercells.claims import definitions as D
from leadercells.claims import margins as mg
from leadercells.claims import verdicts as C
from leadercells.claims.inputs import ClaimInputs
from leadercells.claims.variant_scores import variant_claims, variant_scores
from leadercells.reporting.tables import heldout_margins

ROOT = next(p for p in Path(__file__).resolve().parents if (p / "pyproject.toml").is_file())

#: the example: claim 12 on the substrates experiment, two parts of existing kinds
EXAMPLE = '''D.Claim(12, "Fingers at 16 h are most numerous on 9.4 kPa; 21 and 33 kPa are similar",
        parts=((D.ClaimPart("claim12_top", 12, "top", "substrates", "n_fingers", "highest",
                            top="9.4kPa"),
                D.ClaimPart("claim12_similar", 12, "similar", "substrates", "n_fingers",
                            "similar", pair=("21kPa", "33kPa"))),),
        test="fingers: mean highest on {top.top}; {similar.a} vs {similar.b} p >= {alpha}",
        test_strict="{top.top} above both others (Bonferroni p < {alpha})",
        ours=("{top.describe}",), detail="{top.top} highest: {top.is_top}")'''
DOC_LINE = "| 12 | 9.4 kPa has the most fingers; 21 vs 33 kPa p >= 0.05 | 9.4 kPa above both |"


def built_table(top="9.4kPa"):
    """Three runs a substrate: n_fingers 5, 6, 7 on ``top``, 1, 2, 3 on the others (pooled sd 1,
    so every standardised difference of top is 4 and of the two others 0)."""
    return pd.DataFrame([{"substrate": s, "seed": k, "n_fingers": float(v + (4 if s == top else 0))}
                         for s in ("9.4kPa", "21kPa", "33kPa") for k, v in enumerate((1, 2, 3))])


@pytest.fixture
def restored():
    """CLAIMS, PARTS and PAPER as they were after the test (register changes them in place)."""
    saved = [(t, dict(t)) for t in (D.CLAIMS, D.PARTS, D.PAPER)]
    yield
    for t, old in saved:
        t.clear()
        t.update(old)


def check_example(ns) -> dict:
    """What the example gives on the built table: its verdicts, margins, variant and report rows."""
    C_, D_, mg_ = ns["C"], ns["D"], ns["mg"]
    subs = built_table()
    v = C_.evaluate(ns["ClaimInputs"](substrates=subs), claims=[12])
    flipped = C_.evaluate(ns["ClaimInputs"](substrates=built_table("33kPa")), claims=[12])
    rows = ns["heldout_margins"]({"substrates": subs}, list(D_.PARTS), 1.0, 0.05)
    scores = ns["variant_scores"]({"": {"substrates": subs}}, {"": {}})
    return {"verdict": v.table["verdict"].iloc[0], "flipped": flipped.table["verdict"].iloc[0],
            "test": v.table["test"].iloc[0], "detail": v.table["detail"].iloc[0],
            "parts": sorted(set(v.evidence["part"])),
            "top": mg_.margin("claim12_top", {"substrates": subs}),
            "similar": mg_.margin("claim12_similar", {"substrates": subs}),
            "rows": rows[rows["part"].str.startswith("claim12")][["part", "kind", "estimate"]]
            .to_dict("records"),
            "variant": scores["claim12"].iloc[0], "in_parts": list(D_.PARTS)[-2:]}


def assert_example(got):
    assert got["verdict"] == C.REPRODUCED          # 9.4 kPa highest; 21 and 33 kPa identical
    assert got["flipped"] == C.NOT                 # 33 kPa on top: not 9.4, and 21 and 33 differ
    assert got["test"] == "fingers: mean highest on 9.4kPa; 21kPa vs 33kPa p >= 0.05"
    assert got["detail"] == "9.4kPa highest: True"
    assert got["parts"] == ["similar", "top", "top:9.4kPa>21kPa", "top:9.4kPa>33kPa"]
    assert got["top"] == pytest.approx(4.0) and got["similar"] == pytest.approx(1.0)   # 1 - |0|
    assert got["rows"] == [{"part": "claim12_top", "kind": "highest", "estimate": pytest.approx(4.0)},
                           {"part": "claim12_similar", "kind": "similar", "estimate": pytest.approx(1.0)}]
    assert got["variant"] == C.REPRODUCED and got["in_parts"] == ["claim12_top", "claim12_similar"]


def test_a_claim_registered_at_run_time_is_decided_margined_scored_and_reported(restored):
    D.register(eval(EXAMPLE))
    assert 12 in variant_claims() and D.PAPER[12].startswith("Fingers at 16 h")
    assert_example(check_example({"C": C, "D": D, "mg": mg, "ClaimInputs": ClaimInputs,
                                  "heldout_margins": heldout_margins, "variant_scores": variant_scores}))
    with pytest.raises(ValueError, match="claim 12 is defined twice"):
        D.register(eval(EXAMPLE))
    with pytest.raises(ValueError, match="part claim1_top is defined twice"):
        D.register(dataclasses.replace(eval(EXAMPLE), number=13, parts=(
            (dataclasses.replace(D.PARTS["claim1_top"], claim=13),),)))
    with pytest.raises(ValueError, match="claim 13: part claim1_top says claim 1"):
        D.Claim(13, "x", parts=((D.PARTS["claim1_top"],),))


def test_the_claims_evaluated_are_the_claims_defined(restored):
    """No list of claim numbers beside the definitions: evaluate() decides what CLAIMS holds."""
    assert list(C.evaluate(ClaimInputs()).table["claim"]) == list(D.CLAIMS) == list(range(1, 12))
    D.register(eval(EXAMPLE))
    table = C.evaluate(ClaimInputs(substrates=built_table())).table
    assert list(table["claim"]) == list(range(1, 13))
    assert table.set_index("claim").loc[12, "verdict"] == C.REPRODUCED


def _digest(root: Path) -> dict:
    return {p.relative_to(root).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in root.rglob("*") if p.is_file() and "__pycache__" not in p.parts}


def test_adding_a_claim_on_an_existing_experiment_touches_two_files(tmp_path):
    """In a copy of the checkout's tracked source and docs: the example claim written into
    definitions.py and its line into the claims' document (CLAIMS_DOC) is decided, margined,
    scored and reported, and the docs check passes; nothing else was edited."""
    try:
        files = subprocess.run(["git", "ls-files", "src", "docs"], cwd=ROOT, capture_output=True,
                               text=True, check=True).stdout.split()
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("not a git checkout")
    copy = tmp_path / "repo"
    for f in files:
        if (ROOT / f).is_file():
            (copy / f).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / f, copy / f)
    before = _digest(copy)
    defs = copy / "src" / "leadercells" / "claims" / "definitions.py"
    text = defs.read_text()
    anchor = '    Claim(11, "Seeding statistics match Table 1"'
    assert text.count(anchor) == 1
    defs.write_text(text.replace(anchor, "    " + EXAMPLE.replace("D.", "") + ",\n" + anchor))
    doc = copy / D.CLAIMS_DOC
    lines = doc.read_text().split("\n")
    at = lines.index(D.documented(doc.read_text())[11]) + 1
    doc.write_text("\n".join(lines[:at] + [DOC_LINE] + lines[at:]))
    touched = sorted(k for k, h in _digest(copy).items() if before.get(k) != h)
    assert touched == sorted(["src/leadercells/claims/definitions.py", D.CLAIMS_DOC])
    script = f"""
import json, sys
sys.path.insert(0, {str(Path(__file__).parent)!r})
import test_evaluator as T
from leadercells.claims import definitions as D, margins as mg, verdicts as C
from leadercells.claims.inputs import ClaimInputs
from leadercells.claims.variant_scores import variant_scores
from leadercells.reporting.tables import heldout_margins
assert D.__file__.startswith({str(copy)!r}), D.__file__
got = T.check_example(dict(C=C, D=D, mg=mg, ClaimInputs=ClaimInputs,
                           heldout_margins=heldout_margins, variant_scores=variant_scores))
docs = sorted(D.documented(open({str(doc)!r}).read())) == sorted(D.CLAIMS)
print(json.dumps({{**got, "docs": docs, "variant": str(got["variant"])}}))
"""
    env = {**os.environ, "PYTHONPATH": str(copy / "src")}
    out = subprocess.run([sys.executable, "-c", script], cwd=copy, env=env, capture_output=True,
                         text=True)
    assert out.returncode == 0, out.stderr[-3000:]
    import json

    got = json.loads(out.stdout.strip().splitlines()[-1])
    assert got.pop("docs") is True
    assert_example(got)
    assert not math.isnan(got["top"])
