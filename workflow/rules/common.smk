# Names shared by the rule files. The logic lives in leadercells.experiments (a tested module),
# so the rule files only wire inputs to outputs.
import re

from leadercells.experiments import (
    experiment_runs,
    find_run,
    group_column,
    run_fingerprint,
    stats_block,
    variant_experiment,
)
from leadercells.robustness import robustness_experiments
from leadercells.variants import SANITY_DEFAULTS
from leadercells.search.calibration import fingerprint as calibration_fingerprint
from leadercells.search.calibration import scene_substrates as calibration_substrates
from leadercells.seeds import study_seeds
from leadercells.variants import scene_names, variant_experiments, variant_names

EXPERIMENTS = list(config["experiments"])
# The variant study's (choice, scene) pairs and the robustness study's copies of the claims'
# experiments (robustness/<experiment>) run through the same simulate and summary rules.
ALL_EXPERIMENTS = EXPERIMENTS + variant_experiments(config) + robustness_experiments(config)
# The experimental values drawn on Figs 1-4 (leadercells.figures.reference): an input of the
# figure rules, so editing it redraws them.
REFERENCE = "config/reference.yaml"


wildcard_constraints:
    experiment="|".join(re.escape(e) for e in ALL_EXPERIMENTS),
    name=r"[^/]+",
