"""The config layer: the model's parameters (``params``: load, parse, resolve per substrate), the
named parameter sets, and the checks every config block shares (``checks``). Imports only
``leadercells.errors``."""
