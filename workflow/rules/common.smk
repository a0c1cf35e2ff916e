# Names shared by the rule files. The logic lives in leadercells.experiments (a tested module),
# so the rule files only wire inputs to outputs.
import re

from leadercells.experiments import (
    experiment_runs,
    find_run,
    group_column,
    run_fingerprint,
    stats_block,
)

EXPERIMENTS = list(config["experiments"])
# The experimental values drawn on Figs 1-4 (leadercells.figures.reference): an input of the
# figure rules, so editing it redraws them.
REFERENCE = "config/reference.yaml"


wildcard_constraints:
    experiment="|".join(re.escape(e) for e in EXPERIMENTS),
    name=r"[^/]+",
