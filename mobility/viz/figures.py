"""The plotly figures of the pictures, as figure dicts (no plotly import):
the scene of a model (:func:`scene_figure`), one of its motions animated
(:func:`animation_figure`) and the rank and singular values along a traced
path (:func:`path_figure`), built from a :class:`~mobility.viz.scene.Scene`.
:mod:`mobility.viz.html` puts them in a page.
"""
from __future__ import annotations

import html
from typing import Any

import numpy as np

from mobility.viz.animation import Animation
from mobility.viz.glyphs import hull_order
from mobility.viz.scene import Item, Scene

__all__ = ["scene_figure", "animation_figure", "path_figure", "plot_text", "event_s"]


def _num(a, digits: int = 4) -> list:
    """Coordinates rounded for the page to ``digits`` decimals (10⁻⁴ of the
    drawing's size, :func:`_decimals`), NaN as null (a break in a line)."""
    r = np.round(np.asarray(a, float).ravel(), digits) + 0.0
    out = r.tolist()
    if not np.all(np.isfinite(r)):
        out = [x if np.isfinite(x) else None for x in out]
    return out


def plot_text(s) -> str:
    """A string shown by plotly (a trace's ``name``, ``hovertext``, ``text``, a
    title, an annotation): HTML-escaped, since plotly renders a subset of HTML
    (``<i>``, ``<b>``, ``<br>``, entities) in these; ``A<i>`` stays ``A<i>``."""
    return html.escape(str(s), quote=False)


def _decimals(L: float) -> int:
    """Decimals that keep 10⁻⁴ of a drawing of size L."""
    return max(0, int(4 - np.floor(np.log10(L))))


def _trace(it: Item, planar: bool, hull=None, digits: int = 4) -> dict:
    """A plotly trace (dict) of one item."""
    x, y, z = it.xyz[:, 0], it.xyz[:, 1], it.xyz[:, 2]
    meta = {"group": it.group, "dep": it.dep, "source": it.source}
    base = {"name": plot_text(it.name), "hovertext": plot_text(it.hover or it.name), "hoverinfo": "text",
            "showlegend": False,
            "meta": meta, "opacity": it.opacity}
    if it.kind == "text":  # a label (mobility.viz.labels): the name written beside its point
        from mobility.viz.labels import textposition

        t = {**base, "type": "scatter" if planar else "scatter3d", "mode": "text", "x": _num(x[1:], digits),
             "y": _num(y[1:], digits), "text": [plot_text(it.name)], "hoverinfo": "skip",
             "textposition": textposition(it.place or 0),
             "textfont": {"size": 11, "color": it.colour}}
        t.pop("hovertext")
        if not planar:
            t["z"] = _num(z[1:], digits)
        return t
    if planar:
        if it.kind == "mesh":
            idx = list(hull) + [hull[0]]
            return {**base, "type": "scatter", "x": _num(x[idx], digits), "y": _num(y[idx], digits),
                    "mode": "lines",
                    "fill": "toself", "fillcolor": it.colour, "line": {"color": it.colour, "width": 1}}
        if it.kind == "points":
            return {**base, "type": "scatter", "x": _num(x, digits), "y": _num(y, digits), "mode": "markers",
                    "marker": {"color": it.colour, "size": max(it.width, 9)}}
        return {**base, "type": "scatter", "x": _num(x, digits), "y": _num(y, digits), "mode": "lines",
                "line": {"color": it.colour, "width": it.width, "dash": "dash" if it.dash else "solid"}}
    if it.kind == "mesh":
        F = np.asarray(it.faces, int)
        return {**base, "type": "mesh3d", "x": _num(x, digits), "y": _num(y, digits),
                "z": _num(z, digits),
                "i": F[:, 0].tolist(), "j": F[:, 1].tolist(), "k": F[:, 2].tolist(),
                "color": it.colour, "flatshading": True}
    if it.kind == "points":
        return {**base, "type": "scatter3d", "x": _num(x, digits), "y": _num(y, digits),
                "z": _num(z, digits), "mode": "markers",
                "marker": {"color": it.colour, "size": max(it.width / 2, 5)}}
    return {**base, "type": "scatter3d", "x": _num(x, digits), "y": _num(y, digits),
            "z": _num(z, digits), "mode": "lines",
            "line": {"color": it.colour, "width": it.width, "dash": "dash" if it.dash else "solid"}}


