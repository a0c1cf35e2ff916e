"""Rule leader_interventions_figure: results/figures/<folder>_interventions.png
(figures.leader_interventions; the picture from studies.leaders.intervention_picture)."""
from wfutil import logged

from leadercells.core.io import read_dataset
from leadercells.figures.leader_interventions import interventions_figure
from leadercells.studies.leaders.intervention_picture import picture_data

with logged(snakemake.log[0]):
    p = snakemake.params
    picture = picture_data(read_dataset(snakemake.input.run), p.name, float(p.at), p.arm,
                           float(p.dose), int(p.replicas), float(p.horizon),
                           float(p.min_duration), float(p.width), float(p.depth))
    print(f"picture: {p.name} at {p.at} h, target {picture['cell']}, {p.arm} {p.dose}: onsets "
          f"{picture['onset_control'].sum()} control, {picture['onset_arm'].sum()} treated of "
          f"{picture['onset_arm'].size}", flush=True)
    interventions_figure(snakemake.input.ceiling, snakemake.input.effects, picture,
                         snakemake.output.figure, horizon=float(p.horizon), title=p.title)
