# SLURM clusters: pip install snakemake-executor-plugin-slurm, then
#   snakemake --profile workflow/profiles/slurm
# Set slurm_account / slurm_partition for your site (docs/workflow.md). One simulation is one
# single-core job; runtime in minutes, memory in MB.
executor: slurm
jobs: 100
latency-wait: 60
rerun-incomplete: true
printshellcmds: true
keep-going: true
default-resources:
  runtime: 30
  mem_mb: 2000
  # slurm_account: "my_account"
  # slurm_partition: "my_partition"
set-resources:
  simulate:
    runtime: 120
    mem_mb: 4000
