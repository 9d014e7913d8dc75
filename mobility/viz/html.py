"""The HTML report: one self-contained page (no network) with the
mechanism drawn by plotly.js, the self-stresses and their explanations, a
dependency selector, an animation of each free motion and the text report.

plotly.js is embedded gzip-compressed (base64) and unpacked in the page
with the browser's ``DecompressionStream`` (every current browser has it),
which keeps a report near 2 MB instead of 5 MB; the figures are the plotly
figure dicts of :mod:`mobility.viz.figures`. Where the browser gives the page
no WebGL, its 3-D figures are the static figure instead, with a sentence
saying why (:func:`static_fallback`). ``mobility move --html`` writes
:func:`path_html`.
"""
from __future__ import annotations

import base64
import gzip
import html
import json
from functools import lru_cache

import numpy as np

from mobility.model import Model
from mobility.plain import text_html
from mobility.viz.figures import animation_figure, event_s, path_figure, scene_figure
from mobility.viz.animation import Animation
from mobility.viz.scene import Scene, build_scene

__all__ = ["report_html", "scene_figure", "animation_figure", "path_html", "path_figure", "static_fallback",
           "NO_WEBGL", "NO_WEBGL_MOTIONS"]


def script_json(obj) -> str:
    """``obj`` as JSON text safe inside any ``<script>`` element of a page: every
    ``<``, ``>`` and ``&`` written ``\\u003c``, ``\\u003e``, ``\\u0026`` (the same
    JSON to ``JSON.parse``), so no name from a file (``</script>``, ``<!--<script>``)
    can end the element early or switch the HTML parser into a state where the
    element never ends. Every place that embeds data in a script uses it."""
    text = json.dumps(obj, separators=(",", ":"), allow_nan=False)
    return text.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")


def _page_start(name: str, command: str, head: list) -> list:
    """The opening lines of a page (doctype, title, the embedded style, the header),
    shared by ``mobility report`` and ``mobility move --html``."""
    return ["<!DOCTYPE html>", "<html lang='en'><head><meta charset='utf-8'>",
            f"<title>{html.escape(name)} — mobility {command}</title>",
            "<meta name='viewport' content='width=device-width, initial-scale=1'>",
            f"<style>{_CSS}</style></head><body>",
            "<header>" + "\n".join(head) + "</header>"]


@lru_cache(maxsize=1)
def _plotly_js_packed() -> str:
    """plotly.min.js from the installed plotly package, gzip + base64."""
    import importlib.resources

    js = importlib.resources.files("plotly").joinpath("package_data/plotly.min.js").read_bytes()
    return base64.b64encode(gzip.compress(js, 9, mtime=0)).decode("ascii")


_CSS = """
body{font-family:system-ui,-apple-system,'Segoe UI',Roboto,sans-serif;margin:0;color:#222;background:#fff}
header{padding:12px 20px;background:#f3f5f8;border-bottom:1px solid #dde}
h1{font-size:20px;margin:0 0 4px} h2{font-size:16px;margin:18px 0 6px}
.verdict{font-size:15px} .nums{color:#555;font-size:13px;margin-top:4px}
.row{display:flex;flex-wrap:wrap;gap:12px;padding:0 16px}
.fig{flex:3 1 560px;min-width:420px} .side{flex:2 1 320px;max-width:560px;font-size:13px}
.dep{border-left:6px solid #ccc;padding:4px 8px;margin:6px 0;cursor:pointer;background:#fafafa}
.dep.active{background:#fff4d6} .dep.dim{opacity:.45}
.dep b{font-size:13px} .why{color:#444;margin-top:2px}
details.more{display:inline} details.more summary{display:inline;cursor:pointer;color:#555}
.words{font-size:13px;color:#333;margin:2px 0 10px 0}
pre{background:#f7f7f7;border:1px solid #e3e3e3;padding:10px;font-size:12px;overflow-x:auto;white-space:pre-wrap}
select{font-size:13px;padding:2px}
.note{color:#666;font-size:12px}
.nowebgl{background:#fff4d6;border-left:6px solid #e6a700;padding:6px 10px;font-size:13px}
img.static-figure{max-width:100%;height:auto}
"""

