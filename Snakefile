# leadercells workflow: simulate every run of every experiment, measure each at analysis.measure_time,
# tabulate and test each experiment, find the leader and division events of the substrate runs,
# draw the paper's figures. docs/workflow.md explains it;
# config/README.md documents every config key.
#
#   snakemake --cores 2                      # everything (or --profile workflow/profiles/default)
#   snakemake -n --cores 2                   # plan only
#   snakemake --cores 2 results/figures/fig2.png   # one target and what it needs
from pathlib import Path

from snakemake.exceptions import WorkflowError
from snakemake.utils import min_version, validate

import leadercells
from leadercells.planning.experiments import expand_experiments
from leadercells.planning.schema import PACKAGE_SCHEMA
from leadercells.studies.numerics import validate_numerics
from leadercells.config.parameter_sets import validate_parameter_sets
from leadercells.studies.robustness.study import validate_robustness
from leadercells.studies.calibration.validation import validate_calibration
from leadercells.studies.sensitivity import validate_sensitivity
from leadercells.planning.seeds import validate_seed_ranges
from leadercells.planning.validation import validate_experiments
from leadercells.studies.variants import validate_variants

min_version("9.0")


configfile: "config/config.yaml"


# Structure and types first, by the schema alone (stops on an unknown experiment key before any
# job), then what only the package knows (leadercells.planning.validation): parameter names
# (leadercells.config.params.MODEL_KEYS), per-substrate types, substrates, hours, file-name levels.
# The packaged schema (the file the package reads; workflow/schemas/ links to it); set_default=False:
# its `default:` values stay out of the config and so out of every job's fingerprint.
validate(config, str(PACKAGE_SCHEMA), set_default=False)
try:
    validate_seed_ranges(config)  # verdict seeds held out from every search (leadercells.planning.seeds)
    validate_parameter_sets(config)
    validate_experiments(config)
    validate_variants(config)  # the variant study (snakemake --cores 2 variants)
    validate_robustness(config)  # snakemake --cores 2 robustness
    validate_sensitivity(config)  # snakemake --cores 2 sensitivity
    validate_calibration(config)  # snakemake --cores 2 calibrate
    if "numerics" in config:  # the numerics study (docs/numerics.md)
        validate_numerics(config)
except leadercells.ConfigError as err:
    raise WorkflowError(f"config: {err}") from None


report: "workflow/report/workflow.rst"


# common.smk first (the names every rule file reads), then every rule file in name order: a new
# study's rule file is included (and runs its own validation) without an edit here.
include: "workflow/rules/common.smk"
for _rules in sorted(Path(workflow.basedir, "workflow", "rules").glob("*.smk")):
    if _rules.name != "common.smk":

        include: str(_rules)


rule all:
    default_target: True
    input:
        # the run files are results too: deleting one re-creates it and what depends on it
        [run.path for run in expand_experiments(config)],
        expand(
            "results/{experiment}/{table}",
            experiment=EXPERIMENTS,
            table=["summary.csv", "stats.csv", "boxplot.png"],
        ),
        FIGURE_TARGETS,
        EVENTS_TARGETS,
        EVENT_FIGURE_TARGETS,
        CLAIMS_TARGETS,
