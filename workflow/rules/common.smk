# Names shared by the rule files. The logic lives in leadercells.planning.experiments (a tested module),
# so the rule files only wire inputs to outputs.
import re

from leadercells.planning.experiments import (
    experiment_runs,
    find_run,
    group_column,
    run_fingerprint,
    stats_block,
)
from leadercells.studies.robustness.study import CLAIM_EXPERIMENTS, robustness_experiment, robustness_experiments
from leadercells.claims.definitions import SANITY_DEFAULTS
from leadercells.studies.calibration.study import fingerprint as calibration_fingerprint
from leadercells.studies.calibration.trial import scene_substrates as calibration_substrates
from leadercells.planning.seeds import study_seeds
from leadercells.studies.variants import scene_names, variant_experiment, variant_experiments, variant_names

EXPERIMENTS = list(config["experiments"])
# The variant study's (choice, scene) pairs and the robustness study's copies of the claims'
# experiments (robustness/<experiment>) run through the same simulate and summary rules.
ALL_EXPERIMENTS = EXPERIMENTS + variant_experiments(config) + robustness_experiments(config)
# The experimental values drawn on Figs 1-4 (leadercells.measure.reference): an input of the
# figure rules, so editing it redraws them.
REFERENCE = "config/reference.yaml"


wildcard_constraints:
    experiment="|".join(re.escape(e) for e in ALL_EXPERIMENTS),
    name=r"[^/]+",


# The robustness studies' inputs (workflow/rules/robustness.smk): {study} is robustness (Table
# 2's values) or robustness_<overlay> (robustness.overlays).
ROBUSTNESS_EVENTS = {
    "onsets": "results/{study}/events/leader_onsets.csv",
    "divisions": "results/{study}/events/divisions.csv",
    "samples": "results/{study}/events/samples.csv.gz",
    "per_run": "results/{study}/events/per_run.csv",
    "regions": "results/{study}/events/order_regions.csv",
    "maps": "results/{study}/events/maps.nc",
    "table": "results/{study}/events/events.csv",
}


def robustness_roles(study):
    """role -> the study's experiment, for the claims' experiments the config has."""
    return {
        role: robustness_experiment(exp, study)
        for role, exp in CLAIM_EXPERIMENTS.items()
        if robustness_experiment(exp, study) in ALL_EXPERIMENTS
    }


def robustness_inputs(wc):
    roles = robustness_roles(wc.study)
    out = {role: f"results/{exp}/summary.csv" for role, exp in roles.items()}
    if "substrates" in roles:
        out.update(
            onsets=ROBUSTNESS_EVENTS["onsets"].format(study=wc.study),
            per_run=ROBUSTNESS_EVENTS["per_run"].format(study=wc.study),
            regions=ROBUSTNESS_EVENTS["regions"].format(study=wc.study),
            seeding=f"results/{wc.study}/seeding.csv",
            reference=REFERENCE,
        )
    return out


def robustness_substrate_runs(wc):
    return experiment_runs(config, robustness_experiment(CLAIM_EXPERIMENTS["substrates"], wc.study))


def sheet_run(config):
    """The run the README's picture shows: the substrates experiment's 21 kPa run (else its first
    substrate's) of the lowest seed, as Fig 1 (a)."""
    runs = experiment_runs(config, "substrates")
    substrate = "21kPa" if any(r.substrate == "21kPa" for r in runs) else runs[0].substrate
    return min((r for r in runs if r.substrate == substrate), key=lambda r: r.seed).path
