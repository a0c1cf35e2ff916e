# Local runs: snakemake --profile workflow/profiles/default  (docs/workflow.md)
cores: 2
keep-going: false
rerun-incomplete: true
printshellcmds: true
