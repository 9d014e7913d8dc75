"""A world-coordinate document (a mapping, FORMAT.md) validated into a
:class:`~mobility.model.Model`, one check at a time (:func:`document_model`).

Every check of ``shared/spec/FORMAT.md`` is here; a document that breaks it
raises :class:`~mobility.errors.InputError` naming the file, the place
(``joints[3].axis``), what was expected and what was found, and nothing is
computed from it. The model budget (:data:`MAX_BODIES`, :data:`MAX_ITEMS`,
:data:`MAX_CONTACTS`) is checked here too.

Extensions beyond FORMAT.md (documented in ``docs/format.md``): numbers may be
rationals or expressions in strings (:mod:`mobility.literals`); top-level
``description`` and ``source``; joint type aliases ``weld``, ``ball``, ``hinge``,
``slider``; an optional ``point`` on ``fixed`` joints; ``limits: [lower, upper]``
on revolute and prismatic joints (what ``close:`` stops at); a ``ground`` body not
listed in ``bodies`` is added implicitly; names of joints and contacts default to
``J1, J2, …`` and ``c1, c2, …``.

>>> document_model({"bodies": ["ground", "a"], "joints": [{"type": "R", "bodies": ["a", "a"],
...                 "point": [0, 0, 0], "axis": [0, 0, 1]}]}, "<string>")
Traceback (most recent call last):
...
mobility.errors.InputError: <string>: joints[0].bodies: expected two different bodies, found ['a', 'a']
"""
from __future__ import annotations

import math
from fractions import Fraction
from pathlib import Path

import numpy as np

import mobility.contact_models as contact_models
from mobility.documents import collector_paused
from mobility.errors import FOUND_CHARS, InputError, bounded_message, describe, warn
from mobility.joints import JOINT_TYPES, canonical_type
from mobility.literals import MAGNITUDE_LIMIT, NumberError, check_magnitude, parse_number
from mobility.model import Body, Contact, Joint, Model, PendingContact
from mobility.screws import direction_scaled, frame_from_normal
from mobility.vectors import cross

__all__ = ["document_model", "MAX_BODIES", "MAX_ITEMS", "MAX_CONTACTS", "CONTACT_TOL"]

TOP_KEYS = {"name", "space", "ground", "bodies", "joints", "contacts", "object", "expect",
            "description", "source", "couplings", "params", "close", "joint_values"}
BODY_KEYS = {"name", "origin", "shape", "pose"}
JOINT_COMMON = {"name", "type", "bodies", "locked"}
LIMITED_TYPES = {"revolute", "prismatic"}  # the joints that may carry `limits` (those of joint_values)
CONTACT_KEYS = {"name", "model", "bodies", "point", "normal", "frame", "friction", "torsion"}
ORTHO_TOL = 1e-6
#: The contact tolerance relative to the scene scale for detected contacts and
#: closing (``--contact-tol``; None: :data:`mobility.geometry.resolve.DETECTION_TOL`).
CONTACT_TOL: float | None = None

#: The model budget (docs/format.md): bodies, and joints and contacts together.
#: Tree-like parts cost linear time (a star or a chain of 5,000 bodies, or 5,000
#: floating bodies, take seconds: docs/performance.md); beyond the budget the
#: reports (a motion or a dependency per freedom) grow past tens of megabytes.
MAX_BODIES = 10_000
MAX_ITEMS = 20_000
#: Contacts as written: a grasp's analysis (internal forces, closure LPs, ε,
#: their sentences) grows with about the cube of their number (a sphere held
#: by 1,000 hard fingers: 14 s CPU, 16 s wall on the shared 2-core machine,
#: 1.2 GB; docs/performance.md).
MAX_CONTACTS = 1000

_TINY = Fraction(1, 10**100)  # the smallest largest component a direction keeps as written (vector)


def document_model(doc: dict, file: str, base_dir=None, contact_tol: float | None = None) -> Model:
    """Validate a world-coordinate document already read (a mapping, FORMAT.md)
    into a Model: what :func:`mobility.format.load_model` does after reading
    (relative mesh paths against ``base_dir``, default the file's folder;
    ``contact_tol`` the touching tolerance of detected contacts and of ``close:``,
    relative to the scene size, default :data:`CONTACT_TOL`)."""
    v = _Validator(file, Path(base_dir) if base_dir is not None else Path(file).parent)
    if contact_tol is not None:
        v.contact_tol = contact_tol
    with collector_paused():  # a few objects a value, none garbage yet
        return v.model(doc)


