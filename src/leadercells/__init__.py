"""leadercells: particle model of leader cells in expanding epithelial monolayers.

    import leadercells as lc
    ds = lc.simulate(substrate="33kPa", seed=3, hours=20.0)   # xarray.Dataset (docs/netcdf.md)
"""

__version__ = "0.1.0"

from . import io  # noqa: E402
from .params import ConfigError, Params, load_config, parse_set, resolve_params  # noqa: E402
from .simulate import NumericalInstability, simulate  # noqa: E402

__all__ = ["ConfigError", "NumericalInstability", "Params", "io", "load_config", "parse_set",
           "resolve_params", "simulate", "__version__"]
