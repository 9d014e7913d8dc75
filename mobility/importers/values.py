"""Joint values given to a model file: ``--q NAME=VALUE`` on the command line
and ``q: {name: value}`` under ``robot:``, checked in one place for every reader
(DH chains, URDF, MJCF).

A value is a number or an expression (:mod:`mobility.literals`), finite and
of magnitude at most ``MAGNITUDE_LIMIT``; a name must be a joint the reader
can set (its ``settable`` names), and a joint whose value another one
determines (a URDF ``mimic`` follower) is refused saying which.

>>> parse_q_options(["finger=0.5", "wrist = pi/4"])
{'finger': '0.5', 'wrist': 'pi/4'}
>>> joint_values({"wrist": "pi/4"}, ["wrist"], "arm.urdf", "a revolute joint")
{'wrist': 0.7853981633974483}
>>> joint_values({"elbow": 1}, ["wrist"], "arm.urdf", "a revolute joint")
Traceback (most recent call last):
...
mobility.errors.InputError: arm.urdf: q.elbow: expected the name of a revolute joint of the model: wrist, found 'elbow'
"""
from __future__ import annotations

from typing import Iterable, Mapping

from mobility.errors import InputError, describe, warn
from mobility.literals import MAGNITUDE_LIMIT, NumberError, check_magnitude, parse_number

__all__ = ["parse_q_options", "joint_values", "joint_value", "outside_limits", "limits_warning"]

NAMES_SHOWN = 300  # characters of the settable joints' names a refusal lists


def parse_q_options(items) -> dict:
    """``["a=0.1", "b=pi/2"]`` (``--q``) → ``{"a": "0.1", "b": "pi/2"}``."""
    out = {}
    for it in items or ():
        name, sep, value = str(it).partition("=")
        if not sep or not name.strip() or not value.strip():
            raise InputError("<command line>", "--q", "NAME=VALUE", repr(it))
        out[name.strip()] = value.strip()
    return out


def joint_value(value, file: str, place: str) -> float:
    """One joint value as written (a number or an expression) → float, refused
    (InputError at ``place``) unless finite and of magnitude at most
    ``MAGNITUDE_LIMIT``."""
    expected = f"a finite number of magnitude at most {MAGNITUDE_LIMIT:g}"
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise InputError(file, place, expected, describe(value))
    try:
        return check_magnitude(parse_number(value).value)
    except NumberError as exc:
        raise InputError(file, place, expected, str(exc)) from None


def joint_values(q: Mapping | None, settable: Iterable[str], file: str, kinds: str,
                 followers: Mapping[str, str] | None = None) -> dict[str, float]:
    """The values ``q`` (``{name: value as written}``) checked: each name one of
    ``settable`` (the joints ``kinds`` names, e.g. "a hinge or slide joint"; a
    refusal lists them) and not one of ``followers`` (``{name: why its value
    follows another's}``), each value :func:`joint_value`. Returns
    ``{name: float}``; refusals are placed at ``q.NAME``."""
    followers = followers or {}
    known = set(settable)
    free = [n for n in settable if n not in followers]  # the names a refusal lists
    out = {}
    for name, v in (q or {}).items():
        place = f"q.{name}"
        if name not in known:
            raise InputError(file, place, f"the name of {kinds} of the model: "
                             + (", ".join(map(str, free)) or "none")[:NAMES_SHOWN], repr(name))
        if name in followers:
            raise InputError(file, place, "a joint whose value no other joint sets", followers[name])
        out[name] = joint_value(v, file, place)
    return out


def outside_limits(v: float, lo, hi) -> bool:
    """``v`` outside [lo, hi] beyond round-off (a side None is open).

    >>> outside_limits(1.0 + 1e-15, 0.0, 1.0), outside_limits(-0.1, 0.0, None)
    (False, True)
    """
    return (lo is not None and v < lo - 1e-12 * max(1.0, abs(lo))) or (
        hi is not None and v > hi + 1e-12 * max(1.0, abs(hi)))


def limits_warning(file: str, values: Mapping, limits: Mapping, *, lead: str = "joint value",
                   what: str = "the limits", tail: str = "(analysed as given)") -> None:
    """One warning line naming the joints whose value lies outside their limits
    (``limits``: name -> (lower, upper), a side None open; a name without limits is
    not judged): what a URDF ``<limit>``, an MJCF ``range`` and ``close:`` warn.

    >>> import contextlib, io
    >>> err = io.StringIO()
    >>> with contextlib.redirect_stderr(err):
    ...     limits_warning("arm.urdf", {"a": 2.0, "b": 0.5}, {"a": (0.0, 1.0), "b": (0.0, 1.0)},
    ...                    what="the URDF <limit>")
    >>> print(err.getvalue().strip())
    mobility: warning: arm.urdf: joint value outside the URDF <limit>: a = 2 outside [0, 1] (analysed as given)
    """
    out = []
    for n, v in values.items():
        lo, hi = limits.get(n) or (None, None)
        if outside_limits(v, lo, hi):
            out.append(f"{n} = {v:.6g} outside [{'-inf' if lo is None else f'{lo:.6g}'}, "
                       f"{'inf' if hi is None else f'{hi:.6g}'}]")
    if out:
        warn(f"{file}: {lead}{'s' if len(out) > 1 else ''} outside {what}: " + "; ".join(out[:8])
             + (f" and {len(out) - 8} more" if len(out) > 8 else "") + f" {tail}")
