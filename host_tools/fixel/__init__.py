"""fixel host tools: convert glTF models into firmware assets, inspect them, stream frames."""

__version__ = "0.1.0"
