"""Rule fingers_run: one 24 h run of a parameter set (Table 2, the calibrated set, the parent
model), recorded every 0.5 h and at the PIV frames of 16 and 24 h, written whole or not at all."""
import yaml
from wfutil import logged

import leadercells as lc
from leadercells.config.parameter_sets import parameter_set
from leadercells.core.command import is_machine_attr, run_file

with logged(snakemake.log[0]):
    config, wc = snakemake.config, snakemake.wildcards
    hours = float(snakemake.params.hours)
    if wc.fset == "calibrated":
        with open(snakemake.params.calibrated) as fh:
            overrides = dict(yaml.safe_load(fh)["substrates"][wc.substrate])
    elif wc.fset == "parent":
        overrides = parameter_set(config, "parent", wc.substrate)
    else:
        overrides = {}
    piv = float(config["analysis"]["piv_interval"])
    dt = float(lc.resolve_params(config, wc.substrate, overrides).dt)
    wanted = {0.5 * k for k in range(int(hours / 0.5) + 1)}
    for t in (16.0, hours):            # the PIV pairs around t (piv_frames), inside the record
        wanted |= {t - 0.5 * piv, t + 0.5 * piv} if t + 0.5 * piv <= hours else {t - piv, t}
    times = sorted({round(t / dt) * dt for t in wanted if 0 <= t <= hours})
    print(f"{wc.fset} {wc.substrate} seed {wc.seed}: overrides {overrides}", flush=True)
    ds = lc.simulate(substrate=wc.substrate, seed=int(wc.seed), hours=hours, config=config,
                     overrides=overrides, record=times)
    print("timing: " + ", ".join(f"{k} {v:.4g}" for k, v in ds.attrs.items() if is_machine_attr(k)))
    lc.io.write_dataset(run_file(ds), snakemake.output.run)
