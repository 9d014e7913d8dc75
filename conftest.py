"""Root test configuration: the package's docstring examples run as tests
(``--doctest-modules`` over ``mobility/``, pyproject ``[tool.pytest.ini_options]``).

Modules that import an optional heavy library at import time are skipped from
doctest collection when that library is missing, instead of failing collection.
"""
import importlib.util

collect_ignore_glob = ["tools/*", "benchmarks/*", "mechanisms/*"]

# module (relative to this folder) -> the library it imports at module level
_NEEDS = {
    "mobility/geometry/fcl_adapter.py": "fcl",
    "mobility/geometry/detect.py": "fcl",
}
for _path, _lib in _NEEDS.items():
    if importlib.util.find_spec(_lib) is None:
        collect_ignore_glob.append(_path)
