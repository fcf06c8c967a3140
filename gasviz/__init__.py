"""gasviz: scenes of a hard-disc gas, recorded for the rerun viewer."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("gasviz")  # the engine's, `sim.__version__`: one distribution
except PackageNotFoundError:  # a source tree used without installing it
    __version__ = "unknown"
