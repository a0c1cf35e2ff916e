"""leadercells: particle model of leader cells in expanding epithelial monolayers.

    import leadercells as lc
    ds = lc.simulate(substrate="33kPa", seed=3, hours=20.0)   # xarray.Dataset (docs/netcdf.md)

`import leadercells` loads numpy and PyYAML only: the simulator (scipy) loads at the first
`lc.simulate(...)`, the run files (xarray, pandas) with `lc.io` or the first Dataset, the
measurements with `leadercells.measure`.
"""

# the studies' derived experiment blocks, registered with planning (leadercells.blocks)
from . import blocks  # noqa: F401
from .config.params import Params, load_config, parse_set, resolve_params
from .core.simulate import simulate
from .errors import ConfigError, NumericalInstability, RunFileError
from .version import __version__

__all__ = ["ConfigError", "NumericalInstability", "Params", "RunFileError", "io", "load_config",
           "parse_set", "resolve_params", "restart", "simulate", "__version__"]


def __getattr__(name):
    """`io` (xarray, pandas) and `restart` (scipy) are imported on first use (PEP 562)."""
    import importlib

    if name == "io":
        return importlib.import_module(".core.io", __name__)
    if name == "restart":
        return importlib.import_module(".core.restart", __name__).restart
    raise AttributeError(f"module 'leadercells' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | {"io", "restart"})
