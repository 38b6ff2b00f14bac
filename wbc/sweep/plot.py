"""The success map of a sweep: runs over two chosen keys, one panel per value of the others."""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from pathlib import Path

from wbc.errors import ConfigError
from wbc.sweep.grid import Value, format_value
from wbc.sweep.task import RunResult

#: Marker colour of each outcome.
COLORS = {
    "succeeded": "#2ca02c",
    "failed": "#d62728",
    "crashed": "#7f7f7f",
    "timeout": "#bcbd22",
    "bad_input": "#000000",
    "not_run": "#ffffff",
}


def varying_keys(points: Sequence[Mapping[str, Value]]) -> list[str]:
    """Keys that take more than one value over the sweep, in order of appearance."""
    keys: list[str] = []
    for point in points:
        for key in point:
            if key not in keys and len({format_value(p.get(key, "")) for p in points}) > 1:
                keys.append(key)
    return keys


def _positions(values: Sequence[Value]) -> tuple[list[float], list[str] | None]:
    """Numeric values as they are; strings as categories 0, 1, ... with tick labels."""
    if all(isinstance(v, int | float) and not isinstance(v, bool) for v in values):
        return [float(v) for v in values], None  # type: ignore[arg-type]
    labels = sorted({format_value(v) for v in values})
    return [float(labels.index(format_value(v))) for v in values], labels


def plot_success_map(
    path: Path,
    points: Sequence[Mapping[str, Value]],
    results: Sequence[RunResult],
    keys: Sequence[str] | None = None,
    title: str = "",
) -> Path:
    """Draw the success map to ``path`` (PNG, matplotlib Agg) and return it.

    Args:
        path: the image file.
        points: swept values of each run, by index.
        results: the runs' results.
        keys: the two keys on the x and y axes (one key: a strip); default the first
            two varying keys. Every other varying key makes one panel per value.
        title: figure title.

    Raises:
        ConfigError: a key is not swept.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    varying = varying_keys(points)
    chosen = list(keys) if keys else varying[:2]
    all_keys = {k for p in points for k in p}
    for key in chosen:
        if key not in all_keys:
            raise ConfigError(
                f"plot key '{key}' is not swept", key="--plot-keys", choices=sorted(all_keys)
            )
    if not chosen:
        chosen = []
    facet_keys = [k for k in varying if k not in chosen]
    facet_values = [sorted({format_value(p[k]) for p in points}) for k in facet_keys]
    facets = list(itertools.product(*facet_values)) or [()]
    status = {r.index: r.status for r in results}

    ncols = min(3, len(facets))
    nrows = (len(facets) + ncols - 1) // ncols
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.8 * ncols, 4.0 * nrows), squeeze=False)
    for ax, facet in zip(axes.flat, facets, strict=False):
        idx = [
            i
            for i, p in enumerate(points)
            if all(format_value(p[k]) == v for k, v in zip(facet_keys, facet, strict=True))
        ]
        xs_raw = [points[i].get(chosen[0], 0) if chosen else 0 for i in idx]
        ys_raw = [points[i].get(chosen[1], 0) if len(chosen) > 1 else 0 for i in idx]
        xs, xlabels = _positions(xs_raw)
        ys, ylabels = _positions(ys_raw)
        colors = [COLORS.get(status.get(i, "not_run"), "#ffffff") for i in idx]
        ax.scatter(xs, ys, c=colors, marker="s", s=220, edgecolors="k", linewidths=0.6)
        if xlabels is not None:
            ax.set_xticks(range(len(xlabels)), xlabels)
        if ylabels is not None:
            ax.set_yticks(range(len(ylabels)), ylabels)
        ax.set_xlabel(chosen[0] if chosen else "")
        ax.set_ylabel(chosen[1] if len(chosen) > 1 else "")
        ax.set_title(
            ", ".join(f"{k}={v}" for k, v in zip(facet_keys, facet, strict=True)), fontsize=9
        )
        ax.grid(True, alpha=0.3)
    for ax in list(axes.flat)[len(facets) :]:
        ax.set_visible(False)
    present = {status.get(i, "not_run") for i in range(len(points))}
    handles = [
        Line2D([], [], marker="s", linestyle="", markerfacecolor=c, markeredgecolor="k", label=s)
        for s, c in COLORS.items()
        if s in present
    ]
    fig.legend(handles=handles, loc="upper right", fontsize=8)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
