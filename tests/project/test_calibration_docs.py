"""No number in the calibration's prose (docs/calibration.md, "The calibration") disagrees with
its generated tables: every decimal number, percentage and count of runs written outside the
generated blocks is one that a block of the section holds, a value of the config's calibration
block, or a constant computed here from the config (t se of a bound, Hedges' J); the rest are
listed below with where they come from."""

import math
import re

import yaml
from conftest import CONFIG, ROOT
from scipy.stats import t as student

from leadercells.reporting import MARK

DOC = ROOT / "docs" / "calibration.md"
NUMBER = re.compile(r"(?<![\w.])[-+]?\d+\.\d+(?![\w.])|(?<![\w.])\d+(?:\.\d+)? ?%|(?<![\w.-])\d+(?= runs)")
#: numbers of the prose that are neither in a block nor in the config: where each comes from
QUOTED = {
    "1.3": "ln 1.3, CMA-ES's step (cma_sigma 0.2624 = ln 1.3); the area range 1.3-3.5",
    "0.5": "the log-distance line of the figure",
    "9.4": "the substrate's name", "0.10": "the psi6 limit (config 0.1)",
}


def section(text: str) -> str:
    start = text.index("## The calibration")
    end = text.find("\n## ", start + 5)
    return text[start:end if end >= 0 else len(text)]


def constants(config) -> set[str]:
    """t(0.95, 2n - 2) sqrt(2/n) and Hedges' J(2n - 2) for the seeds a part is read at; the
    confidence of a bound (1 - alpha) and of an equivalence (1 - 2 alpha), in %."""
    alpha = float(config["calibration"]["loss"]["alpha"])
    out = {f"{100 * (1 - alpha):.0f}", f"{100 * (1 - 2 * alpha):.0f}"}
    for n in (4, 8, 12, 24):
        out.add(f"{student.ppf(0.95, 2 * n - 2) * math.sqrt(2 / n):.3f}")
        out.add(f"{1 - 3 / (4 * (2 * n - 2) - 1):.3f}")
    return out


def disagreements(text: str) -> list[str]:
    sec = section(text)
    blocks = "\n".join(m.group("body") for m in MARK.finditer(sec))
    held = {m.group(0).replace(" ", "").lstrip("+") for m in NUMBER.finditer(blocks)}
    held |= set(re.findall(r"(?<![\w.])\d+(?![\w.])", blocks))      # counts (runs) in the tables
    prose = MARK.sub("", sec)
    config = yaml.safe_load(CONFIG.read_text())
    cfg_text = yaml.safe_dump(config["calibration"]) + yaml.safe_dump(config["robustness"])
    known = constants(config)
    bad = []
    for m in NUMBER.finditer(prose):
        tok = m.group(0).replace(" ", "").lstrip("+")
        plain = tok.rstrip("%")
        if (tok in held or plain in known or plain in QUOTED
                or re.search(rf"(?<![\d.]){re.escape(plain)}(?![\d])", cfg_text)):
            continue
        line = prose[:m.start()].count("\n")
        bad.append(f"{m.group(0)!r} ({prose.splitlines()[line][:80]!r})")
    return bad


def test_no_number_in_the_calibration_prose_disagrees_with_its_tables():
    bad = disagreements(DOC.read_text())
    assert not bad, f"numbers of the calibration's prose in no generated table: {bad}"


def test_a_number_typed_into_the_prose_is_caught():
    text = DOC.read_text()
    doctored = text.replace("**The winner's curse, on the selected only**",
                            "**The winner's curse, on the selected only** (median -1.84 sd, 87 %)")
    assert len(disagreements(doctored)) == 2
