# The paper's figures, each drawn by leadercells.figures.figN.make from the experiments it needs.
# A figure is planned only if the config has all of its experiments.
FIGURE_EXPERIMENTS = {
    "fig1": ["substrates"],  # Fig 1: seeding statistics (Table 1, rule table1), the 16 h monolayer
    "fig2": ["fmax_sweep", "fcable_sweep"],  # leader percentage over the Fmax and Fcable sweeps
    "fig3": ["substrates"],  # leader percentage, normalised area per substrate
    "fig4": ["substrates"],  # radial and PIV velocities, cell count per substrate
}
FIGURE_TARGETS = [
    f"results/figures/{fig}.{ext}"
    for fig, needs in FIGURE_EXPERIMENTS.items()
    if all(e in EXPERIMENTS for e in needs)
    for ext in ("png", "pdf")
] + (["results/figures/table1.csv", "results/figures/sheet_16h.png"] if "substrates" in EXPERIMENTS else [])


rule fig1:
    """Fig 1 (monolayer at 16 h, seeding distance and angle distributions with Table 1's fits)."""
    input:
        runs=lambda wc: [run.path for run in experiment_runs(config, "substrates")],
        table="results/figures/table1.csv",
        reference=REFERENCE,
    output:
        png=report("results/figures/fig1.png", caption="../report/fig1.rst", category="Figures"),
        pdf="results/figures/fig1.pdf",
    params:
        t=config["analysis"]["measure_time"],  # time of panel (a)
    log:
        "results/logs/figures/fig1.log",
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/fig1.py"


rule fig2:
    """Fig 2: leader percentage at 16 h over the Fmax sweep (a) and the Fcable sweep (b)."""
    input:
        summaries=expand("results/{experiment}/summary.csv", experiment=FIGURE_EXPERIMENTS["fig2"]),
        stats=expand("results/{experiment}/stats.csv", experiment=FIGURE_EXPERIMENTS["fig2"]),
        reference=REFERENCE,
    output:
        png=report("results/figures/fig2.png", caption="../report/fig2.rst", category="Figures"),
        pdf="results/figures/fig2.pdf",
    params:
        figure="fig2",
    log:
        "results/logs/figures/fig2.log",
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/summary_figure.py"


rule fig3:
    """Fig 3: leader percentage (a) and normalised area (b) at 16 h per substrate."""
    input:
        summaries="results/substrates/summary.csv",
        stats="results/substrates/stats.csv",
        reference=REFERENCE,
    output:
        png=report("results/figures/fig3.png", caption="../report/fig3.rst", category="Figures"),
        pdf="results/figures/fig3.pdf",
    params:
        figure="fig3",
    log:
        "results/logs/figures/fig3.log",
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/summary_figure.py"


rule fig4:
    """Fig 4: radial and PIV velocities 50-100 um behind the border (a), cell count (b), at 16 h."""
    input:
        summaries="results/substrates/summary.csv",
        stats="results/substrates/stats.csv",
        reference=REFERENCE,
    output:
        png=report("results/figures/fig4.png", caption="../report/fig4.rst", category="Figures"),
        pdf="results/figures/fig4.pdf",
    params:
        figure="fig4",
    log:
        "results/logs/figures/fig4.log",
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/summary_figure.py"


rule sheet_figure:
    """One simulated sheet at 16 h (Fig 1 (a) alone: cells at their size, leaders, the border loop,
    a zoom on one cell's sector neighbours), the README's picture (docs/figures/sheet_16h.png is a
    copy: docs/workflow.md, "Outputs")."""
    input:
        run=lambda wc: sheet_run(config),
    output:
        png=report("results/figures/sheet_16h.png", caption="../report/sheet.rst", category="Figures"),
    params:
        t=config["analysis"]["measure_time"],  # h: 16 in the shipped config, as the file's name says
    log:
        "results/logs/figures/sheet_16h.log",
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/sheet.py"