def _layout(scene: Scene, lo, hi, title: str, height: int = 560) -> dict:
    pad = 0.08 * scene.L
    lo, hi = np.asarray(lo) - pad, np.asarray(hi) + pad
    lay: dict[str, Any] = {"title": {"text": plot_text(title), "font": {"size": 14}}, "height": height,
           "margin": {"l": 10, "r": 10, "t": 40, "b": 10}, "paper_bgcolor": "white", "hovermode": "closest",
           "legend": {"orientation": "h", "x": 0, "y": -0.02, "yanchor": "top", "font": {"size": 11}}}
    if scene.planar:
        lay["margin"]["l"] = 50
        lay["xaxis"] = {"range": [lo[0], hi[0]], "zeroline": False, "title": {"text": "x"}}
        lay["yaxis"] = {"range": [lo[1], hi[1]], "zeroline": False, "scaleanchor": "x", "scaleratio": 1,
                        "title": {"text": "y"}}
        lay["plot_bgcolor"] = "#fbfbfb"
    else:
        ext = hi - lo
        ext = np.maximum(ext, 0.15 * ext.max())
        ratio = ext / ext.max()
        mid = (lo + hi) / 2
        rng = [[m - e / 2, m + e / 2] for m, e in zip(mid, ext)]
        lay["scene"] = {"aspectmode": "manual",
                        "aspectratio": {"x": ratio[0], "y": ratio[1], "z": ratio[2]},
                        "xaxis": {"range": rng[0]}, "yaxis": {"range": rng[1]}, "zaxis": {"range": rng[2]},
                        "camera": {"eye": _camera_eye()}}
    return lay


def _camera_eye(distance: float = 1.75) -> dict:
    """plotly's camera ``eye`` for the view the static figure and the labels share
    (:data:`mobility.viz.labels.VIEW`: elevation, azimuth)."""
    from mobility.viz.labels import VIEW

    elev, azim = np.radians(VIEW)
    e = distance * np.array([np.cos(elev) * np.cos(azim), np.cos(elev) * np.sin(azim), np.sin(elev)])
    return {"x": round(float(e[0]), 3), "y": round(float(e[1]), 3), "z": round(float(e[2]), 3)}


def _hulls(items: list, planar: bool) -> list:
    return [hull_order(it.xyz[:, :2]) if planar and it.kind == "mesh" else None for it in items]


def _legend(planar: bool, entries: list) -> list:
    """Invisible one-point traces that carry the legend (one per kind)."""
    out = []
    for name, colour in entries:
        t = {"type": "scatter" if planar else "scatter3d", "x": [None], "y": [None], "mode": "lines",
             "line": {"color": colour, "width": 6}, "name": plot_text(name), "showlegend": True, "hoverinfo": "skip",
             "meta": {"group": "legend"}}
        if not planar:
            t["z"] = [None]
        out.append(t)
    return out


def _legend_entries(scene: Scene) -> list:
    import mobility.viz.scene as sc

    groups = {it.group for it in scene.items}
    entries = [("body", sc.BODY_COLOUR)]
    if "joint" in groups:
        entries.append(("joint (axis dashed)", sc.JOINT_COLOUR))
    if any(it.colour == sc.LOCKED_COLOUR for it in scene.items if it.group == "joint"):
        entries.append(("locked joint", sc.LOCKED_COLOUR))
    if "normal" in groups:
        entries.append(("contact normal (into the object)", sc.CONTACT_COLOUR))
    if "cone" in groups:
        entries.append(("friction cone (half-angle atan μ)", sc.CONE_COLOUR))
    if "force" in groups:
        entries.append(("internal force", sc.FORCE_COLOUR))
    if "escape" in groups:
        entries.append(("escape (form closure fails)", sc.ESCAPE_COLOUR))
    for d in scene.dependencies:
        entries.append((f"self-stress {d['index'] + 1}", d["colour"]))
    return entries


def scene_figure(scene: Scene) -> dict:
    """The main figure: everything, the self-stresses included (their traces
    carry ``meta.dep``; highlights ``meta.group == "highlight"`` start hidden)."""
    items = scene.items
    data = []
    for it, h in zip(items, _hulls(items, scene.planar)):
        t = _trace(it, scene.planar, h, _decimals(scene.L))
        if it.group == "highlight":
            t["visible"] = False
        data.append(t)
    data += _legend(scene.planar, _legend_entries(scene))
    P = np.vstack([it.xyz for it in items] + [np.asarray(scene.bounds)])
    P = P[np.all(np.isfinite(P), axis=1)]
    lo, hi = P.min(axis=0), P.max(axis=0)
    return {"data": data, "layout": _layout(scene, lo, hi, scene.name, 600)}


