# The variant study (docs/variants.md): every choice of config `variants:` through every scene.
# Not part of the default run: `snakemake --cores 2 variants`. The (choice, scene) pairs are
# ordinary experiments named variants/{choice}/{scene}: the simulate and summary rules of
# simulate.smk and analysis.smk make their run files and summary.csv.
VARIANTS = variant_names(config)
VARIANT_SCORE = {**SANITY_DEFAULTS, **(config.get("variants", {}).get("score") or {})}
VARIANT_SUMMARIES = [f"results/{e}/summary.csv" for e in variant_experiments(config)]
# the study's first seed (from the search range of seed_ranges:, leadercells.planning.seeds)
VARIANT_FIRST_SEED = study_seeds(config, "variants").start if VARIANTS else None


rule variant_scores:
    """Score every choice on claims 1-6 and 11 and on the monolayer sanity checks."""
    input:
        summaries=VARIANT_SUMMARIES,
        table1="results/figures/table1.csv",
    output:
        scores=report("results/variants/scores.csv", caption="../report/variants.rst",
                      category="Variant study"),
    params:
        limits=VARIANT_SCORE,
    log:
        "results/logs/variants/scores.log",
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/variant_scores.py"


rule variant_heatmap:
    """Choices against claims as a heat map, the morphology columns beside."""
    input:
        scores="results/variants/scores.csv",
    output:
        png=report("results/figures/variants.png", caption="../report/variants.rst",
                   category="Variant study"),
        pdf="results/figures/variants.pdf",
    params:
        limits=VARIANT_SCORE,
        seeds=config.get("variants", {}).get("seeds"),
    log:
        "results/logs/variants/heatmap.log",
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/variant_heatmap.py"


rule variant_frames:
    """The 16 h monolayers (seed 0) of the best-scoring choices beside the default."""
    input:
        scores="results/variants/scores.csv",
        runs=lambda wc: [r.path for c in VARIANTS
                         for r in experiment_runs(config, variant_experiment(c, "substrates"))
                         if r.seed == VARIANT_FIRST_SEED],
    output:
        png=report("results/figures/variants_frames.png", caption="../report/variants.rst",
                   category="Variant study"),
        pdf="results/figures/variants_frames.pdf",
    params:
        best=3,
        t=config["analysis"]["measure_time"],
        seed=VARIANT_FIRST_SEED,
    log:
        "results/logs/variants/frames.log",
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/variant_frames.py"


rule variants:
    """Named target: the whole variant study."""
    input:
        "results/variants/scores.csv",
        "results/figures/variants.png",
        "results/figures/variants_frames.png",


rule parent_frames:
    """The parent model (parameter set `parent`, Table 2's ref 12 column) against the default at
    16 h on every substrate (the variant study's first seed)."""
    input:
        runs=lambda wc: [r.path for c in ("default", "parent")
                         for r in experiment_runs(config, variant_experiment(c, "substrates"))
                         if r.seed == VARIANT_FIRST_SEED],
    output:
        png=report("results/figures/parent_frames.png", caption="../report/variants.rst",
                   category="Variant study"),
        pdf="results/figures/parent_frames.pdf",
    params:
        t=config["analysis"]["measure_time"],
        seed=VARIANT_FIRST_SEED,
    log:
        "results/logs/variants/parent_frames.log",
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/parent_frames.py"


rule parent:
    """Named target: the parent model as a scene of the variant study, its summaries and frames."""
    input:
        [f"results/{variant_experiment('parent', s)}/summary.csv" for s in scene_names(config)]
        if "parent" in VARIANTS else [],
        "results/figures/parent_frames.png",
