# SLURM clusters: pip install -e '.[slurm]' (snakemake-executor-plugin-slurm), then
#   snakemake --workflow-profile workflow/profiles/slurm \
#             --default-resources slurm_account=ACCOUNT slurm_partition=PARTITION
# or uncomment slurm_account / slurm_partition below. Every job is one core (threads: 1);
# runtime in minutes, memory in MB. The values come from the default pipeline's measured costs
# (results/benchmarks/ and Snakemake's job records, 2 cores, docs/cluster.md "Cluster"): the
# longest job took 19 s and the largest used 172 MB, so 10 min and 1000 MB leave a wide margin
# for slower nodes; scale them with hours x cells for bigger runs. Measured on a one-node cluster
# (tools/slurm-local.sh, docs/cluster.md "Cluster"): the tiny workflow's jobs through sbatch.
#
# A job that fails, is cancelled (scancel) or hits its time limit is submitted once more
# (retries: 1) with twice the runtime (`attempt` is 2 on the retry); an output left by a killed
# job is removed by Snakemake, and the package's writes are atomic (a SIGTERM removes the
# temporary file). Where the cluster keeps no accounting database (sacct has nothing to read), add
#   --slurm-status-command squeue
# (and a MinJobAge of minutes in slurm.conf, so that squeue still lists finished jobs).
executor: slurm
jobs: 100
latency-wait: 60
rerun-incomplete: true
printshellcmds: true
keep-going: true
retries: 1
# The plugin's clean-up of old SLURM logs (at every Snakemake exit, also of the job step's
# Snakemake inside each job) removes every empty folder under .snakemake/slurm_logs, among them
# the folder of a job still pending, whose start then fails (JobLaunchFailure: "Could not open
# stdout file"); seen on the one-node cluster whenever jobs queue. 0: no clean-up.
slurm-delete-logfiles-older-than: 0
default-resources:
  runtime: "10 * attempt"      # minutes: 10, then 20 on the retry
  mem_mb: 2000                 # the rules without a benchmark (summary, stats, figures): not measured
  # slurm_account: "my_account"
  # slurm_partition: "my_partition"
set-resources:
  simulate_0_5:                # the default experiments: 22 jobs (one per grid point, 6 seeds
    runtime: "10 * attempt"    #   each); other seed sets take the default resources
    mem_mb: 1000
  numerics_pathwise:           # 3 jobs: max 19 s, 172 MB
    runtime: "10 * attempt"
    mem_mb: 1000
  numerics_statistical:        # 13 jobs: max 15 s, 152 MB
    runtime: "10 * attempt"
    mem_mb: 1000
  sensitivity_chunk:           # the shipped screen: 8 jobs of 90 runs, about 6 min each at 4 s per run
    runtime: "60 * attempt"
    mem_mb: 1000
  calibration_worker:          # one worker runs trials until the study holds calibration.trials: hours
    runtime: "720 * attempt"
    mem_mb: 2000
  calibration_frames:          # 6 runs of 16 h
    runtime: "10 * attempt"
    mem_mb: 1000