def animation_figure(scene: Scene, anim: Animation) -> dict:
    """One animation: the mechanism without the self-stresses, the moving
    traces updated frame by frame (a slider and a play button)."""
    items = [it for it in scene.items if it.group not in ("dep", "highlight")]
    hulls = _hulls(items, scene.planar)
    data = [_trace(it, scene.planar, h, _decimals(scene.L)) for it, h in zip(items, hulls)]
    for it in items:  # the file's configuration, faint, to compare with
        if it.group == "body" and it.kind == "line":
            ghost = _trace(it, scene.planar, None, _decimals(scene.L))
            ghost.update(name=plot_text(f"{it.name} at rest"),
                         hovertext=plot_text(f"{it.name} in the file's configuration"),
                         opacity=0.25, meta={"group": "ghost"})
            ghost["line"] = {**ghost["line"], "color": "#999999"}
            data.append(ghost)
    moving = [i for i, it in enumerate(items) if it.body is not None
              and any(it.body in p for p in anim.poses)]
    frames, allpts = [], [it.xyz for it in items]
    for k in range(len(anim.poses)):
        moved = scene.moving(anim, k)
        moved = [m for m in moved if m.group not in ("dep", "highlight")]
        fd = []
        for i in moving:
            t = _trace(moved[i], scene.planar, hulls[i], _decimals(scene.L))
            keep = {"x": t["x"], "y": t["y"]}
            if not scene.planar:
                keep["z"] = t["z"]
            fd.append(keep)
            allpts.append(moved[i].xyz)
        frames.append({"name": str(k), "data": fd, "traces": moving})
    pts = [p[np.all(np.isfinite(p), axis=1)] for p in allpts]
    if not any(len(p) for p in pts):  # nothing drawn (a body without shape or joint): the scene's bounds
        pts = [np.asarray(scene.bounds, dtype=float)]
    P = np.vstack(pts)
    lay = _layout(scene, P.min(axis=0), P.max(axis=0), anim.label, 520)
    lay["margin"]["b"] = 70
    redraw = not scene.planar
    lay["updatemenus"] = [{
        "type": "buttons", "showactive": False, "x": 0.0, "y": 1.0, "xanchor": "left", "yanchor": "top",
        "direction": "left",
        "buttons": [
            {"label": "▶ play", "method": "animate",
             "args": [None, {"frame": {"duration": 90, "redraw": redraw}, "fromcurrent": True,
                             "transition": {"duration": 0}, "mode": "immediate"}]},
            {"label": "❚❚ pause", "method": "animate",
             "args": [[None], {"frame": {"duration": 0, "redraw": redraw}, "mode": "immediate",
                               "transition": {"duration": 0}}]}]}]
    lay["sliders"] = [{
        "active": 0, "x": 0.05, "len": 0.9, "y": 0, "yanchor": "top", "pad": {"t": 10},
        "currentvalue": {"prefix": plot_text(f"{anim.parameter_name} = "), "font": {"size": 12}},
        "steps": [{"label": f"{th + 0.0:.2f}" if abs(th) >= 5e-3 else "0", "method": "animate",
                   "args": [[str(k)], {"frame": {"duration": 0, "redraw": redraw}, "mode": "immediate",
                                       "transition": {"duration": 0}}]}
                  for k, th in enumerate(anim.parameter)]}]
    return {"data": data, "layout": lay, "frames": frames}


def event_s(path, at: float) -> float:
    """The arclength at a fractional step ``at`` (linear between the steps)."""
    pts = path.path
    k = min(max(int(np.floor(at)), 0), len(pts) - 1)
    if k + 1 >= len(pts):
        return float(pts[-1].s)
    f = at - k
    return float((1 - f) * pts[k].s + f * pts[k + 1].s)


def path_figure(path) -> dict:
    """The rank and the smallest singular values of the constraint Jacobian
    along a traced path (:class:`~mobility.mechanism.continuation.Path`)
    against the arclength s, the events marked (a dashed line and their kind)."""
    from mobility.mechanism.continuation import EVENT_WORDS

    s = [float(p.s) for p in path.path]
    n_sv = max((len(p.singular_values) for p in path.path), default=0)
    names = ["σ_r (smallest kept)"] + [f"σ_r+{i} (dropped)" for i in range(1, n_sv)]
    data = []
    for i in range(n_sv):
        y = [float(p.singular_values[i]) if len(p.singular_values) > i and p.singular_values[i] > 0 else None
             for p in path.path]
        data.append({"type": "scatter", "mode": "lines+markers", "x": s, "y": y, "name": names[i],
                     "marker": {"size": 4}, "meta": {"group": "sigma", "index": i}})
    data.append({"type": "scatter", "mode": "lines", "x": s, "y": [p.rank for p in path.path],
                 "name": "rank", "yaxis": "y2", "line": {"shape": "hv", "color": "#555", "dash": "dot"},
                 "meta": {"group": "rank"}})
    shapes, notes = [], []
    for e in path.events:
        x = event_s(path, e.at)
        shapes.append({"type": "line", "xref": "x", "yref": "paper", "x0": x, "x1": x, "y0": 0, "y1": 1,
                       "line": {"color": "#d62728", "dash": "dash", "width": 1.5}})
        notes.append({"x": x, "y": 0.98, "xref": "x", "yref": "paper", "yanchor": "top", "xanchor": "right",
                      "textangle": -90, "showarrow": False,
                      "text": plot_text(EVENT_WORDS.get(e.kind, e.kind.replace("_", " "))), "font": {"size": 11, "color": "#d62728"},
                      "hovertext": plot_text(f"step {e.at:.3f}: {e.detail}")})
    lay = {"title": {"text": "rank and smallest singular values along the path", "font": {"size": 14}},
           "height": 360, "margin": {"l": 60, "r": 50, "t": 50, "b": 50},
           "xaxis": {"title": {"text": "arclength s"}},
           "yaxis": {"type": "log", "title": {"text": "singular value (dimensionless)"}, "exponentformat": "e"},
           "yaxis2": {"overlaying": "y", "side": "right", "title": {"text": "rank"}, "dtick": 1,
                      "showgrid": False},
           "legend": {"orientation": "h", "y": -0.25}, "shapes": shapes, "annotations": notes}
    return {"data": data, "layout": lay}
