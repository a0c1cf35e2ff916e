"""Rule docs_tables: the README's and docs' result tables from this run (leadercells.reporting)."""
from wfutil import logged

from leadercells.core.io import atomic_write
from leadercells.reporting import tables_markdown

with logged(snakemake.log[0]):
    text = tables_markdown("results")
    print(text, flush=True)
    atomic_write(snakemake.output.tables, lambda tmp: open(tmp, "w").write(text))
