"""Numeric literals as written in a file: floats for computing, rationals for exact rank.

A number may be a YAML number or a string holding a rational (``"1/3"``) or an
arithmetic expression of ``pi``, ``sqrt``, ``sin``, ``cos``, ``tan``, ``atan``,
``atan2`` and ``deg`` (degrees to radians). Each number is kept twice:

- as a ``float`` for floating-point analysis;
- as a :class:`fractions.Fraction` for exact rank: YAML numbers at their
  shortest decimal value (``0.1`` is ``1/10``, not the binary double), rationals
  and arithmetic of them exactly. An expression with an irrational value is
  rounded to its float's decimal value and flagged ``exact=False``.

Nothing here evaluates arbitrary code: expressions are parsed with :mod:`ast`
and only the names above and ``+ - * / **`` are allowed.

Examples
--------
>>> parse_number("1/3")
Number(value=0.3333333333333333, q=Fraction(1, 3), exact=True)
>>> parse_number(0.1).q
Fraction(1, 10)
>>> parse_number("sqrt(3)/2").exact
False
"""
from __future__ import annotations

import ast
import math
from dataclasses import dataclass
from fractions import Fraction

__all__ = ["Number", "parse_number", "NumberError"]


class NumberError(ValueError):
    """Raised with a short description of what was found instead of a number."""


@dataclass(frozen=True)
class Number:
    """A number from a file: its float ``value``, its rational ``q``, and
    whether ``q`` is the number exactly (``exact``)."""

    value: float
    q: Fraction
    exact: bool


_FUNCS = {
    "sqrt": math.sqrt,
    "sin": math.sin,
    "cos": math.cos,
    "tan": math.tan,
    "atan": math.atan,
    "atan2": math.atan2,
    "deg": math.radians,
}
_CONSTS = {"pi": math.pi}
RESERVED_NAMES = frozenset(_FUNCS) | frozenset(_CONSTS)  # no parameter may take these names
__all__ += ["RESERVED_NAMES"]


def _float_to_q(x: float) -> Fraction:
    # repr gives the shortest decimal that round-trips: what the user typed.
    return Fraction(repr(float(x)))


def _eval(node, names=None):
    """Evaluate an expression node to a Fraction (exact) or a float (rounded);
    ``names`` binds parameter names (a file's ``params``) to Numbers."""
    if isinstance(node, ast.Expression):
        return _eval(node.body, names)
    if isinstance(node, ast.Constant):
        if isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
            raise NumberError(f"the constant {node.value!r}")
        if isinstance(node.value, int):
            return Fraction(node.value)
        return _float_to_q(node.value)
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.UAdd, ast.USub)):
        v = _eval(node.operand, names)
        return -v if isinstance(node.op, ast.USub) else v
    if isinstance(node, ast.BinOp) and isinstance(
        node.op, (ast.Add, ast.Sub, ast.Mult, ast.Div, ast.Pow)
    ):
        a, b = _eval(node.left, names), _eval(node.right, names)
        if isinstance(node.op, ast.Add):
            return a + b
        if isinstance(node.op, ast.Sub):
            return a - b
        if isinstance(node.op, ast.Mult):
            return a * b
        if isinstance(node.op, ast.Div):
            if b == 0:
                raise NumberError("a division by zero")
            return a / b
        if isinstance(b, Fraction) and b.denominator == 1 and abs(b) <= 64:
            if a == 0 and b < 0:
                raise NumberError("a division by zero")
            return a ** int(b)
        return float(a) ** float(b)
    if isinstance(node, ast.Name) and node.id in _CONSTS:
        return _CONSTS[node.id]
    if isinstance(node, ast.Name) and names and node.id in names:  # params: (docs/format.md)
        n = names[node.id]
        # exact only while small: a chain of params squaring each other cannot grow without bound
        small = max(n.q.numerator.bit_length(), n.q.denominator.bit_length()) <= 4096
        return n.q if n.exact and small else n.value
    if (
        isinstance(node, ast.Call)
        and isinstance(node.func, ast.Name)
        and node.func.id in _FUNCS
        and not node.keywords
    ):
        args = [float(_eval(a, names)) for a in node.args]
        try:
            return float(_FUNCS[node.func.id](*args))
        except (TypeError, ValueError) as exc:
            raise NumberError(f"{node.func.id}() of {args}: {exc}") from None
    raise NumberError("an expression with something other than numbers, + - * / **, "
                      "pi, sqrt, sin, cos, tan, atan, atan2, deg"
                      + (", " + ", ".join(list(names)[:12]) + (", …" if len(names) > 12 else "")
                         if names else ""))


def parse_number(x, names: dict | None = None) -> Number:
    """Read one number from a file value.

    Parameters
    ----------
    x : int, float or str
        A YAML number, a rational ``"p/q"`` or an expression string.
    names : dict of str to Number, optional
        Parameter names an expression may use (a file's ``params``), e.g.
        ``parse_number("L/2", {"L": parse_number(3)}).q == Fraction(3, 2)``.

    Returns
    -------
    Number

    Raises
    ------
    NumberError
        When ``x`` is not a finite number (booleans, None, lists, ``.nan``,
        ``.inf``, unknown names, syntax errors). The message says what was found.
    """
    if isinstance(x, bool) or x is None:
        raise NumberError(repr(x))
    if isinstance(x, int):
        return Number(float(x), Fraction(x), True)
    if isinstance(x, float):
        if not math.isfinite(x):
            raise NumberError(repr(x))
        return Number(x, _float_to_q(x), True)
    if isinstance(x, str):
        text = x.strip()
        if not text or len(text) > 200:
            raise NumberError(repr(x))
        try:
            tree = ast.parse(text, mode="eval")
        except SyntaxError:
            raise NumberError(repr(x)) from None
        try:
            v = _eval(tree, names)
        except (OverflowError, ZeroDivisionError):
            raise NumberError(f"{x!r} (overflow)") from None
        except NumberError as exc:
            raise NumberError(f"{x!r} ({exc})") from None
        if isinstance(v, Fraction):
            f = float(v)
            if not math.isfinite(f):
                raise NumberError(repr(x))
            return Number(f, v, True)
        if not math.isfinite(v):
            raise NumberError(repr(x))
        return Number(v, _float_to_q(v), False)
    raise NumberError(f"{type(x).__name__} {x!r}")