_JS = r"""
async function loadPlotly(){
  const b64 = document.getElementById('plotly-gz').textContent.trim();
  const bin = atob(b64); const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
  const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('gzip'));
  const code = await new Response(stream).text();
  const s = document.createElement('script'); s.textContent = code; document.head.appendChild(s);
}
function selectDependency(sel){
  const gd = document.getElementById('fig-main');
  if (!gd || !gd.data) return;
  const vis = gd.data.map(t => {
    const m = t.meta || {};
    if (m.group === 'dep') return sel === 'all' || String(m.dep) === sel;
    if (m.group === 'highlight') return String(m.dep) === sel;
    return t.visible === undefined ? true : t.visible;
  });
  document.querySelectorAll('.dep').forEach(d => {
    d.classList.toggle('active', d.dataset.dep === sel);
    d.classList.toggle('dim', sel !== 'all' && d.dataset.dep !== sel);
  });
  document.getElementById('dep-select').value = sel;
  document.body.dataset.selected = sel;
  return Plotly.restyle(gd, {visible: vis});
}
function hasWebGL(){
  try {
    const c = document.createElement('canvas');
    return !!(c.getContext('webgl2') || c.getContext('webgl') || c.getContext('experimental-webgl'));
  } catch (e) { return false; }
}
function showStatic(div, st, sentence){
  div.innerHTML = '';
  const p = document.createElement('p'); p.className = 'nowebgl'; p.textContent = sentence;
  div.appendChild(p);
  if (st && st.png) {
    const bin = atob(st.png); const bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    const img = document.createElement('img');
    img.alt = st.alt; img.className = 'static-figure';
    img.src = URL.createObjectURL(new Blob([bytes], {type: 'image/png'}));
    div.appendChild(img);
  }
}
async function showMotion(k){
  const a = window.mobilityAnimations[k];
  const div = document.getElementById('fig-anim');
  Plotly.purge(div);
  await Plotly.newPlot(div, {data: a.fig.data, layout: a.fig.layout, frames: a.fig.frames,
                             config: {displaylogo: false, responsive: true}});
  document.getElementById('motion-words').innerHTML = a.words;
  document.getElementById('motion-select').value = String(k);
  document.body.dataset.motion = String(k);
}
async function main(){
  await loadPlotly();
  const all = JSON.parse(document.getElementById('figures').textContent);
  const config = {displaylogo: false, responsive: true};
  const gl = hasWebGL();
  document.body.dataset.webgl = gl ? '1' : '0';
  for (const f of all.figures) {
    const div = document.getElementById(f.div);
    if (f.webgl && !gl) { showStatic(div, all.static, all.static.why); continue; }
    await Plotly.newPlot(div, {data: f.fig.data, layout: f.fig.layout, config: config});
  }
  window.mobilityAnimations = all.animations;
  if (all.animations.length && all.animations[0].webgl && !gl) {
    const div = document.getElementById('fig-anim');
    if (all.static.png && !all.figures.some(f => f.webgl)) showStatic(div, all.static, all.static.why);
    else { div.innerHTML = ''; const p = document.createElement('p'); p.className = 'nowebgl';
           p.textContent = all.static.motions; div.appendChild(p); }
    const sel = document.getElementById('motion-select'); if (sel) sel.disabled = true;
  } else if (all.animations.length) {
    await showMotion(0);
    document.getElementById('motion-select').addEventListener('change', e => showMotion(parseInt(e.target.value)));
  }
  const sel = document.getElementById('dep-select');
  if (sel) {
    sel.addEventListener('change', e => selectDependency(e.target.value));
    document.querySelectorAll('.dep').forEach(d => d.addEventListener('click', () => selectDependency(d.dataset.dep)));
  }
  document.body.dataset.ready = '1';
}
main().catch(e => { console.error(e); document.body.dataset.ready = 'error'; });
"""


def _names_html(names) -> str:
    """Names joined for the page, escaped: the first
    :data:`~mobility.mechanism.report.NAMES_LISTED` in the line, the rest folded
    into a ``<details>`` the reader opens (a long loop's dependency is carried by
    hundreds of joints alike).

    >>> _names_html(["A", "B<"])
    'A, B&lt;'
    >>> _names_html([f"J{i}" for i in range(10)]).count("<details ")
    1
    """
    from mobility.mechanism.report import NAMES_LISTED

    names = [html.escape(n) for n in names]
    if len(names) <= NAMES_LISTED:
        return ", ".join(names)
    rest = len(names) - NAMES_LISTED
    return (", ".join(names[:NAMES_LISTED]) + f" <details class='more'><summary>and {rest} more</summary>"
            + ", ".join(names[NAMES_LISTED:]) + "</details>")


