"""Reading a sweep: the largest value of a key that still succeeds, per group of the others.

``wbc sweep ... --report world.object.mass`` prints, for every combination of
the other swept keys, the largest mass that succeeded and the largest mass up
to which every run succeeded (the edge of the success region).
"""

from __future__ import annotations

import csv
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from wbc.errors import ConfigError


@dataclass(frozen=True)
class Threshold:
    """Success edge along one key, for one group of the other keys.

    Attributes:
        group: values of the other swept keys.
        largest_success: the largest value that succeeded (None: none did).
        all_success_up_to: the largest value such that every run at or below it succeeded.
        first_failure: the smallest value that failed (None: none did).
        runs: runs in the group.
    """

    group: tuple[tuple[str, str], ...]
    largest_success: float | None
    all_success_up_to: float | None
    first_failure: float | None
    runs: int


def read_rows(csv_path: Path) -> list[dict[str, str]]:
    with csv_path.open() as handle:
        return list(csv.DictReader(handle))


def _number(text: str, key: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise ConfigError(f"'{text}' is not a number", key=key) from None


def thresholds(
    rows: Sequence[Mapping[str, str]],
    key: str,
    group_by: Sequence[str],
    ok: str = "success",
) -> list[Threshold]:
    """The success edge along ``key`` for each combination of ``group_by`` values.

    Args:
        rows: rows of ``sweep.csv``.
        key: the numeric swept key.
        group_by: the other swept keys.
        ok: the boolean column that says a run passed (``success``), or ``not:COLUMN``
            for its negation (``not:fell``: survived). A run that crashed or timed
            out counts as a failure.

    Raises:
        ConfigError: ``key``, ``ok`` or a ``group_by`` key is not a column, or ``key``
            is not numeric.
    """
    negate = ok.startswith("not:")
    ok_column = ok.removeprefix("not:")
    columns = set(rows[0]) if rows else set()
    for name in (key, ok_column, *group_by):
        if rows and name not in columns:
            raise ConfigError(f"'{name}' is not a column of the sweep", key=name, choices=columns)
    groups: dict[tuple[tuple[str, str], ...], list[tuple[float, bool]]] = {}
    for row in rows:
        group = tuple((g, row[g]) for g in group_by)
        finished = row.get("status") in ("succeeded", "failed")
        passed = finished and row.get(ok_column, "").lower() == ("false" if negate else "true")
        groups.setdefault(group, []).append((_number(row[key], key), passed))
    out = []
    for group, runs in sorted(groups.items()):
        runs.sort()
        succeeded = [v for v, ok in runs if ok]
        failed = [v for v, ok in runs if not ok]
        first_failure = min(failed) if failed else None
        below = [v for v in succeeded if first_failure is None or v < first_failure]
        out.append(
            Threshold(
                group=group,
                largest_success=max(succeeded) if succeeded else None,
                all_success_up_to=max(below) if below else None,
                first_failure=first_failure,
                runs=len(runs),
            )
        )
    return out


def format_thresholds(key: str, items: Sequence[Threshold], ok: str = "success") -> str:
    """A Markdown table of :func:`thresholds` (``ok``: the pass criterion, for the header)."""

    def cell(v: float | None) -> str:
        return "-" if v is None else f"{v:g}"

    group_keys = [g for g, _ in items[0].group] if items else []
    passed = "succeeded" if ok == "success" else f"passed ({ok})"
    head = [*group_keys, f"largest {key} {passed}", f"all {passed} up to", "first failure", "runs"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for t in items:
        values = [v for _, v in t.group]
        lines.append(
            "| "
            + " | ".join(
                [
                    *values,
                    cell(t.largest_success),
                    cell(t.all_success_up_to),
                    cell(t.first_failure),
                    str(t.runs),
                ]
            )
            + " |"
        )
    return "\n".join(lines)
