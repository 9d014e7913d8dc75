"""Plain JSON values from results: the one converter behind every ``to_dict``.

Results are dataclasses; their ``to_dict()`` is their JSON (CLI.md) in plain
Python types. :func:`to_plain` makes that conversion once for the package, and
:class:`PlainFields` gives a dataclass a ``to_dict`` built from it.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

__all__ = ["to_plain", "PlainFields", "json_vector", "json_default", "json_text", "text_of", "text_html"]


def to_plain(x: Any) -> Any:
    """``x`` as JSON-ready Python values: arrays and tuples to lists, numpy
    scalars to ``bool``/``int``/``float``, non-finite floats to None, mapping
    keys to ``str``, a dataclass through its ``to_dict()``; anything else as is.

    >>> to_plain({"a": np.array([1.0, np.inf]), 2: (np.int64(3), np.bool_(True))})
    {'a': [1.0, None], '2': [3, True]}
    """
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        return x.to_dict()  # type: ignore[attr-defined]
    if isinstance(x, np.ndarray):
        return to_plain(x.tolist())
    if isinstance(x, (list, tuple)):
        return [to_plain(v) for v in x]
    if isinstance(x, dict):
        return {str(k): to_plain(v) for k, v in x.items()}
    if isinstance(x, (np.bool_, bool)):
        return bool(x)
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, (np.floating, float)):
        f = float(x)
        return f if math.isfinite(f) else None
    return x


class PlainFields:
    """Mixin for result dataclasses: ``to_dict()`` = every field through :func:`to_plain`."""

    def to_dict(self) -> dict:
        """JSON-ready plain Python types (lists, floats, ints, bools, strings, None)."""
        return {f.name: to_plain(getattr(self, f.name))
                for f in dataclasses.fields(self)}  # type: ignore[arg-type]


def json_vector(v) -> list:
    """A vector for JSON: entries at round-off relative to its largest entry
    (:data:`mobility.tolerances.ROUNDOFF`) written as 0, so 1e-17 noise is not
    printed as a number.

    >>> json_vector([1.0, 1e-17, -0.5])
    [1.0, 0.0, -0.5]
    """
    from mobility.tolerances import is_negligible
    v = [float(x) for x in v]
    big = max((abs(x) for x in v), default=0.0)
    return [0.0 if is_negligible(x, big) else x for x in v]


def json_default(x: Any) -> Any:
    """The ``default=`` of ``json.dumps`` for results (what ``--json`` prints):
    :func:`to_plain` of what JSON cannot write; TypeError for anything else.

    >>> import json
    >>> json.dumps({"q": np.array([1.5, 2.0])}, default=json_default)
    '{"q": [1.5, 2.0]}'
    """
    plain = to_plain(x)
    if plain is x:
        raise TypeError(f"not JSON serialisable: {type(x).__name__}")
    return plain


_SCALARS = (str, int, float, bool, type(None))
_SCALAR_TYPES = frozenset(_SCALARS)  # their exact types: a list's types are read in C (map, set)


def json_text(obj: Any, indent: int = 2) -> str:
    """Strict JSON (``allow_nan=False``, :func:`json_default` for what JSON cannot
    write) laid out like ``json.dumps(obj, indent=indent)`` except that a list of
    numbers or strings is written on one line, so a matrix reads a row a line.

    Every leaf is written by the standard library's C encoder: ``json.dumps`` with
    ``indent`` runs its pure-Python encoder, 5× slower (the 27 MB of a 300-finger
    hand's ``mobility grasp --json``: 1.5 s against 0.3 s). The values are those of
    ``json.dumps``; only the white space differs.

    >>> print(json_text({"G": np.eye(2), "name": "a", "none": [], "rows": [{"k": 1}]}))
    {
      "G": [
        [1.0, 0.0],
        [0.0, 1.0]
      ],
      "name": "a",
      "none": [],
      "rows": [
        {
          "k": 1
        }
      ]
    }
    """
    import json

    enc = json.JSONEncoder(default=json_default, allow_nan=False, separators=(", ", ": ")).encode
    out: list[str] = []

    def key(k) -> str:
        if isinstance(k, str):
            return enc(k)
        if k is None or isinstance(k, (bool, int, float)):  # json.dumps' own key rules
            return enc(enc(k))
        raise TypeError(f"keys must be str, int, float, bool or None, not {type(k).__name__}")

    def put(x, level: int) -> None:
        if isinstance(x, dict):
            if not x:
                out.append("{}")
                return
            pad = "\n" + " " * (indent * (level + 1))
            out.append("{")
            for i, (k, v) in enumerate(x.items()):
                out.append(("," if i else "") + pad + key(k) + ": ")
                put(v, level + 1)
            out.append("\n" + " " * (indent * level) + "}")
        elif isinstance(x, (list, tuple)):
            if _SCALAR_TYPES.issuperset(map(type, x)) or all(isinstance(v, _SCALARS) for v in x):
                out.append(enc(x))
                return
            pad = "\n" + " " * (indent * (level + 1))
            out.append("[")
            for i, v in enumerate(x):
                out.append(("," if i else "") + pad)
                put(v, level + 1)
            out.append("\n" + " " * (indent * level) + "]")
        elif isinstance(x, _SCALARS):
            out.append(enc(x))
        else:
            put(json_default(x), level)

    put(obj, 0)
    return "".join(out)


def text_of(s: str) -> str:
    """A string that can be written as UTF-8: a file name's undecodable bytes
    (kept by Python as lone surrogates, ``surrogateescape``) shown as ``\\xNN``.

    >>> text_of("bad\\udcff.yaml")
    'bad\\\\xff.yaml'
    """
    return s.encode("utf-8", "surrogateescape").decode("utf-8", "backslashreplace")


def text_html(text: str) -> str:
    """A text report as HTML: one ``<pre>`` block, every ``<``, ``>``, ``&`` and
    quote of the text escaped (a name from a file such as ``</pre><script>``
    stays text), undecodable file-name bytes as ``\\xNN`` (:func:`text_of`).
    The report pages and the results' notebook display (``_repr_html_``) use it.

    >>> text_html("joint '<b>' & co")
    '<pre>joint &#x27;&lt;b&gt;&#x27; &amp; co</pre>'
    """
    import html

    return f"<pre>{html.escape(text_of(text))}</pre>"
