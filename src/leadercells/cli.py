"""Command line: `leadercells simulate --substrate 33kPa --seed 3 --out run.nc`."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .params import ConfigError, load_config, parse_number, parse_set, resolve_params


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="leadercells", description=__doc__)
    sub = ap.add_subparsers(dest="command", required=True)
    s = sub.add_parser(
        "simulate", help="run one monolayer simulation and write it as netCDF",
        description="Run one simulation of the particle model (docs/model.md) and write it "
                    "whole or not at all (temporary file, then rename). Progress on stderr.")
    s.add_argument("--substrate", required=True,
                   help="substrate block of the config: 9.4kPa, 21kPa or 33kPa by default")
    s.add_argument("--seed", type=int, required=True, help="random seed (integer >= 0)")
    s.add_argument("--out", required=True, help="output netCDF path (docs/netcdf.md)")
    s.add_argument("--config", default=None,
                   help="YAML config, e.g. config/config.yaml of the checkout (default: the "
                        "parameters shipped with the package, equal to that file's model, "
                        "substrates and analysis blocks)")
    s.add_argument("--hours", default="20",
                   help="simulated time in h, a number or a fraction 'a/b' (default 20)")
    s.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a model parameter or knob, e.g. --set Fmax=2100 "
                        "--set dt=1/24 --set integrator=euler_maruyama (repeatable; values parsed "
                        "as YAML scalars and type-checked; numbers may be fractions 'a/b')")
    s.add_argument("--record", default="full",
                   help="'full' (frames every record_interval) or comma-separated frame times "
                        "in h, e.g. 0,15.8333333333,16")
    s.add_argument("--stream", type=int, default=0,
                   help="extra random-stream index (an experiment's place); default 0")
    s.add_argument("--quiet", action="store_true", help="no progress bar")
    return ap


def _record(text: str):
    if text == "full":
        return "full"
    return [parse_number(t.strip(), "--record") for t in text.split(",") if t.strip()]


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    from . import io
    from .simulate import NumericalInstability, simulate

    try:
        if args.seed < 0:
            raise ConfigError(f"--seed: expected an integer >= 0, got {args.seed}")
        out = Path(args.out)
        if out.exists() and out.is_dir():
            raise ConfigError(f"--out: expected a file path, got the directory {str(out)!r}")
        cfg = load_config(args.config)
        overrides = parse_set(args.overrides)
        params = resolve_params(cfg, args.substrate, overrides)
        record = _record(args.record)
        hours = parse_number(args.hours, "--hours")
        ds = simulate(substrate=args.substrate, seed=args.seed, hours=hours,
                      record=record, stream=args.stream, progress=not args.quiet, params=params)
    except ConfigError as exc:
        print(f"leadercells: error: {exc}", file=sys.stderr)
        return 2
    except NumericalInstability as exc:
        print(f"leadercells: numerical instability: {exc}", file=sys.stderr)
        return 3
    io.write_dataset(ds, out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
