"""The package version (written in the run files by leadercells.core.record)."""

__version__ = "0.1.0"