def _dependency_panel(scene: Scene) -> str:
    if not scene.dependencies:
        return ("<h2>Dependent constraints</h2><p>None: every constraint equation is independent, so no "
                "state of self-stress is drawn.</p>")
    out = ["<h2>Dependent constraints and their self-stresses</h2>",
           "<p class='note'>Each dependent equation repeats others; the reaction wrenches they can hold "
           "among themselves (the self-stress) are drawn in the dependency's colour: a solid line is the line "
           "of action of a force, an arrow with an arc the axis of a couple. Choose one to highlight the "
           "joints that carry it.</p>",
           "<label>Show: <select id='dep-select'><option value='all'>all self-stresses</option>"]
    for d in scene.dependencies:
        out.append(f"<option value='{d['index']}'>{d['index'] + 1}. {html.escape(d['label'])}</option>")
    out.append("<option value='none'>none</option></select></label>")
    for d in scene.dependencies:
        body = [f"<b>{d['index'] + 1}. {html.escape(d['label'])}</b>"]
        if d["repeats"]:
            rep = ", ".join(d["repeats"][:6]) + (f" … ({len(d['repeats'])} in all)" if len(d["repeats"]) > 6 else "")
            body.append(f"<div>repeats {html.escape(rep)}</div>")
        for srcs, words in d["carried"]:
            by = f"alike by {_names_html(srcs)}" if len(srcs) > 1 else f"by {html.escape(srcs[0])}"
            body.append(f"<div>carried {by}: {html.escape(words)}</div>")
        for c in d["causes"]:
            body.append(f"<div class='why'>why: {html.escape(c)}</div>")
        body.append(f"<div class='note'>carried by the joints and contacts {_names_html(d['carriers'])}</div>")
        out.append(f"<div class='dep' data-dep='{d['index']}' style='border-color:{d['colour']}'>"
                   + "".join(body) + "</div>")
    return "\n".join(out)


#: What a page says where the browser gives it no WebGL (plotly needs it for 3-D).
NO_WEBGL = ("This browser gives the page no WebGL (it is switched off, or there is no graphics "
            "support), and the interactive 3-D figure needs it: below is the static figure of the "
            "same scene instead, the picture mobility report --png writes ({what}).")
NO_WEBGL_MOTIONS = ("The motions are animated in 3-D, which needs WebGL too: this browser gives the "
                    "page none, so they are not shown; the words under each motion and the text "
                    "report still say what moves.")


def static_fallback(scene: Scene, what: str) -> dict:
    """For a page whose 3-D figures need WebGL: the static figure of ``scene``
    (:mod:`mobility.viz.static`, a PNG, base64; None without matplotlib) and
    the sentences the page shows instead of the figures where the browser has
    no WebGL (``what`` says what the picture shows). A planar scene needs no
    WebGL (plotly draws it in SVG): no picture."""
    out = {"png": None, "alt": f"static figure of {scene.name}", "why": NO_WEBGL.format(what=what),
           "motions": NO_WEBGL_MOTIONS}
    if scene.planar:
        return out
    import importlib.util
    import io

    if importlib.util.find_spec("matplotlib") is not None:
        from mobility.viz.static import figure

        buf = io.BytesIO()
        figure(scene).savefig(buf, format="png", dpi=100)
        out["png"] = base64.b64encode(buf.getvalue()).decode("ascii")
    return out


def path_html(model: Model, path, text: str = "", max_frames: int = 120) -> str:
    """The page of ``mobility move --html``: the traced motion animated (every
    path point up to ``max_frames``, evenly chosen), the rank and smallest
    singular values along it with the events marked (:func:`path_figure`),
    and the text of ``mobility move``; self-contained like the report."""
    from mobility.mechanism.continuation import EVENT_WORDS
    from mobility.viz.animation import frames_from_poses

    scene = build_scene(model)
    pts = list(path.path)
    idx = sorted(set(np.linspace(0, len(pts) - 1, min(len(pts), max_frames)).round().astype(int).tolist()))
    how = f"driven by {path.drive}" if path.drive else "along its free motion"
    held = f"; {', '.join(path.held)} held" if path.held else ""
    anim = frames_from_poses([pts[i].poses for i in idx], f"finite motion (traced), {how}{held}",
                             [pts[i].s for i in idx])
    anim.parameter_name = "s"
    figs = [{"div": "fig-path", "fig": path_figure(path), "webgl": False}]
    anims = [{"label": anim.label, "fig": animation_figure(scene, anim), "words": "",
              "webgl": not scene.planar}]
    figures_json = script_json({"figures": figs, "animations": anims, "static": static_fallback(
        scene, "the mechanism in the file's configuration, its joints and bodies named")})
    events = "".join(f"<li>step {e.at:.3f} (s = {event_s(path, e.at):.4g}): {html.escape(EVENT_WORDS.get(e.kind, e.kind))}"
                     f" (rank {e.rank}): {html.escape(e.detail)}</li>" for e in path.events) or "<li>none</li>"
    last = pts[-1]
    head = [f"<h1>{html.escape(model.name)}: traced motion</h1>",
            f"<div class='verdict'>{len(pts) - 1} steps {html.escape(how + held)}; arclength {last.s:.4g}; "
            f"largest residual {max(p.residual for p in pts):.2g}; rank along the path "
            f"{', '.join(map(str, sorted({p.rank for p in pts})))}</div>"]
    return "\n".join([
        *_page_start(model.name, "move", head),
        "<div class='row'><div class='fig'><label>Motion: <select id='motion-select'>"
        f"<option value='0'>{html.escape(anim.label)}</option></select></label><div id='fig-anim'></div>"
        "<div id='motion-words'></div></div>",
        "<div class='side'><div id='fig-path'></div><h2>Events</h2><ul>" + events + "</ul></div></div>",
        "<div style='padding:0 16px'><p class='note'>Every frame is a configuration on the path traced by "
        "pseudo-arclength continuation (Φ = 0 to the corrector's tolerance); s is the dimensionless "
        "arclength. The singular values are those of the constraint Jacobian at each step: σ_r the smallest "
        "kept one (a dip towards 0 marks a change of rank), the next ones dropped (zero).</p>",
        "<h2>The text of mobility move</h2>",
        text_html(text) + "</div>",
        f"<script type='application/json' id='figures'>{figures_json}</script>",
        f"<script type='application/octet-stream' id='plotly-gz'>{_plotly_js_packed()}</script>",
        f"<script>{_JS}</script>",
        "</body></html>",
    ])


