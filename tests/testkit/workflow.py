"""The workflow's runners for the tests that start Snakemake: a working directory laid out like the
checkout's, the checkout's Snakefile run there, the dry run's job table, and the tiny configs
(tests/data/tiny_config.yaml, tests/data/tiny_search.yaml) merged into the shipped one."""

from __future__ import annotations

import copy
import re
import shutil
import subprocess
import sys
from pathlib import Path

import yaml

from testkit import DATA, ROOT

TINY = DATA / "tiny_config.yaml"
SEARCH = DATA / "tiny_search.yaml"


def workdir(tmp_path: Path, config: dict | None = None) -> Path:
    """A fresh working directory laid out like the checkout's: config/config.yaml (the default or
    `config`) and every other config/*.yaml of the checkout (the overlays the config names:
    reference, calibrated, the calibrations' starts, the finger extension...), no results/. Runs there neither see nor touch the checkout's own results/ and .snakemake/."""
    work = tmp_path / "work"
    (work / "config").mkdir(parents=True)
    for path in sorted((ROOT / "config").glob("*.yaml")):
        if path.name != "config.yaml":
            shutil.copy(path, work / "config" / path.name)
    if config is None:
        shutil.copy(ROOT / "config" / "config.yaml", work / "config" / "config.yaml")
    else:
        (work / "config" / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
    return work


def snakemake(work: Path, *args, timeout=300):
    """The checkout's Snakefile run in `work`."""
    cmd = [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile"),
           "--directory", str(work), *args]
    return subprocess.run(cmd, cwd=work, capture_output=True, text=True, timeout=timeout)


def planned_jobs(output: str) -> dict[str, int]:
    """The 'Job stats' table of a dry run: rule -> job count."""
    table = output.split("Job stats:", 1)[1]
    counts = {}
    for line in table.splitlines()[3:]:
        m = re.match(r"^(\w+)\s+(\d+)$", line.strip())
        if not m:
            break
        counts[m.group(1)] = int(m.group(2))
    return counts


def simulate_jobs(counts: dict[str, int]) -> int:
    """Jobs of the simulate rules (one rule per seed tuple, simulate_<first>_<last>; one job per
    grid point, all its seeds)."""
    return sum(v for k, v in counts.items() if re.fullmatch(r"simulate_\d+(_\d+)?", k))


def merge_config(base: dict, over: dict) -> dict:
    """`over` merged into a copy of `base` key by key (nested mappings merged, the rest replaced),
    as Snakemake merges a --configfile."""
    out = copy.deepcopy(base)
    for k, v in over.items():
        out[k] = merge_config(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def tiny_config() -> dict:
    """config/config.yaml with tests/data/tiny_config.yaml merged in, experiments replaced."""
    base = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    tiny = yaml.safe_load(TINY.read_text())
    merged = merge_config({k: v for k, v in base.items() if k != "experiments"}, tiny)
    merged["experiments"] = tiny["experiments"]
    return merged


def tiny_search_config() -> dict:
    """tiny_config() with tests/data/tiny_search.yaml merged in; its ranges and parameters
    replace the default ones whole."""
    cfg = tiny_config()
    search = yaml.safe_load(SEARCH.read_text())
    for key, block in search.items():
        cfg[key] = merge_config(cfg[key], block)
    cfg["sensitivity"]["ranges"] = search["sensitivity"]["ranges"]
    cfg["calibration"]["parameters"] = search["calibration"]["parameters"]
    cfg["calibration"]["loss"]["claims"] = search["calibration"]["loss"]["claims"]
    cfg["calibration"].pop("start", None)         # from Table 2 (the start is unit-tested)
    cfg["calibration"].pop("first_seed", None)    # from the search range's first seed,
    cfg["calibration"]["race"].pop("first_seed", None)   # the race right after
    return cfg


def is_png(path: Path) -> bool:
    """A PNG file of more than a kilobyte."""
    return path.stat().st_size > 1000 and path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
