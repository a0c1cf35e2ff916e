"""config/calibrated.yaml is what the calibration wrote (results/calibration/calibrated.yaml,
rule calibration_tables: best.yaml's overlay under a generated header), byte for byte, where the
checkout holds the study's results; and its header is the generated one (not hand-edited)."""


import pytest
import yaml
from conftest import ROOT

from leadercells.studies.calibration.shipped import overlay_body

SHIPPED = ROOT / "config" / "calibrated.yaml"
STUDY = ROOT / "results" / "calibration" / "calibrated.yaml"


@pytest.mark.skipif(not STUDY.is_file(), reason="no results/calibration/calibrated.yaml in this "
                    "checkout (snakemake --cores 2 calibrate writes it)")
def test_the_shipped_set_is_what_the_study_wrote():
    assert SHIPPED.read_text() == STUDY.read_text(), (
        "config/calibrated.yaml differs from results/calibration/calibrated.yaml: ship it with "
        "cp results/calibration/calibrated.yaml config/calibrated.yaml")


def test_the_shipped_header_is_the_generated_one():
    text = SHIPPED.read_text()
    head = [line for line in text.splitlines() if line.startswith("#")]
    assert head[1].startswith("# workflow (rule calibration_tables: results/calibration/calibrated.yaml")
    assert any(line.startswith("# Trial ") for line in head)
    parts = yaml.safe_load(CONFIG_TEXT)["calibration"]["loss"]["claims"]
    for name in parts:           # each weighed part's reading at the race's last level
        assert sum(f"{name} " in line and "(bound " in line for line in head) == 1, name
    assert overlay_body(text).startswith("substrates:")


CONFIG_TEXT = (ROOT / "config" / "config.yaml").read_text()
