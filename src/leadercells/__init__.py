"""leadercells: particle model of leader cells in expanding epithelial monolayers."""

__version__ = "0.1.0"
