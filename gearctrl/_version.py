"""The version of gearctrl."""

__all__ = ["__version__"]

__version__ = "0.6.1"
