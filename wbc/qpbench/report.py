"""Markdown report and JSON summary of a benchmark run, with the machine it ran on.

``write_report`` replaces the text between the markers ``<!-- qpbench-report:begin -->``
and ``<!-- qpbench-report:end -->`` of an existing file (so docs/benchmarks.md
keeps its hand-written part), or writes a new file holding only the report.
"""

from __future__ import annotations

import datetime as dt
from collections.abc import Sequence
from pathlib import Path

from wbc.qpbench.machine import machine_info
from wbc.qpbench.markdown import fmt, start_name, table
from wbc.qpbench.results import ResultRow
from wbc.qpbench.sections import (
    fastest_section,
    known_issues_section,
    level_section,
    summary_section,
    worst_section,
)
from wbc.qpbench.settings import load_settings
from wbc.qpbench.stats import SHIFT_US, counted, fastest_by_slice, summarize
from wbc.qpbench.summary import penalty_of
from wbc.qpbench.testsets import TestSet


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
        *table(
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
        *table(["solver", *solvers], [["version", *(info["solvers"][s] for s in solvers)]]),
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
    out += table(["test set", "problems", "sizes", "description"], ts_rows)
    out += ["", "### Settings groups", ""]
    out += table(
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
    out += summary_section(summaries, fastest_by_slice(rows, penalty_of))
    for group in settings.groups:
        for warm in (False, True):
            sel = [s for s in summaries if s.settings == group and s.warm_start == warm]
            if not sel:
                continue
            out += [f"### Results: {group}, {start_name(warm)} start", ""]
            out += table(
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
                        fmt(s.shgeom_runtime_us, "us"),
                        fmt(s.shgeom_ratio, "ratio"),
                        fmt(s.p50_runtime_us, "us"),
                        fmt(s.p99_runtime_us, "us"),
                        fmt(s.max_primal_residual),
                        fmt(s.max_dual_residual),
                        fmt(s.max_duality_gap),
                        f"{s.n_inaccurate}/{s.n_not_found}/{s.n_timeout}/"
                        f"{s.n_exception + s.n_known_issue}",
                    ]
                    for s in sel
                ],
            )
            out.append("")
    out += level_section(rows, solvers)
    out += fastest_section(rows, solvers)
    out += worst_section(rows)
    out += known_issues_section(rows)
    return "\n".join(out) + "\n"


def markers(block: str = "") -> tuple[str, str]:
    """Begin and end markers of a report block (``block`` names one of several in a file)."""
    name = f"qpbench-report:{block}" if block else "qpbench-report"
    return f"<!-- {name}:begin -->", f"<!-- {name}:end -->"


def write_report(path: str | Path, text: str, block: str = "") -> Path:
    """Write ``text`` between the markers of ``block`` in ``path``.

    The rest of an existing file is kept; a file without these markers gets the
    block appended at its end; a missing file is created.
    """
    path = Path(path)
    begin, end = markers(block)
    section = f"{begin}\n{text}{end}\n"
    if path.exists():
        old = path.read_text()
        if begin in old and end in old:
            head, rest = old.split(begin, 1)
            tail = rest.split(end, 1)[1].lstrip("\n")
            path.write_text(head + section + tail)
        else:
            path.write_text(old.rstrip("\n") + "\n\n" + section)
        return path
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("# QP solver benchmark\n\n" + section)
    return path
