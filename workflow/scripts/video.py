"""Rule video: one supplementary video (config `videos:`) from one run of the substrates experiment."""
from wfutil import atomic, logged

from leadercells.figures import videos

with logged(snakemake.log[0]):
    video = snakemake.params.video
    with atomic(snakemake.output.mp4) as mp4:
        info = videos.make(snakemake.input.run, mp4, video.quantity, fps=video.fps,
                           arrows=video.arrows, leaders=video.leaders,
                           piv_interval=float(snakemake.params.piv_interval),
                           piv_grid=float(snakemake.params.piv_grid))
    print(f"{video.name}: {info['n_frames']} frames, {info['width']}x{info['height']} px, "
          f"colour limits {info['clim']}, {info['bytes'] / 1e6:.2f} MB, {info['seconds']:.1f} s")
