"""Markdown helpers of the report: number formats and tables."""

from __future__ import annotations

import math
from collections.abc import Sequence


def fmt(value: float, kind: str = "g") -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "inf" if value == math.inf else "-"
    if kind == "us":
        return f"{value:.1f}" if value < 1e4 else f"{value:.3g}"
    if kind == "ratio":
        return f"{value:.1f}" if value < 100 else f"{value:.0f}"
    return f"{value:.1e}"


def table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return lines


def start_name(warm: bool) -> str:
    return "warm" if warm else "cold"
