"""The results file: CSV with a fixed schema, one row per (problem, solver, settings, warm start).

Rows are appended and flushed one by one, so an interrupted run keeps its work
and ``--resume`` skips the rows already present (same test set, problem,
solver, settings group and warm start). A file with another header is refused
rather than mixed.
"""

from __future__ import annotations

import csv
import math
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Any, TextIO

from wbc.errors import WbcError

#: Statuses of a row. Only ``success`` counts as a solved problem.
STATUSES = (
    "success",  # solution found, residuals within tolerance (or infeasibility detected on a QP
    # tagged meta["expected"] = "infeasible")
    "inaccurate",  # solver found a solution, some residual is above tolerance
    "not_found",  # solver reported failure (infeasible, max iterations, ...)
    "timeout",  # the solve took longer than the settings group's time limit
    "exception",  # the backend raised
    "known_issue",  # not run: a known issue with action "skip" applies
    "no_warm_start",  # warm-start row of a problem recorded without x0 (not counted)
)


@dataclass
class ResultRow:
    """One solve. Runtimes in [us]; residuals in the units of the QP (inf if undefined)."""

    testset: str
    problem: str
    robot: str
    scenario: str
    phase: str
    tick: int
    level: int
    n_levels: int
    n: int
    n_eq: int
    n_ineq: int
    solver: str
    settings: str
    warm_start: bool
    status: str
    success: bool
    found: bool
    runtime_us: float
    primal_residual: float
    dual_residual: float
    duality_gap: float
    objective: float
    known_issues: str  # "; "-separated reasons of the known issues that apply
    message: str  # exception text or first solver warning

    @property
    def key(self) -> tuple[str, str, str, str, bool]:
        return (self.testset, self.problem, self.solver, self.settings, self.warm_start)


COLUMNS = tuple(f.name for f in fields(ResultRow))
_TYPES: dict[str, Any] = {f.name: f.type for f in fields(ResultRow)}


def _parse(name: str, text: str) -> Any:
    kind = _TYPES[name]
    if kind == "bool":
        return text == "True"
    if kind == "int":
        return int(text)
    if kind == "float":
        return float(text)
    return text


def _format(value: Any) -> str:
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else str(value)
    return str(value)


class ResultsFileError(WbcError):
    """The results file has another schema or cannot be parsed."""


def read_results(path: str | Path) -> list[ResultRow]:
    """All rows of a results file (empty list if the file does not exist)."""
    path = Path(path)
    if not path.exists():
        return []
    with path.open(newline="") as f:
        reader = csv.DictReader(f)
        if tuple(reader.fieldnames or ()) != COLUMNS:
            raise ResultsFileError(
                f"{path}: columns {reader.fieldnames} differ from the schema {list(COLUMNS)}; "
                "use another --results file"
            )
        try:
            return [ResultRow(**{k: _parse(k, v) for k, v in row.items()}) for row in reader]
        except (TypeError, ValueError) as exc:
            raise ResultsFileError(f"{path}: line {reader.line_num}: {exc}") from exc


class ResultsWriter:
    """Appends rows to a results file, writing the header if the file is new.

    Args:
        path: CSV file.
        resume: keep existing rows (and skip them, see :meth:`done`); otherwise
            the file is truncated.
    """

    def __init__(self, path: str | Path, resume: bool = False) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        existing = read_results(self.path) if resume else []
        self.rows: list[ResultRow] = list(existing)
        self._done = {row.key for row in existing}
        new_file = not (resume and self.path.exists() and self.path.stat().st_size > 0)
        self._file: TextIO = self.path.open("w" if new_file else "a", newline="")
        self._writer = csv.DictWriter(self._file, fieldnames=COLUMNS)
        if new_file:
            self._writer.writeheader()
            self._file.flush()

    def done(self, key: tuple[str, str, str, str, bool]) -> bool:
        """True if a row with this key is already in the file."""
        return key in self._done

    def write(self, row: ResultRow) -> None:
        self._writer.writerow({k: _format(v) for k, v in asdict(row).items()})
        self._file.flush()
        self.rows.append(row)
        self._done.add(row.key)

    def close(self) -> None:
        self._file.close()

    def __enter__(self) -> ResultsWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
