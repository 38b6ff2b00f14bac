"""Markdown report and JSON summary of a benchmark run, with the machine it ran on.

``write_report`` replaces the text between the markers ``<!-- qpbench-report:begin -->``
and ``<!-- qpbench-report:end -->`` of an existing file (so docs/benchmarks.md
keeps its hand-written part), or writes a new file holding only the report.
"""

from __future__ import annotations

import datetime as dt
import json
import math
import os
import platform
from collections import Counter
from collections.abc import Sequence
from dataclasses import asdict
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np
import qpsolvers

from wbc.qpbench.known_issues import load_known_issues
from wbc.qpbench.results import ResultRow
from wbc.qpbench.settings import load_settings
from wbc.qpbench.stats import (
    DEFAULT_PENALTY_US,
    SHIFT_US,
    FastestEntry,
    SolverSummary,
    counted,
    fastest_by_slice,
    summarize,
    worst_problems,
)
from wbc.qpbench.testsets import TestSet

BEGIN, END = "<!-- qpbench-report:begin -->", "<!-- qpbench-report:end -->"


def cpu_model() -> str:
    """CPU model name from /proc/cpuinfo (Linux), else ``platform.processor()``."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.lower().startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def _version(dist: str | None) -> str:
    if not dist:
        return "?"
    try:
        return metadata.version(dist)
    except metadata.PackageNotFoundError:
        return "not installed"


def _load_average() -> str:
    """1, 5 and 15 min load averages: other processes on the machine skew runtimes."""
    try:
        return " / ".join(f"{v:.2f}" for v in os.getloadavg())
    except OSError:
        return "?"


def machine_info(solvers: Sequence[str]) -> dict[str, Any]:
    """CPU, cores, OS, Python and package versions (solvers as named in settings.yaml)."""
    table = load_settings().solvers
    return {
        "cpu": cpu_model(),
        "cores": os.cpu_count(),
        "os": f"{platform.system()} {platform.release()}",
        "load_average": _load_average(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "qpsolvers": qpsolvers.__version__,
        "solvers": {s: _version(table[s].package if s in table else s) for s in solvers},
    }


def penalty_of(settings: str) -> float:
    """Runtime [us] counted for a failure in a settings group: its time limit."""
    group = load_settings().groups.get(settings)
    limit = group.time_limit if group else None
    return limit * 1e6 if limit else DEFAULT_PENALTY_US


def _clean(value: Any) -> Any:
    """JSON-safe copy: non-finite floats become null."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_clean(v) for v in value]
    return value


def summary_json(
    rows: Sequence[ResultRow], testsets: Sequence[TestSet], command: str
) -> dict[str, Any]:
    """The ``--json`` summary: ``solvers`` (one entry per solver, settings, warm start) and more."""
    solvers = sorted({r.solver for r in rows})
    return _clean(
        {
            "command": command,
            "date": dt.datetime.now(dt.timezone.utc).isoformat(timespec="seconds"),
            "machine": machine_info(solvers),
            "testsets": [{"name": t.name, "n_problems": len(t), "tags": t.tags} for t in testsets],
            "settings": {k: v.model_dump() for k, v in load_settings().groups.items()},
            "shift_us": SHIFT_US,
            "solvers": [asdict(s) for s in summarize(rows, penalty_of)],
            "fastest": [asdict(f) for f in fastest_by_slice(rows, penalty_of)],
        }
    )


def _fmt(value: float, kind: str = "g") -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "inf" if value == math.inf else "-"
    if kind == "us":
        return f"{value:.1f}" if value < 1e4 else f"{value:.3g}"
    if kind == "ratio":
        return f"{value:.1f}" if value < 100 else f"{value:.0f}"
    return f"{value:.1e}"


def _table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return lines


def _start(warm: bool) -> str:
    return "warm" if warm else "cold"


