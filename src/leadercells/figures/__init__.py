"""The paper's figures from the measurement tables and run files (seaborn/matplotlib, Agg).

fig1.make (monolayer at 16 h, seeding statistics drawn from table1.csv), fig2.make (Fmax/Fcable sweeps),
fig3.make (leaders, area per substrate), fig4.make (velocities, cell counts per substrate),
fig5.make (leader trajectories, tortuosity), fig6/fig7/fig8.make (order parameter, divergence,
relative density around events; eventmaps draws all three), videos.make / videos.render (the
supplementary MP4 videos; video_plan reads the config's videos: block),
boxplot.experiment_boxplot (any experiment's measurements), reference.load_reference
(config/reference.yaml: the experiment's values, the paper's red markers). Every figure is
written atomically as a 200-dpi PNG and a PDF, every video as an MP4. Submodules are imported on use.
"""
