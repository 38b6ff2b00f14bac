"""Known solver limitations, matched against problem features (the data is ``known_issues.yaml``).

The code only computes problem *features* (is P positive definite, are there
infinite bounds, ...); which solver suffers from which feature, and whether to
run it anyway, is data. Adding a known issue is an edit of the YAML file.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache
from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import Field, field_validator

from wbc.config.loader import StrictModel, load_yaml, validate
from wbc.qpbench.problem import QPRecord

KNOWN_ISSUES_FILE = Path(__file__).with_name("known_issues.yaml")


def _not_positive_definite(rec: QPRecord) -> bool:
    try:
        np.linalg.cholesky(rec.P)
    except np.linalg.LinAlgError:
        return True
    return False


def _infinite_bounds(rec: QPRecord) -> bool:
    return any(v is not None and not np.all(np.isfinite(v)) for v in (rec.lb, rec.ub, rec.h, rec.b))


def _redundant_equalities(rec: QPRecord) -> bool:
    return rec.A is not None and rec.n_eq > 0 and np.linalg.matrix_rank(rec.A) < rec.n_eq


#: feature name -> predicate on a record. ``warm_start`` is a property of the run, not the QP.
FEATURES: dict[str, Callable[[QPRecord], bool]] = {
    "P_not_positive_definite": _not_positive_definite,
    "infinite_bounds": _infinite_bounds,
    "empty_inequalities": lambda r: r.G is not None and r.n_ineq == 0,
    "empty_equalities": lambda r: r.A is not None and r.n_eq == 0,
    "no_constraints": lambda r: r.n_ineq == 0 and r.n_eq == 0 and r.lb is None and r.ub is None,
    "redundant_equalities": _redundant_equalities,
}
RUN_FEATURES = ("warm_start",)


class KnownIssue(StrictModel):
    """One known limitation: these solvers, on problems with this feature."""

    solvers: list[str] = Field(min_length=1)
    when: str
    action: Literal["note", "skip"]
    reason: str

    @field_validator("when")
    @classmethod
    def _known_feature(cls, value: str) -> str:
        valid = (*FEATURES, *RUN_FEATURES)
        if value not in valid:
            raise ValueError(f"unknown feature '{value}', expected one of {', '.join(valid)}")
        return value


class KnownIssuesFile(StrictModel):
    issues: list[KnownIssue]


@cache
def load_known_issues(path: str | Path = KNOWN_ISSUES_FILE) -> tuple[KnownIssue, ...]:
    """Parse and validate a known-issues file (the packaged one by default)."""
    return tuple(validate(KnownIssuesFile, load_yaml(path), file=path).issues)


def problem_features(rec: QPRecord) -> frozenset[str]:
    """Names of the features of ``FEATURES`` that ``rec`` has."""
    return frozenset(name for name, predicate in FEATURES.items() if predicate(rec))


def matching_issues(
    solver: str,
    features: frozenset[str],
    warm_start: bool,
    issues: tuple[KnownIssue, ...] | None = None,
) -> list[KnownIssue]:
    """Known issues of ``solver`` that apply to a problem with ``features`` in this run."""
    issues = load_known_issues() if issues is None else issues
    active = features | ({"warm_start"} if warm_start else set())
    return [i for i in issues if solver in i.solvers and i.when in active]