def _words(anim: Animation) -> str:
    if not anim.words:
        return ""
    return "<div class='words'>" + "<br>".join(
        f"{html.escape(b)}: {html.escape(w)}" for b, w in anim.words.items()) + "</div>"


def report_html(model: Model, result=None, grasp=None, text: str = "", scene: Scene | None = None,
                advice=None) -> str:
    """The whole page for a model and its results (``result`` a
    :class:`~mobility.mechanism.analysis.MobilityResult`, ``grasp`` a
    :class:`~mobility.grasp.GraspResult` or None); ``text`` is the text
    report shown at the end, unchanged; ``advice`` (an
    :class:`~mobility.advise.advice.Advice`, or None) adds its panel."""
    from mobility.mechanism.report import verdict

    scene = scene or build_scene(model, result, grasp)
    figs = [{"div": "fig-main", "fig": scene_figure(scene), "webgl": not scene.planar}]
    anims = [{"label": a.label, "fig": animation_figure(scene, a), "words": _words(a),
              "webgl": not scene.planar} for a in scene.animations]
    anim_html = []
    if anims:
        opts = "".join(f"<option value='{k}'>{html.escape(a['label'])}</option>" for k, a in enumerate(anims))
        anim_html.append(f"<div class='fig'><label>Motion: <select id='motion-select'>{opts}</select></label>"
                         f"<div id='fig-anim'></div><div id='motion-words'></div></div>")
    head = [f"<h1>{html.escape(model.name)}</h1>"]
    if result is not None:
        head.append(f"<div class='verdict'>Verdict: {html.escape(verdict(result))}.</div>")
        head.append(f"<div class='nums'>{result.space}; count {result.count}, rank {result.rank} of "
                    f"{result.constraints} equations, dependent {result.dependent}, mobility "
                    f"{result.mobility} (instantaneous)"
                    + (f", idle {result.idle}" if result.idle else "") + "</div>")
    if grasp is not None and grasp.security is not None:
        s = grasp.security
        head.append(f"<div class='nums'>grasp of {html.escape(str(model.object))}: form closure "
                    f"{'yes' if s.form_closure else 'no'}, frictional form closure "
                    f"{'yes' if s.frictional_form_closure else 'no'}, force closure "
                    f"{'yes' if s.force_closure else 'no'}</div>")
    if model.description:
        head.append(f"<div class='note'>{html.escape(model.description)}</div>")
    motions = ("<h2>Motions</h2><p class='note'>Each free motion is animated along its finite motion "
               "where continuation traces it (<i>finite motion (traced)</i>, as <code>mobility move</code>: "
               "a few dozen steps each way from the file's configuration, every frame assembled, s the "
               "arclength); otherwise as the <i>instantaneous screw displacement</i>, every body moved by "
               "exp(θ ξ) of its twist ξ, exact to first order only (joints open by O(θ²)).</p>"
               + "<div class='row'>" + "".join(anim_html) + "</div>") if anim_html else (
        "<h2>Motions</h2><p>No free motion: the system is rigid at this configuration.</p>")
    figures_json = script_json({"figures": figs, "animations": anims, "static": static_fallback(
        scene, "its joints and bodies named, the first free motion's displacement as purple arrows, "
        "each self-stress in its colour")})
    return "\n".join([
        *_page_start(model.name, "report", head),
        "<div class='row'><div class='fig'><div id='fig-main'></div></div>",
        f"<div class='side'>{_dependency_panel(scene)}{'' if advice is None else advice.html()}</div></div>",
        f"<div style='padding:0 16px'>{motions}",
        "<h2>The text report</h2>",
        text_html(text) + "</div>",
        f"<script type='application/json' id='figures'>{figures_json}</script>",
        f"<script type='application/octet-stream' id='plotly-gz'>{_plotly_js_packed()}</script>",
        f"<script>{_JS}</script>",
        "</body></html>",
    ])
