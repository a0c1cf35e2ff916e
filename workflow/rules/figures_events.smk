# Figs 5-8 and the supplementary videos: drawn from the event tables and maps (results/events/,
# made by the event rules) and from the runs of the substrates experiment. Planned only if the
# config has that experiment; the videos are the config's `videos:` block.
from leadercells.figures.video_plan import video_plan

try:
    VIDEO_PLAN = video_plan(config)
except leadercells.ConfigError as err:
    raise WorkflowError(f"config: {err}") from None

EVENTS = "results/events"
EVENT_FIGURE_TARGETS = (
    [f"results/figures/fig{n}.{ext}" for n in (5, 6, 7, 8) for ext in ("png", "pdf")]
    if "substrates" in EXPERIMENTS
    else []
) + [video.path for video in VIDEO_PLAN.values()]


rule fig5:
    """Fig 5: leader trajectories of one run per substrate, tortuosity of every leader."""
    input:
        onsets=f"{EVENTS}/leader_onsets.csv",
        runs=lambda wc: [run.path for run in experiment_runs(config, "substrates")],
    output:
        png=report("results/figures/fig5.png", caption="../report/fig5.rst", category="Figures"),
        pdf="results/figures/fig5.pdf",
    log:
        "results/logs/figures/fig5.log",
    benchmark:
        "results/benchmarks/figures/fig5.tsv"
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/fig5.py"


rule event_map_figure:
    """Figs 6-8: a field around future leaders (6: order parameter, 8: relative density) or
    division sites (7: divergence and velocity), example, event mean and control mean per lag."""
    input:
        maps=f"{EVENTS}/maps.nc",
        table="results/figures/events.csv",
    output:
        png=report("results/figures/{figure}.png", caption="../report/event_maps.rst",
                   category="Figures"),
        pdf="results/figures/{figure}.pdf",
    wildcard_constraints:
        figure="fig6|fig7|fig8",
    log:
        "results/logs/figures/{figure}.log",
    benchmark:
        "results/benchmarks/figures/{figure}.tsv"
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/event_map_figure.py"


rule video:
    """A supplementary video: one field of one substrates run over time (config `videos:`)."""
    input:
        run=lambda wc: VIDEO_PLAN[wc.name].run,
    output:
        mp4=report("results/videos/{name}.mp4", caption="../report/video.rst", category="Videos",
                   labels=lambda wc: {"video": wc.name, "substrate": VIDEO_PLAN[wc.name].substrate,
                                      "field": VIDEO_PLAN[wc.name].quantity}),
    wildcard_constraints:
        name="|".join(re.escape(name) for name in VIDEO_PLAN) or "(?!)",
    params:
        video=lambda wc: VIDEO_PLAN[wc.name],
        piv_interval=config["analysis"]["piv_interval"],
        piv_grid=config["analysis"]["piv_grid"],
    log:
        "results/logs/videos/{name}.log",
    benchmark:
        "results/benchmarks/videos/{name}.tsv"
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/video.py"