#: The exact origin of a body written without one (immutable: shared by every such body).
_ZERO_Q = (Fraction(0),) * 3


def _found(x, whole: bool = False) -> str:
    """How a refusal words what it found (:func:`mobility.errors.describe`): a
    short field value as written (``'Q'``, ``[0, 0, 0]``), anything longer or
    a whole document by its kind and size only (``a string of 1,234
    characters``), never the file's content (docs/format.md, Refusals)."""
    return describe(x, whole)


def _key(k) -> str:
    """A mapping key for a place: as written when short, else described."""
    return str(k) if isinstance(k, str) and len(k) <= FOUND_CHARS and k.isprintable() else f"<{describe(k)}>"


class _Validator:
    """Turns a parsed document into a Model, one check at a time."""

    def __init__(self, file: str, base_dir: Path):
        self.file = file
        self.base_dir = base_dir
        self.inexact: list[str] = []
        self.dim = 3
        self.params: dict = {}  # name -> Number, from the top-level `params`
        self.contact_tol: float | None = CONTACT_TOL
        self.contact_scale: float | None = None  # the scene scale fixed by closing
        self._directions: dict = {}  # a direction of YAML numbers -> (floats, exact), see vector
        self._numbers: dict = {}  # (int or float, value) -> its Number (immutable; a file repeats its numbers)
        self.joint_limits: dict = {}  # joint -> (lower, upper), a side None when open (`limits`)

    def fail(self, place, expected, found):
        raise InputError(self.file, place, expected, found)

    # -- primitives -------------------------------------------------------

    def number(self, x, place, bounded=True):
        """One number; ``bounded`` numbers (lengths, coefficients) must also lie
        within :data:`mobility.literals.MAGNITUDE_LIMIT` in magnitude."""
        try:
            if type(x) is int or type(x) is float:  # a YAML number: read once per distinct value
                key = x if type(x) is int else (x, math.copysign(1.0, x))  # -0.0 apart from 0.0
                n = self._numbers.get(key)
                if n is None:
                    n = self._numbers[key] = parse_number(x)
            else:
                n = parse_number(x, self.params)
            if bounded:
                check_magnitude(n.value)
        except NumberError as exc:
            what = f"a finite number of magnitude at most {MAGNITUDE_LIMIT:g}" if bounded else "a finite number"
            reason = str(exc)
            if describe(x) != repr(x):  # a long string or a list: its kind, not its text
                reason = reason.replace(f"{type(x).__name__} {x!r}", describe(x)).replace(repr(x), describe(x))
            self.fail(place, what, bounded_message(reason))
        if not n.exact and n.sym is None:
            self.inexact.append(place)
        return n

    def vector(self, x, place, dim=None, nonzero=False, what=None, unit=False):
        """A point (each coordinate bounded) or, with ``nonzero``, a direction:
        any finite components, not all zero, returned rescaled by a power of two
        (:func:`mobility.screws.direction_scaled`) so that normalising it cannot
        overflow or underflow (``1e160 * a`` and ``1e-320 * a`` read as ``a``),
        and its exact components (divided by the largest one's magnitude when
        that is outside [1e-100, 1e100]: the same direction, so the same exact
        rank, with no huge or tiny rationals). With ``unit`` (a direction), the floats
        are normalised to length 1, once per distinct direction."""
        dim = dim or self.dim
        what = what or f"a list of {dim} finite numbers"
        if not isinstance(x, (list, tuple)) or len(x) != dim:
            self.fail(place, what, _found(x))
        key = None
        if nonzero and all(type(v) is int or type(v) is float for v in x):
            # a direction of YAML numbers: read once per distinct one (a file repeats its axes)
            key = (dim, unit) + tuple((v, type(v) is float and math.copysign(1.0, v) < 0) for v in x)  # -0.0 apart
            if key in self._directions:
                f, q = self._directions[key]
                return f.copy(), q
        nums = [self.number(v, f"{place}[{i}]", bounded=not nonzero) for i, v in enumerate(x)]
        f = np.array([n.value for n in nums], dtype=float)
        q = tuple(n.q if n.sym is None else n.sym for n in nums)  # exact: rational or algebraic
        if nonzero:
            u = direction_scaled(f)
            if u is None or all(v == 0 for v in q):
                self.fail(place, f"a nonzero {dim}-vector", _found(x))
            f = u
            big = max(abs(v) for v in q)
            if not _TINY <= big <= 10**100:  # exact too: largest component ±1
                q = tuple(v / big for v in q)
        if dim == 2:  # planar: embed at z = 0
            f = np.append(f, 0.0)
            q = q + (Fraction(0),)
        if unit:
            f = f / np.linalg.norm(f)
        if key is not None:
            self._directions[key] = (f.copy(), q)
        return f, q

    def name(self, x, place):
        if not isinstance(x, str) or not x.strip():
            self.fail(place, "a non-empty name (a string)", _found(x))
        return x

    def mapping(self, x, place, allowed, required=()):
        if not isinstance(x, dict):
            self.fail(place, "a mapping", _found(x))
        for k in x:
            if k not in allowed:
                self.fail(f"{place}.{_key(k)}" if place else _key(k),
                          "one of the keys " + ", ".join(sorted(allowed)),
                          f"the key {k!r}" if _found(k) == repr(k) else f"a key that is {_found(k)}")
        for k in required:
            if k not in x:
                self.fail(f"{place}.{k}" if place else k, "this key (required)", "nothing")
        return x

    def finite_values(self, x, place):
        """Every number inside ``x`` (an expect block) finite and within the bound."""
        stack = [(x, place)]
        while stack:
            v, where = stack.pop()
            if isinstance(v, dict):
                stack.extend((w, f"{where}.{k}") for k, w in v.items())
            elif isinstance(v, list):
                stack.extend((w, f"{where}[{i}]") for i, w in enumerate(v))
            elif isinstance(v, (int, float)) and not isinstance(v, bool):
                try:
                    check_magnitude(float(v))
                except (NumberError, OverflowError):
                    self.fail(where, f"a finite number of magnitude at most {MAGNITUDE_LIMIT:g}",
                              _found(v))

    def flag(self, x, place):
        if not isinstance(x, bool):
            self.fail(place, "true or false", _found(x))
        return x

    def frame(self, x, place):
        """A rotation matrix given by rows; returns (float R, exact columns)."""
        d = 2 if self.dim == 2 else 3
        if (not isinstance(x, (list, tuple)) or len(x) != d
                or not all(isinstance(r, (list, tuple)) and len(r) == d for r in x)):
            self.fail(place, f"a {d}x{d} matrix given by rows", _found(x))
        rows = [[self.number(v, f"{place}[{i}][{j}]") for j, v in enumerate(r)] for i, r in enumerate(x)]
        R = np.array([[n.value for n in r] for r in rows])
        Q = [[n.q for n in r] for r in rows]
        err = np.abs(R.T @ R - np.eye(d)).max()
        if err > ORTHO_TOL or np.linalg.det(R) <= 0:
            self.fail(place, "an orthonormal right-handed frame (RᵀR = I within 1e-6, det +1)",
                      f"{_found(x)} (|RᵀR − I| = {err:.2g}, det = {np.linalg.det(R):.3g})")
        if d == 2:
            R3 = np.eye(3)
            R3[:2, :2] = R
            cols = tuple(tuple(Q[i][j] for i in range(2)) + (Fraction(0),) for j in range(2))
            cols = cols + ((Fraction(0), Fraction(0), Fraction(1)),)
            return R3, cols
        cols = tuple(tuple(Q[i][j] for i in range(3)) for j in range(3))
        return R, cols

    # -- sections ---------------------------------------------------------

    def model(self, doc) -> Model:
        if not isinstance(doc, dict) or not TOP_KEYS & set(doc):  # not a mechanism file: never echoed
            self.fail("", "a mapping with at least the key 'bodies'",
                      _found(doc, whole=True) + (" without it" if isinstance(doc, dict) else ""))
        self.mapping(doc, "", TOP_KEYS, required=("bodies",))
        space = doc.get("space", "spatial")
        if space not in ("spatial", "planar"):
            self.fail("space", "'spatial' or 'planar'", _found(space))
        self.dim = 2 if space == "planar" else 3
        self.parameters(doc.get("params"))
        ground = self.name(doc.get("ground", "ground"), "ground")
        for key in ("name", "description", "source"):
            if key in doc and not isinstance(doc[key], str):
                self.fail(key, "a string", _found(doc[key]))
        for key, limit in (("bodies", MAX_BODIES), ("joints", MAX_ITEMS), ("contacts", MAX_CONTACTS)):
            if isinstance(doc.get(key), list) and len(doc[key]) > limit:
                self.fail(key, f"at most {limit:,} {key} (the model budget of docs/format.md)",
                          f"{len(doc[key]):,}")
        n_items = sum(len(doc[k]) for k in ("joints", "contacts") if isinstance(doc.get(k), list))
        if n_items > MAX_ITEMS:
            self.fail("", f"at most {MAX_ITEMS:,} joints and contacts together "
                      "(the model budget of docs/format.md)", f"{n_items:,}")
        bodies = self.bodies(doc["bodies"], ground)
        names = {b.name for b in bodies}
        joints = self.joints(doc.get("joints") or [], names)
        from mobility.couplings import parse_couplings
        couplings = parse_couplings(doc.get("couplings"), joints, self.file, self.number)
        contacts_raw = doc.get("contacts") or []
        self.joint_values = self.values_of_joints(doc.get("joint_values"), joints)
        closed = None
        if "close" in doc:  # move the fingers onto the object first (mobility.geometry.close)
            bodies, joints, contacts_raw, closed = self.close(doc["close"], bodies, joints, couplings,
                                                               contacts_raw, ground, doc.get("object"))
        bodies_by_name = {b.name: b for b in bodies}
        contacts = self.contacts(contacts_raw, names, bodies_by_name, start=len(joints))
        used: dict = {}
        for item in list(joints) + list(contacts):
            if item.name in used:
                self.fail(f"{item.place}.name", "a name not used by another joint or contact",
                          f"{item.name!r}, also at {used[item.name]}")
            used[item.name] = item.place
        obj = doc.get("object")
        if obj is not None:
            self.name(obj, "object")
            if obj not in names:
                self.fail("object", "the name of a body in 'bodies'", _found(obj))
            if obj == ground:
                self.fail("object", "a body other than ground", _found(obj))
        expect = doc.get("expect")
        if expect is not None and not isinstance(expect, dict):
            self.fail("expect", "a mapping of expected results", _found(expect))
        if expect is not None:
            self.finite_values(expect, "expect")
        return Model(
            file=self.file, name=doc.get("name") or Path(self.file).stem, space=space,
            ground=ground, bodies=tuple(bodies), joints=tuple(joints), contacts=tuple(contacts),
            object=obj, expect=expect, description=doc.get("description", ""),
            source=doc.get("source", ""), inexact=tuple(self.inexact),
            extra=({"couplings": couplings} if couplings else {}) | ({"close": closed} if closed else {}),
        )

    def values_of_joints(self, raw, joints) -> dict:
        """``joint_values: {joint: value}``: the coordinates of one-freedom joints at
        the file's configuration (written for model files; ``close:`` reports
        absolute values from them)."""
        if raw is None:
            return {}
        if not isinstance(raw, dict):
            self.fail("joint_values", "a mapping {joint name: value}", _found(raw))
        one = {j.name for j in joints if j.type in ("revolute", "prismatic")}
        out = {}
        for name, v in raw.items():
            if name not in one:
                self.fail(f"joint_values.{name}", "the name of a revolute or prismatic joint in 'joints'",
                          _found(name))
            kept = len(self.inexact)
            out[name] = float(self.number(v, f"joint_values.{name}").value)
            del self.inexact[kept:]  # a coordinate to report, not geometry the rank depends on
        return out

    def limits(self, raw, place) -> tuple:
        """``limits: [lower, upper]`` of a revolute or prismatic joint's value, in the
        coordinate of ``joint_values`` (0 at the file's configuration when it gives
        none); ``null`` leaves a side open (docs/format.md)."""
        what = "[lower, upper]: two numbers (null for an open side) with lower <= upper"
        if not isinstance(raw, list) or len(raw) != 2:
            self.fail(place, what, _found(raw))
        kept = len(self.inexact)
        lo, hi = (None if x is None else float(self.number(x, f"{place}[{k}]").value) for k, x in enumerate(raw))
        del self.inexact[kept:]  # a bound to stop at, not geometry the rank depends on
        if lo is not None and hi is not None and lo > hi:
            self.fail(place, what, f"lower {lo:g} > upper {hi:g}")
        return lo, hi

    def close(self, raw, bodies, joints, couplings, contacts_raw, ground, obj):
        """``close:``: the fingers moved until they touch the object; the file's
        contacts on links of fingers that never touch are dropped, and a touching
        link without a contact gets one (docs/geometry.md, *Closing a hand*)."""
        from mobility.geometry.close import close_hand, parse_close
        from mobility.geometry.resolve import DETECTION_TOL

        names = {b.name for b in bodies}
        if obj is not None and obj not in names:
            self.fail("object", "the name of a body in 'bodies'", _found(obj))
        by_name = {b.name: b for b in bodies}
        fingers = parse_close(raw, joints, by_name, couplings, file=self.file, number=self.number, obj=obj)
        tol = DETECTION_TOL if self.contact_tol is None else self.contact_tol
        bodies, joints, result = close_hand(fingers, list(bodies), list(joints), couplings, ground=ground,
                                            obj=obj, file=self.file, tol=tol, start=self.joint_values,
                                            limits=self.joint_limits)
        self.contact_scale = result.scale
        if not any(f.touched for f in result.fingers):
            names = ", ".join(f.name + (f" ({f.stop_words()})" if f.stop_words() else "") for f in result.fingers)
            self.fail("close", "fingers that touch the object when their joints move along `direction` "
                      "(default +1 each)", f"none touches: {names} (moved until a joint limit, another link of "
                      "the hand, half a turn or the scene's size; closing the other way is direction: [-1, …])")
        if not isinstance(contacts_raw, list):
            self.fail("contacts", "a list of contacts", _found(contacts_raw))
        links = {link: f for f in result.fingers for link in (f.links or ())}
        finger_of = {}
        for f in result.fingers:
            for link in f.touching:
                finger_of[link] = f
        kept, covered = [], set()
        for c in contacts_raw:
            pair = c.get("bodies") if isinstance(c, dict) else None
            hand = pair[0] if isinstance(pair, list) and pair and isinstance(pair[0], str) else None
            if isinstance(c, dict) and "point" not in c and hand in links:
                if hand not in finger_of:
                    continue  # a finger that never touched: reported, not detected
                covered.add(hand)
            kept.append(c)
        for link, f in finger_of.items():
            if link in covered:
                continue
            c = {"name": link, "bodies": [link, obj], "model": f.model or "hard_finger"}
            for key in ("friction", "torsion"):
                if getattr(f, key) is not None:
                    c[key] = getattr(f, key)
            kept.append(c)
        return bodies, joints, kept, result

    def parameters(self, raw):
        """``params: {L: 2, h: L/2}``: names bound in order, each a number or an
        expression of the names before it (docs/format.md)."""
        from mobility.literals import RESERVED_NAMES

        raw = {} if raw is None else raw
        if not isinstance(raw, dict):
            self.fail("params", "a mapping of parameter names to numbers", _found(raw))
        for k, value in raw.items():
            if not isinstance(k, str) or not k.isidentifier() or k in RESERVED_NAMES or k.startswith("_"):
                self.fail(f"params.{k}", "a parameter name (letters, digits, _; not "
                          + ", ".join(sorted(RESERVED_NAMES)) + ")", _found(k))
            self.params[k] = self.number(value, f"params.{k}")

    def bodies(self, raw, ground):
        if not isinstance(raw, list) or not raw:
            self.fail("bodies", "a non-empty list of bodies", _found(raw))
        out, seen = [], {}
        for i, b in enumerate(raw):
            place = f"bodies[{i}]"
            shape = pose = None
            if isinstance(b, str):
                name = self.name(b, place)
                origin, origin_q = np.zeros(3), _ZERO_Q
            else:
                self.mapping(b, place, BODY_KEYS, required=("name",))
                name = self.name(b["name"], f"{place}.name")
                if "origin" in b:
                    origin, origin_q = self.vector(b["origin"], f"{place}.origin")
                else:
                    origin, origin_q = np.zeros(3), _ZERO_Q
                if "shape" in b:
                    shape = self.shape(b["shape"], f"{place}.shape")
                if "pose" in b:
                    if "shape" not in b:
                        self.fail(f"{place}.pose", "a pose only together with a shape", "a pose without 'shape'")
                    pose = self.pose(b["pose"], f"{place}.pose")
            if name in seen:
                self.fail(place, "a body name not used before", f"{_found(name)}, also at {seen[name]}")
            seen[name] = place
            out.append(Body(name, len(out), origin, origin_q, shape, pose, place))
        if ground not in seen:
            out.insert(0, Body(ground, -1, np.zeros(3), _ZERO_Q, None, None, "ground"))
        return [Body(b.name, k, b.origin, b.origin_q, b.shape, b.pose, b.place) for k, b in enumerate(out)]

    def shape(self, value, place):
        from mobility.geometry.shapes import parse_shape  # geometry is optional at load time
        if isinstance(value, list):  # a compound: several shapes on one body
            from mobility.geometry.compound import parse_compound
            return parse_compound(value, file=self.file, place=place, base_dir=self.base_dir,
                                  number=self._float, planar=self.dim == 2)
        return parse_shape(value, file=self.file, place=place, base_dir=self.base_dir,
                           number=self._float)

    def pose(self, value, place):
        from mobility.geometry.poses import parse_pose
        return parse_pose(value, file=self.file, place=place, planar=self.dim == 2,
                          number=self._float)

    def _float(self, text, where):
        return self.number(text, where).value

    def pair(self, x, place, names):
        if not isinstance(x, (list, tuple)) or len(x) != 2:
            self.fail(place, "a list of two body names", _found(x))
        for k, n in enumerate(x):
            if not isinstance(n, str) or n not in names:
                self.fail(f"{place}[{k}]", "the name of a body in 'bodies'", _found(n))
        if x[0] == x[1]:
            self.fail(place, "two different bodies", _found(list(x)))
        return x[0], x[1]

    def joints(self, raw, names):
        if not isinstance(raw, list):
            self.fail("joints", "a list of joints", _found(raw))
        planar = self.dim == 2
        out = []
        allowed: dict = {}  # joint type -> (its allowed keys, its required keys)
        for i, j in enumerate(raw):
            place = f"joints[{i}]"
            if not isinstance(j, dict):
                self.fail(place, "a mapping (a joint)", _found(j))
            if "type" not in j:
                self.fail(f"{place}.type", "this key (required)", "nothing")
            tname = canonical_type(j["type"])
            if tname is None:
                self.fail(f"{place}.type", "a joint type: " + ", ".join(
                    f"{t.name} ({t.alias})" for t in JOINT_TYPES.values()), _found(j["type"]))
            jt = JOINT_TYPES[tname]
            if planar and jt.planar_keys is None:
                self.fail(f"{place}.type", "a joint type of planar files: revolute (R), prismatic (P) or fixed",
                          _found(j["type"]))
            keys = allowed.get(tname)
            if keys is None:  # once per joint type
                required = jt.planar_keys if planar else jt.keys
                optional = jt.planar_optional if planar else jt.optional
                keys = allowed[tname] = (JOINT_COMMON | set(required) | set(optional)
                                         | ({"limits"} if tname in LIMITED_TYPES else set()),
                                         ("bodies",) + tuple(required))
            self.mapping(j, place, keys[0], required=keys[1])
            name = self.name(j.get("name", f"J{i + 1}"), f"{place}.name")
            parent, child = self.pair(j["bodies"], f"{place}.bodies", names)
            locked = self.flag(j.get("locked", False), f"{place}.locked")
            point = point_q = axis = axis_q = axes = axes_q = None
            pitch, pitch_q = 0.0, Fraction(0)
            if "point" in j:
                point, point_q = self.vector(j["point"], f"{place}.point")
            if "axis" in j:
                axis, axis_q = self.vector(j["axis"], f"{place}.axis", nonzero=True, unit=True)
            elif planar and tname == "revolute":
                axis, axis_q = np.array([0.0, 0.0, 1.0]), (Fraction(0), Fraction(0), Fraction(1))
            if "pitch" in j:
                n = self.number(j["pitch"], f"{place}.pitch")
                pitch, pitch_q = n.value, n.q
            if "axes" in j:
                raw_axes = j["axes"]
                if not isinstance(raw_axes, (list, tuple)) or len(raw_axes) != 2:
                    self.fail(f"{place}.axes", "two axes: [axis on parent, axis on child]", _found(raw_axes))
                a1, q1 = self.vector(raw_axes[0], f"{place}.axes[0]", nonzero=True)
                a2, q2 = self.vector(raw_axes[1], f"{place}.axes[1]", nonzero=True)
                a1, a2 = a1 / np.linalg.norm(a1), a2 / np.linalg.norm(a2)
                if np.linalg.norm(np.cross(a1, a2)) < 1e-9 or all(v == 0 for v in cross(q1, q2)):
                    self.fail(f"{place}.axes", "two axes that are not parallel",
                              _found(raw_axes))
                axes, axes_q = (a1, a2), (q1, q2)
            if point is None and tname in ("prismatic", "fixed"):
                point, point_q = None, None
            if "limits" in j:
                self.joint_limits[name] = self.limits(j["limits"], f"{place}.limits")
            out.append(Joint(name, i, tname, parent, child, point, axis, axes, pitch, locked,
                             point_q, axis_q, axes_q, pitch_q, place))
        return out

    def contacts(self, raw, names, bodies_by_name, start=0):
        if not isinstance(raw, list):
            self.fail("contacts", "a list of contacts", _found(raw))
        planar = self.dim == 2
        out = []
        for i, c in enumerate(raw):
            place = f"contacts[{i}]"
            self.mapping(c, place, CONTACT_KEYS, required=("bodies",))
            name = self.name(c.get("name", f"c{i + 1}"), f"{place}.name")
            model = contact_models.canonical_model(c.get("model", "hard_finger"))
            if model is None or (planar and model not in contact_models.PLANAR_MODELS):
                allowed = ("frictionless (pwof), hard_finger (hf, pcwf)" if planar else
                           "frictionless (pwof), hard_finger (hf, pcwf), soft_finger (sf)")
                self.fail(f"{place}.model", "a contact model of this space: " + allowed,
                          _found(c.get("model")))
            hand, obj = self.pair(c["bodies"], f"{place}.bodies", names)
            friction = torsion = None
            for key in ("friction", "torsion"):
                if key in c:
                    n = self.number(c[key], f"{place}.{key}")
                    if n.value < 0:
                        self.fail(f"{place}.{key}", "a coefficient >= 0", _found(c[key]))
                    if key == "friction":
                        friction = n.value
                    else:
                        torsion = n.value
            if "torsion" in c and model != "soft_finger":
                self.fail(f"{place}.torsion", "torsion only on a soft_finger contact", f"model {model}")
            if "point" not in c:
                if bodies_by_name[hand].shape is None or bodies_by_name[obj].shape is None:
                    self.fail(f"{place}.point", "a contact point (or shapes on both bodies to detect it)",
                              "no point, and " + ", ".join(
                                  _found(b) for b in (hand, obj) if bodies_by_name[b].shape is None)
                              + " without a shape")
                if "normal" in c or "frame" in c:
                    self.fail(place, "no normal or frame when the point is detected", "a normal or frame without a point")
                out.append(PendingContact(name, start + i, model, hand, obj, friction, torsion, place))
                continue
            point, point_q = self.vector(c["point"], f"{place}.point")
            if "frame" in c:
                R, cols = self.frame(c["frame"], f"{place}.frame")
                if "normal" in c:
                    n, _ = self.vector(c["normal"], f"{place}.normal", nonzero=True)
                    n = n / np.linalg.norm(n)
                    if np.linalg.norm(n - R[:, 0]) > 1e-6:
                        self.fail(f"{place}.normal", "the first column of 'frame' (they disagree)", _found(c["normal"]))
            else:
                if "normal" not in c:
                    self.fail(f"{place}.normal", "a normal (or a frame)", "nothing")
                n, nq = self.vector(c["normal"], f"{place}.normal", nonzero=True)
                R, cols = frame_from_normal(n, nq, planar)
            if not planar and bodies_by_name[obj].shape is not None:  # a sign slip the shape shows
                from mobility.geometry.resolve import normal_points_out
                if normal_points_out(bodies_by_name[obj], point, R[:, 0]):
                    warn(f"{self.file}: {place}.{'normal' if 'normal' in c else 'frame'}: the normal points out "
                         f"of {obj!r} (its shape lies behind the point along it; a normal runs from the hand into "
                         "the object, docs/format.md): analysed as written")
            out.append(Contact(name, start + i, model, hand, obj, point, R, point_q, cols,
                               friction, torsion, place))
        if any(isinstance(c, PendingContact) for c in out):
            out = self.detect(out, bodies_by_name)
        return out

    def detect(self, items, bodies_by_name):
        """Contacts without a point: find them from the shapes (python-fcl)."""
        from mobility.geometry.resolve import DETECTION_TOL, resolve_contacts
        tol = DETECTION_TOL if self.contact_tol is None else self.contact_tol
        return resolve_contacts(items, bodies_by_name, file=self.file, planar=self.dim == 2, tol=tol,
                                scale=self.contact_scale)
