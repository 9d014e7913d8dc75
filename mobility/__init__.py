"""mobility: how a mechanism or a grasp can move, and why.

The data path reads one way::

    file --load/validate--> Model --assemble--> constraint and grasp matrices
         --analyse--> results --render--> text / JSON

>>> import mobility
>>> model = mobility.load_model(mobility.catalog_path("four_bar_spatial_parallel"))
>>> result = mobility.analyze(model)
>>> result.count, result.rank, result.dependent, result.mobility
(-2, 17, 3, 1)
>>> result
MobilityResult('Four-bar linkage with parallel axes, counted in space', spatial, count=-2, rank=17, dependent=3, mobility=1, idle=0)
>>> mobility.analyze(str(mobility.catalog_path("four_bar_spatial_parallel"))).mobility  # or a path
1
>>> print(result)  # doctest: +ELLIPSIS
Four-bar linkage with parallel axes, counted in space
  spatial; 4 bodies (3 moving), 4 joints, 0 contacts
...
>>> "analyze" in dir(mobility)
True
"""
__version__ = "0.1.0"

_LAZY = {
    "InputError": ("mobility.errors", "InputError"),
    "load_model": ("mobility.format", "load_model"),
    "loads_model": ("mobility.format", "loads_model"),
    "analyze": ("mobility.mechanism.analysis", "analyze"),
    "analyze_grasp": ("mobility.grasp", "analyze_grasp"),
    "ArgumentError": ("mobility.errors", "ArgumentError"),
    "catalog_path": ("mobility.check", "catalog_path"),
    "catalog_files": ("mobility.check", "catalog_files"),
    "batch": ("mobility.parallel", "batch"),
    "sweep": ("mobility.sweeps", "sweep"),
}

__all__ = sorted(_LAZY)


def __getattr__(name):
    # Lazy so that `import mobility.errors` stays cheap and the CLI starts fast.
    try:
        module, attr = _LAZY[name]
    except KeyError:
        raise AttributeError(f"module 'mobility' has no attribute {name!r}") from None
    import importlib

    return getattr(importlib.import_module(module), attr)


def __dir__():
    # The lazy names are public: list them (tab completion, help()).
    return sorted(set(globals()) | set(_LAZY))
