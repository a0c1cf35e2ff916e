"""Planning: fan the config's experiment blocks out into runs (``experiments``), check them
(``validation``), and the seed ranges of the studies (``seeds``). Never imports a study: a study's
derived blocks are registered with ``experiments.register_blocks`` (``leadercells.blocks``)."""
