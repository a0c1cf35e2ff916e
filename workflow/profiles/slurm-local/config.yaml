# The one-node cluster of tools/slurm-local.sh (no accounting database, no accounts), used
# together with the workflow's SLURM profile (docs/cluster.md, "Cluster"):
#   tools/slurm-local.sh start
#   snakemake --profile workflow/profiles/slurm-local --workflow-profile workflow/profiles/slurm
# A real site sets its own: slurm_account / slurm_partition (default-resources), and the status
# command only where its sacct has no data.
slurm-status-command: squeue     # sacct has nothing to read without slurmdbd
slurm-no-account: true           # no sacctmgr accounts on this cluster
slurm-init-seconds-before-status-checks: 5   # the first status check 5 s after submission, not 40
