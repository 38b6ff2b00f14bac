"""The IK's debugging panel: what the task-priority IK did at the shown tick, as text on screen.

Per priority level: its weighted residual and the error norm of each of its task roles
(with the role's unit), then the hard constraint rows active at the solution. The data
are the ``ik_*`` columns of ``log.npz`` (replays, :mod:`wbc.viz.runlog`) or the
controller's ``ik.diagnostics()`` (live, :mod:`wbc.viz.observer`), in
:class:`IKDiagnostics`; :func:`panel_text` writes the text.

How it reaches the screen: the overlay node ``overlays/ik`` (:data:`NODE`) carries the
text in its property ``wbc_text`` (:data:`PROPERTY`): live, one ``set_property`` per
changed text; in a replay, one string keyframe per frame of the animation, so the
panel follows the time slider. :data:`PAGE_SCRIPT`, in the page (the static HTML of
``wbc replay --html`` and the index page wbc's meshcat server serves), copies that
property into a ``<pre>`` in the top-left corner at every animation frame; it is hidden
when the text is empty (a log without the columns) or when ``overlays/ik`` or a parent
is unticked in the meshcat tree.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

#: the overlay node (under the visualizer root) whose property carries the panel's text
NODE = "overlays/ik"
#: the node property holding the text (meshcat sets it on the node's three.js group)
PROPERTY = "wbc_text"


@dataclass
class IKDiagnostics:
    """The IK's debugging values at one tick.

    Attributes:
        roles: task role names, shape (k,) (``wbc.control.carry_ik.LOGGED_ROLES``).
        units: each role's error unit (``"m"``, ``"rad"``, ``"1"``), shape (k,).
        errors: each role's error norm [its unit], shape (k,); NaN: absent or off.
        residuals: each priority level's weighted residual, shape (L,); NaN: no level.
        active: names of the hard constraint rows active at the solution (as logged:
            possibly fewer than ``n_active``).
        n_active: how many hard rows were active.
        levels: role -> priority level (0 highest); roles missing: level unknown.
    """

    roles: Sequence[str]
    units: Sequence[str]
    errors: np.ndarray
    residuals: np.ndarray
    active: list[str] = field(default_factory=list)
    n_active: int = 0
    levels: dict[str, int] = field(default_factory=dict)


def format_error(value: float, unit: str) -> str:
    """An error norm for the panel: metres in mm, radians in rad, ratios bare; decimal
    points and units aligned from one line to the next."""
    if unit == "m":
        return f"{1e3 * value:7.2f}   mm"
    if unit == "rad":
        return f"{value:9.4f} rad"
    if unit == "1":
        return f"{value:9.4f}"
    return f"{value:9.4g} {unit}"


def panel_text(diag: IKDiagnostics | None, t: float | None = None, phase: str = "") -> str:
    """The panel's lines for one tick ("" when there is nothing to show).

    Args:
        diag: the tick's diagnostics, or None (an old log: no panel).
        t: the tick's time [s] for the header.
        phase: the phase name for the header.
    """
    if diag is None:
        return ""
    header = "IK"
    if t is not None:
        header += f"  t {t:.3f} s"
    if phase:
        header += f"  {phase}"
    lines = [header]
    errors = np.asarray(diag.errors, dtype=float)
    residuals = np.asarray(diag.residuals, dtype=float)
    shown = [
        (role, unit, float(e))
        for role, unit, e in zip(diag.roles, diag.units, errors, strict=False)
        if np.isfinite(e)
    ]
    by_level: dict[int, list[tuple[str, str, float]]] = {}
    unknown = []
    for role, unit, e in shown:
        if role in diag.levels:
            by_level.setdefault(diag.levels[role], []).append((role, unit, e))
        else:
            unknown.append((role, unit, e))
    levels = sorted(set(by_level) | {k for k, r in enumerate(residuals) if np.isfinite(r)})
    if not levels and not unknown and diag.n_active == 0:
        return header + "\n(no IK diagnostics at this tick)"
    width = max([len(role) for role, _, _ in shown] + [10])
    for k in levels:
        res = f"{residuals[k]:.2e}" if k < len(residuals) and np.isfinite(residuals[k]) else "-"
        lines.append(f"level {k}  residual {res}")
        lines += [f"  {r:<{width}} {format_error(e, u)}" for r, u, e in by_level.get(k, [])]
    if unknown:
        lines.append("roles (level unknown)")
        lines += [f"  {r:<{width}} {format_error(e, u)}" for r, u, e in unknown]
    named = [a for a in diag.active if a]
    lines.append(f"active hard rows: {diag.n_active}")
    lines += [f"  {a}" for a in named]
    if diag.n_active > len(named):
        lines.append(f"  ... {diag.n_active - len(named)} more (not logged)")
    return "\n".join(lines)


#: The page's side: copies ``overlays/ik``'s text into a ``<pre>`` at every animation frame
#: (``viewer`` is the page's ``MeshCat.Viewer``). The node is looked up without
#: ``scene_tree.find``, which would create it.
PAGE_SCRIPT = """
(function () {
  const path = ["meshcat", "overlays", "ik"];
  const panel = document.createElement("pre");
  panel.id = "wbc-ik-panel";
  panel.style.cssText = "position: absolute; top: 8px; left: 8px; margin: 0; z-index: 10;"
    + " padding: 6px 9px; background: rgba(16, 16, 16, 0.75); color: #f2f2f2;"
    + " font: 13px/1.35 monospace; border-radius: 4px; pointer-events: none; display: none;";
  document.body.appendChild(panel);
  function text() {
    let node = viewer.scene_tree;
    for (const name of path) {
      node = node.children[name];
      if (node === undefined || !node.object.visible) return "";
    }
    return node.object.__PROPERTY__ || "";
  }
  function update() {
    const t = text();
    if (panel.textContent !== t) panel.textContent = t;
    panel.style.display = t ? "block" : "none";
    requestAnimationFrame(update);
  }
  requestAnimationFrame(update);
})();
""".replace("__PROPERTY__", PROPERTY)
