"""gasviz: scenes of a hard-disc gas, recorded for the rerun viewer."""


def __getattr__(name):
    # The version is read when asked for, not on import: importing importlib.metadata takes tens of
    # milliseconds, before the command line's entry point can turn an interrupt into one line.
    if name != "__version__":
        raise AttributeError(f"module 'gasviz' has no attribute {name!r}")
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("gasviz")  # the engine's, `sim.__version__`: one distribution
    except PackageNotFoundError:  # a source tree used without installing it
        return "unknown"
