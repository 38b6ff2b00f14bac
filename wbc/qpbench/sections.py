"""Sections of the Markdown report: summary, per level, fastest per slice, worst, known issues."""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence

from wbc.qpbench.known_issues import load_known_issues
from wbc.qpbench.markdown import fmt, start_name, table
from wbc.qpbench.results import ResultRow
from wbc.qpbench.settings import load_settings
from wbc.qpbench.stats import FastestEntry, SolverSummary, fastest_by_slice, worst_problems
from wbc.qpbench.summary import penalty_of


def summary_section(summaries: list[SolverSummary], slices: list[FastestEntry]) -> list[str]:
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
                f"; next: {sel[1].name} ({fmt(sel[1].shgeom_ratio, 'ratio')}x)"
                if len(sel) > 1
                else ""
            )
            out.append(
                f"* **{group}, {start_name(warm)} start**: fastest {best.name} "
                f"(shgeom {fmt(best.shgeom_runtime_us, 'us')} us, "
                f"success {100 * best.success_rate:.1f}%){runner_up}; fastest on "
                + ", ".join(
                    f"{n}/{n_slices} robot-phase slices for {s}" for s, n in wins.most_common()
                )
                + f"; 100% success: {', '.join(perfect) or 'none'}."
            )
    return [*out, ""]


def level_section(rows: Sequence[ResultRow], solvers: list[str]) -> list[str]:
    """Success rate per priority level: lower levels carry the optima of the higher ones."""
    levels = sorted({r.level for r in rows})
    if len(levels) < 2:
        return []
    out = [
        "### Success rate per priority level",
        "",
        "Level k > 0 is solved under the optima of the levels above it (as equality rows in "
        "the built-in sets, as a null-space restriction in the wbc.ik sets).",
        "",
    ]
    body = []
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
                body.append([solver, group, start_name(warm), *cells])
    out += table(["solver", "settings", "start", *(f"level {lv}" for lv in levels)], body)
    return [*out, ""]


def fastest_section(rows: Sequence[ResultRow], solvers: list[str]) -> list[str]:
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
            out += [f"#### {group}, {start_name(warm)} start", ""]
            out += table(
                ["robot", "phase", "problems", "fastest", "shgeom [us]", *solvers],
                [
                    [
                        e.robot,
                        e.phase,
                        str(e.n_problems),
                        f"**{e.fastest}**",
                        fmt(e.shgeom_runtime_us[e.fastest], "us"),
                        *(fmt(e.ratios[s], "ratio") if s in e.ratios else "-" for s in solvers),
                    ]
                    for e in sel
                ],
            )
            out.append("")
    return out


def worst_section(rows: Sequence[ResultRow]) -> list[str]:
    out = [
        "### Worst problems",
        "",
        "Per solver, settings and start, the two worst problems: failures first, then slowest.",
        "",
    ]
    body = []
    for r in worst_problems(rows, per_solver=2):
        body.append(
            [
                r.solver,
                r.settings,
                start_name(r.warm_start),
                r.problem,
                r.status,
                fmt(r.runtime_us, "us"),
                fmt(r.primal_residual),
                fmt(r.dual_residual),
                fmt(r.duality_gap),
                r.message.replace("|", "/")[:80],
            ]
        )
    out += table(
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
        body,
    )
    return [*out, ""]


def known_issues_section(rows: Sequence[ResultRow]) -> list[str]:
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
    body = []
    for issue in load_known_issues():
        for solver in issue.solvers:
            n = hits.get((solver, issue.when), 0)
            body.append([solver, issue.when, issue.action, str(n), issue.reason])
    out += table(["solver", "when", "action", "rows annotated", "reason"], body)
    return [*out, ""]
