# SLURM clusters: pip install -e '.[slurm]' (snakemake-executor-plugin-slurm), then
#   snakemake --workflow-profile workflow/profiles/slurm \
#             --default-resources slurm_account=ACCOUNT slurm_partition=PARTITION
# or uncomment slurm_account / slurm_partition below. Every job is one core (threads: 1);
# runtime in minutes, memory in MB. The values come from the default pipeline's measured costs
# (results/benchmarks/ and Snakemake's job records, 2 cores, docs/workflow.md "Cluster"): the
# longest job took 19 s and the largest used 172 MB, so 10 min and 1000 MB leave a wide margin
# for slower nodes; scale them with hours x cells for bigger runs.
executor: slurm
jobs: 100
latency-wait: 60
rerun-incomplete: true
printshellcmds: true
keep-going: true
default-resources:
  runtime: 10
  mem_mb: 2000                 # the rules without a benchmark (summary, stats, figures): not measured
  # slurm_account: "my_account"
  # slurm_partition: "my_partition"
set-resources:
  simulate_0_5:                # the default experiments: 22 jobs (one per grid point, 6 seeds
    runtime: 10                #   each); other seed sets take the default resources
    mem_mb: 1000
  numerics_pathwise:           # 3 jobs: max 19 s, 172 MB
    runtime: 10
    mem_mb: 1000
  numerics_statistical:        # 13 jobs: max 15 s, 152 MB
    runtime: 10
    mem_mb: 1000
  sensitivity_chunk:           # the shipped screen: 8 jobs of 90 runs, about 6 min each at 4 s per run
    runtime: 60
    mem_mb: 1000
  calibration_worker:          # one worker runs trials until the study holds calibration.trials: hours
    runtime: 720
    mem_mb: 2000
  calibration_frames:          # 6 runs of 16 h
    runtime: 10
    mem_mb: 1000
