#!/usr/bin/env bash
# Usage: tools/number-check.sh COMMIT OUTDIR
# Runs, from a clean clone of COMMIT (PYTHONPATH=<clone>/src, the installed environment's packages),
# the default pipeline, a short calibration and a short sensitivity screen (both fixed here, so
# that a change of the shipped calibration/sensitivity blocks does not move them), and writes
# OUTDIR/hashes.txt: sha256 of every summary/stats/claims/evidence/events/table1 CSV, the short
# calibration's trials.csv (without its wall_s column), the screen's indices.csv, and the data of one
# grid run's netCDF file (xarray, provenance attributes aside) plus its bytes; then the same two
# hashes of every run file (OUTDIR/runs.txt) and the bytes of every CSV under results (csvs.txt).
# Compare two commits: diff OUT1/hashes.txt OUT2/hashes.txt
set -euo pipefail
commit=$1; out=$(realpath -m "$2"); repo=$(git -C "$(dirname "$0")/.." rev-parse --show-toplevel)
rm -rf "$out"; mkdir -p "$out"
git clone -q "$repo" "$out/clone"; git -C "$out/clone" checkout -q "$commit"
cd "$out/clone"; export PYTHONPATH="$out/clone/src"
python - <<'PY'
import yaml
p = "config/config.yaml"; c = yaml.safe_load(open(p))
old_loss = c["calibration"]["loss"]
c["calibration"] = {
    "seeds": 2, "hours": 16.0, "trials": 3, "workers": 1, "threads": 2, "sampler": "cmaes",
    "objective": "held", "cma_sigma": 0.2624, "sampler_seed": 0,
    "storage": "results/calibration/study.journal", "study_name": "calibration",
    "set": {"dt": "1/24", "border_interval": 2, "density_interval": 8},
    "stages": [{"name": "counts", "parameters": ["T0"], "trials": 1},
               {"name": "border", "parameters": ["Fmax", "Fcable"], "trials": 2}],
    "race": {"keep": [1], "seeds": [3]},
    "scenes": {"substrates": {"substrate": ["9.4kPa", "21kPa", "33kPa"]},
               "fmax": {"substrate": "33kPa", "grid": {"Fmax": [1600.0, 2500.0]}}},
    "parameters": {k: {"factor": [0.25, 4.0], "per_substrate": True} for k in ("Fmax", "Fcable", "T0")},
    "loss": {"alpha": 0.05, "cap": 1.0, "floor": 10.0, "tolerance": 1.0, "distance_weight": 0.5},
    "constraints": {"min_fingers": 1.0, "max_off_sheet_pct": 2.0, "max_psi6": 0.1, "max_facet": 0.06,
                    "area_range": [1.3, 3.5]},
}
# the same five claim parts in either form: names of leadercells.claims.definitions (loss.claims)
# or, before the parts were defined once, the specs of loss.margins
parts = ["claim1_top", "claim1_similar", "claim3_piv", "claim5_area", "claim5_flat"]
if "margins" in old_loss:
    c["calibration"]["loss"]["margins"] = {k: old_loss["margins"][k] for k in parts}
else:
    c["calibration"]["loss"]["claims"] = parts
s = c["sensitivity"]
s.update({"trajectories": 2, "levels": 4, "chunks": 2, "hours": 16.0, "bootstrap": 50,
          "substrates": ["21kPa"],
          "ranges": {k: s["ranges"][k] for k in ("Fmax", "Fcable", "T0")}})
yaml.safe_dump(c, open(p, "w"), sort_keys=False)
PY
( time snakemake --cores 2 ) > "$out/default.log" 2>&1
( time snakemake --cores 2 results/calibration/trials.csv ) > "$out/calibration.log" 2>&1
( time snakemake --cores 2 results/sensitivity/indices.csv ) > "$out/sensitivity.log" 2>&1
python - "$out" <<'PY'
import glob, hashlib, io, sys
import pandas as pd, xarray as xr
out = sys.argv[1]
h = lambda b: hashlib.sha256(b).hexdigest()[:16]
lines = []
names = ("summary.csv", "stats.csv", "claims.csv", "evidence.csv", "events.csv", "table1.csv")
for f in sorted(glob.glob("results/**/*.csv", recursive=True)):
    if f.split("/")[-1] in names:
        lines.append(f"{h(open(f, 'rb').read())}  {f}")
t = pd.read_csv("results/calibration/trials.csv").drop(columns=["wall_s", "n_simulated"], errors="ignore")
lines.append(f"{h(t.to_csv(index=False).encode())}  results/calibration/trials.csv (without wall_s, n_simulated)")
f = "results/sensitivity/indices.csv"
lines.append(f"{h(open(f, 'rb').read())}  {f}")
nc = sorted(glob.glob("results/fmax_sweep/runs/*.nc"))[0]
ds = xr.open_dataset(nc).load()
attrs = {k: v for k, v in ds.attrs.items() if k not in ("commit", "version", "created", "command")}
data = b"".join(ds[v].values.tobytes() + repr(ds[v].attrs).encode() for v in sorted(ds.variables))
lines.append(f"{h(data + repr(sorted(attrs.items())).encode())}  {nc} (data and attributes, provenance aside)")
lines.append(f"{h(open(nc, 'rb').read())}  {nc} (bytes)")
lines.append("# dropped attrs: " + ", ".join(k for k in ds.attrs if k not in attrs))
# every run file and every other CSV, one line each (runs.txt, csvs.txt), and their digests here
runs, datas, raw = sorted(glob.glob("results/**/runs/*.nc", recursive=True)), [], []
for f in runs:
    d = xr.open_dataset(f).load()
    a = {k: v for k, v in d.attrs.items() if k not in ("commit", "version", "created", "command")}
    dh = h(b"".join(d[v].values.tobytes() + repr(d[v].attrs).encode() for v in sorted(d.variables))
           + repr(sorted(a.items())).encode())
    datas.append(f"{dh}  {f} (data and attributes, provenance aside)")
    raw.append(f"{h(open(f, 'rb').read())}  {f} (bytes)")
open(f"{out}/runs.txt", "w").write("\n".join(datas + raw) + "\n")
lines.append(f"{h(chr(10).join(datas).encode())}  all {len(runs)} run files (data and attributes)")
lines.append(f"{h(chr(10).join(raw).encode())}  all {len(runs)} run files (bytes)")
csvs = [f"{h(open(f, 'rb').read())}  {f}" for f in sorted(glob.glob("results/**/*.csv", recursive=True))]
open(f"{out}/csvs.txt", "w").write("\n".join(csvs) + "\n")
open(f"{out}/hashes.txt", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