def markdown_report(rows: Sequence[ResultRow], testsets: Sequence[TestSet], command: str) -> str:
    """The Markdown report of a run."""
    rows = counted(rows)
    solvers = sorted({r.solver for r in rows})
    info = machine_info(solvers)
    settings = load_settings()
    date = dt.datetime.now(dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    out = [
        f"Run on {date} with:",
        "",
        f"    {command}",
        "",
        "### Machine",
        "",
        *_table(
            ["CPU", "cores", "load avg (1/5/15 min)", "OS", "Python", "numpy", "qpsolvers"],
            [
                [
                    info["cpu"],
                    str(info["cores"]),
                    info["load_average"],
                    info["os"],
                    info["python"],
                    info["numpy"],
                    info["qpsolvers"],
                ]
            ],
        ),
        "",
        *_table(["solver", *solvers], [["version", *(info["solvers"][s] for s in solvers)]]),
        "",
        "### Test sets",
        "",
    ]
    ts_rows = []
    for t in testsets:
        ns = sorted({(r.n, r.n_eq, r.n_ineq) for r in t})
        sizes = f"n {min(s[0] for s in ns)}-{max(s[0] for s in ns)}, " if ns else ""
        sizes += f"eq {min(s[1] for s in ns)}-{max(s[1] for s in ns)}, " if ns else ""
        sizes += f"ineq {min(s[2] for s in ns)}-{max(s[2] for s in ns)}" if ns else ""
        ts_rows.append([t.name, str(len(t)), sizes, t.description])
    out += _table(["test set", "problems", "sizes", "description"], ts_rows)
    out += ["", "### Settings groups", ""]
    out += _table(
        [
            "group",
            "eps_abs",
            "eps_rel",
            "time limit [s]",
            "success tolerance (primal / dual / gap)",
        ],
        [
            [
                name,
                str(g.eps_abs),
                str(g.eps_rel),
                str(g.time_limit),
                f"{g.tolerance.primal:g} / {g.tolerance.dual:g} / {g.tolerance.gap:g}",
            ]
            for name, g in settings.groups.items()
            if any(r.settings == name for r in rows)
        ],
    )
    out += [
        "",
        "A solve succeeds when the solver reports a solution and the primal residual, dual "
        "residual and duality gap, recomputed from the problem and the returned primal-dual "
        "solution, are all within the group's tolerance, within its time limit. "
        f"Runtimes are wall times of `qpsolvers.solve_problem`. *shgeom* is the shifted "
        f"geometric mean (shift {SHIFT_US:g} us) over all problems with each failure counted "
        "at the time limit; *ratio* is a solver's shgeom over the best one of the same table. "
        "p50 / p99 are over measured runtimes (failures included); max residuals are over the "
        "solves where the solver reported a solution.",
        "",
    ]
    summaries = summarize(rows, penalty_of)
    out += _summary_section(summaries, fastest_by_slice(rows, penalty_of))
    for group in settings.groups:
        for warm in (False, True):
            sel = [s for s in summaries if s.settings == group and s.warm_start == warm]
            if not sel:
                continue
            out += [f"### Results: {group}, {_start(warm)} start", ""]
            out += _table(
                [
                    "solver",
                    "success",
                    "shgeom [us]",
                    "ratio",
                    "p50 [us]",
                    "p99 [us]",
                    "max primal",
                    "max dual",
                    "max gap",
                    "failures (inacc/not found/timeout/exc)",
                ],
                [
                    [
                        s.name,
                        f"{100 * s.success_rate:.1f}%",
                        _fmt(s.shgeom_runtime_us, "us"),
                        _fmt(s.shgeom_ratio, "ratio"),
                        _fmt(s.p50_runtime_us, "us"),
                        _fmt(s.p99_runtime_us, "us"),
                        _fmt(s.max_primal_residual),
                        _fmt(s.max_dual_residual),
                        _fmt(s.max_duality_gap),
                        f"{s.n_inaccurate}/{s.n_not_found}/{s.n_timeout}/"
                        f"{s.n_exception + s.n_known_issue}",
                    ]
                    for s in sel
                ],
            )
            out.append("")
    out += _level_section(rows, solvers)
    out += _fastest_section(rows, solvers)
    out += _worst_section(rows)
    out += _known_issues_section(rows)
    return "\n".join(out) + "\n"


def _summary_section(summaries: list[SolverSummary], slices: list[FastestEntry]) -> list[str]:
    """One line per settings group and start: who ranks first, who never fails."""
    out = ["### Summary", ""]
    for group in load_settings().groups:
        for warm in (False, True):
            sel = [s for s in summaries if s.settings == group and s.warm_start == warm]
            if not sel:
                continue
            best = sel[0]  # summaries are sorted by shgeom
            perfect = [s.name for s in sel if s.n_success == s.n_problems]
            wins = Counter(
                e.fastest for e in slices if e.settings == group and e.warm_start == warm
            )
            n_slices = sum(wins.values())
            runner_up = (
                f"; next: {sel[1].name} ({_fmt(sel[1].shgeom_ratio, 'ratio')}x)"
                if len(sel) > 1
                else ""
            )
            out.append(
                f"* **{group}, {_start(warm)} start**: fastest {best.name} "
                f"(shgeom {_fmt(best.shgeom_runtime_us, 'us')} us, "
                f"success {100 * best.success_rate:.1f}%){runner_up}; fastest on "
                + ", ".join(
                    f"{n}/{n_slices} robot-phase slices for {s}" for s, n in wins.most_common()
                )
                + f"; 100% success: {', '.join(perfect) or 'none'}."
            )
    return [*out, ""]


def _level_section(rows: Sequence[ResultRow], solvers: list[str]) -> list[str]:
    """Success rate per priority level: lower levels carry the optima of the higher ones."""
    levels = sorted({r.level for r in rows})
    if len(levels) < 2:
        return []
    out = [
        "### Success rate per priority level",
        "",
        "Level k > 0 keeps the optimum of level k - 1 as equality constraints: more, and "
        "often degenerate, constraints.",
        "",
    ]
    table = []
    for group in load_settings().groups:
        for warm in (False, True):
            for solver in solvers:
                sel = [
                    r
                    for r in rows
                    if r.solver == solver and r.settings == group and r.warm_start == warm
                ]
                if not sel:
                    continue
                cells = []
                for level in levels:
                    at = [r for r in sel if r.level == level]
                    ok = sum(r.success for r in at)
                    cells.append(f"{100 * ok / len(at):.1f}%" if at else "-")
                table.append([solver, group, _start(warm), *cells])
    out += _table(["solver", "settings", "start", *(f"level {lv}" for lv in levels)], table)
    return [*out, ""]


def _fastest_section(rows: Sequence[ResultRow], solvers: list[str]) -> list[str]:
    out = [
        "### Fastest solver per robot and phase",
        "",
        "Each cell is the solver's shgeom on that slice divided by the fastest one's "
        "(1.0 = fastest), measured in this run; failures count at the time limit.",
        "",
    ]
    entries = fastest_by_slice(rows, penalty_of)
    for group in load_settings().groups:
        for warm in (False, True):
            sel = [e for e in entries if e.settings == group and e.warm_start == warm]
            if not sel:
                continue
            out += [f"#### {group}, {_start(warm)} start", ""]
            out += _table(
                ["robot", "phase", "problems", "fastest", "shgeom [us]", *solvers],
                [
                    [
                        e.robot,
                        e.phase,
                        str(e.n_problems),
                        f"**{e.fastest}**",
                        _fmt(e.shgeom_runtime_us[e.fastest], "us"),
                        *(_fmt(e.ratios[s], "ratio") if s in e.ratios else "-" for s in solvers),
                    ]
                    for e in sel
                ],
            )
            out.append("")
    return out


def _worst_section(rows: Sequence[ResultRow]) -> list[str]:
    out = [
        "### Worst problems",
        "",
        "Per solver, settings and start, the two worst problems: failures first, then slowest.",
        "",
    ]
    table = []
    for r in worst_problems(rows, per_solver=2):
        table.append(
            [
                r.solver,
                r.settings,
                _start(r.warm_start),
                r.problem,
                r.status,
                _fmt(r.runtime_us, "us"),
                _fmt(r.primal_residual),
                _fmt(r.dual_residual),
                _fmt(r.duality_gap),
                r.message.replace("|", "/")[:80],
            ]
        )
    out += _table(
        [
            "solver",
            "settings",
            "start",
            "problem",
            "status",
            "runtime [us]",
            "primal",
            "dual",
            "gap",
            "message",
        ],
        table,
    )
    return [*out, ""]


def _known_issues_section(rows: Sequence[ResultRow]) -> list[str]:
    hits = Counter(
        (r.solver, reason.split(":", 1)[0])
        for r in rows
        for reason in r.known_issues.split("; ")
        if reason
    )
    out = [
        "### Known solver issues (wbc/qpbench/known_issues.yaml)",
        "",
    ]
    table = []
    for issue in load_known_issues():
        for solver in issue.solvers:
            n = hits.get((solver, issue.when), 0)
            table.append([solver, issue.when, issue.action, str(n), issue.reason])
    out += _table(["solver", "when", "action", "rows annotated", "reason"], table)
    return [*out, ""]


def write_report(path: str | Path, text: str) -> Path:
    """Write ``text`` between the report markers of ``path`` (or as a new file)."""
    path = Path(path)
    block = f"{BEGIN}\n{text}{END}\n"
    if path.exists():
        old = path.read_text()
        if BEGIN in old and END in old:
            head, rest = old.split(BEGIN, 1)
            tail = rest.split(END, 1)[1].lstrip("\n")
            path.write_text(head + block + tail)
            return path
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("# QP solver benchmark\n\n" + block)
    return path


def write_json(path: str | Path, summary: dict[str, Any]) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(summary, indent=2) + "\n")
    return path
