"""Test sets of the QP benchmark: named, described, tagged collections of QP records.

* built-in sets, generated on the fly from the robot models (a second or two):
  ``talos_builtin``, ``g1_builtin`` and ``builtin`` (both), see
  :mod:`wbc.qpbench.generate`; ``tiny`` holds a few QPs with analytic solutions;
* recorded sets ``squat``, ``lift_box``, ``carry_box``, ``carry_box_g1``: QPs saved by
  ``wbc run SCENARIO --set controller.engine=wbc --record-qp FILE``, built into
  :data:`TESTSET_DIR` by ``wbc bench solvers --build SCENARIO``;
* any ``.npz`` record file or folder of shards, given by path.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from wbc.errors import ConfigError, WbcError
from wbc.qpbench.generate import generate_builtin
from wbc.qpbench.ik_replay import replay_builtin
from wbc.qpbench.problem import QPRecord
from wbc.qpbench.record import QPRecorder, load_records

#: Where ``--build`` writes recorded test sets (override with WBC_QPBENCH_DIR).
TESTSET_DIR = Path(os.environ.get("WBC_QPBENCH_DIR", "runs/qpbench")) / "testsets"
#: Reference solvers of the ``builtin_piqp_reference`` variant (see generate.py).
PIQP_REFERENCE = ("piqp", "clarabel")
#: Scenarios whose recorded runs make test sets (``stand``'s QPs, one stand phase, are
#: those of the ``stand`` phases of these runs).
RECORDED_SCENARIOS = ("squat", "lift_box", "carry_box", "carry_box_g1")


@dataclass
class TestSet:
    """A named collection of QPs.

    Args:
        name: short name, used in result rows (e.g. ``"talos_builtin"``).
        description: one sentence for the report.
        load: callable returning the records (called once, then cached).
        tags: free tags of the whole set (e.g. ``{"source": "builtin"}``).
    """

    __test__ = False  # not a pytest class despite the name

    name: str
    description: str
    load: Callable[[], list[QPRecord]]
    tags: dict[str, str] = field(default_factory=dict)
    _records: list[QPRecord] | None = field(default=None, repr=False)

    @property
    def records(self) -> list[QPRecord]:
        if self._records is None:
            self._records = list(self.load())
        return self._records

    def __iter__(self) -> Iterator[QPRecord]:
        return iter(self.records)

    def __len__(self) -> int:
        return len(self.records)

    def problems(self) -> Iterator[tuple[str, QPRecord]]:
        """(problem id, record) pairs; the id is stable for a deterministic set."""
        for i, rec in enumerate(self.records):
            yield problem_id(i, rec), rec


def problem_id(index: int, rec: QPRecord) -> str:
    """``"0042-talos-squat-t3-l1"``: index in the set, robot, phase, tick, level."""
    return f"{index:04d}-{rec.robot or 'robot'}-{rec.phase or 'phase'}-t{rec.tick}-l{rec.level}"


def tiny_records() -> list[QPRecord]:
    """Small QPs with analytic solutions (see tests/test_qpbench_harness.py).

    * ``box``: min 1/2 |x - c|^2 over the box [-1, 1]^3: x* = clip(c, -1, 1);
    * ``equality``: min 1/2 |x|^2 s.t. sum(x) = 3 (n = 3): x* = (1, 1, 1);
    * ``inequality``: min 1/2 |x - (2, 2)|^2 s.t. x_0 + x_1 <= 2: x* = (1, 1);
    * ``infeasible``: x_0 + x_1 = 3 with 0 <= x <= 1: no solution; tagged
      ``meta["expected"] = "infeasible"``, so that reporting failure is the success.
    """
    c = np.array([2.0, -0.5, -3.0])
    eye3 = np.eye(3)
    return [
        QPRecord(P=eye3, q=-c, lb=-np.ones(3), ub=np.ones(3), x0=np.zeros(3), phase="box"),
        QPRecord(
            P=eye3,
            q=np.zeros(3),
            A=np.ones((1, 3)),
            b=np.array([3.0]),
            x0=np.zeros(3),
            phase="equality",
        ),
        QPRecord(
            P=np.eye(2),
            q=np.array([-2.0, -2.0]),
            G=np.ones((1, 2)),
            h=np.array([2.0]),
            x0=np.zeros(2),
            phase="inequality",
        ),
        QPRecord(
            P=np.eye(2),
            q=np.zeros(2),
            A=np.ones((1, 2)),
            b=np.array([3.0]),
            lb=np.zeros(2),
            ub=np.ones(2),
            x0=np.zeros(2),
            phase="infeasible",
            meta={"expected": "infeasible"},
        ),
    ]


def _tagged_tiny() -> list[QPRecord]:
    records = tiny_records()
    for rec in records:
        rec.robot, rec.scenario = "none", "tiny"
    return records


def builtin_testsets() -> dict[str, TestSet]:
    """The test sets that need nothing but the robot models."""
    sets = {
        "tiny": TestSet("tiny", "QPs with analytic solutions (harness check)", _tagged_tiny),
        "builtin": TestSet(
            "builtin",
            "whole-body IK cascades on Talos and G1 (stand, squat, reach, carry; 3 levels)",
            lambda: generate_builtin("talos") + generate_builtin("g1"),
            {"source": "builtin"},
        ),
    }
    sets["builtin_piqp_reference"] = TestSet(
        "builtin_piqp_reference",
        "as builtin, but with PIQP (interior point) computing the optima bound into lower levels",
        lambda: (
            generate_builtin("talos", reference=PIQP_REFERENCE)
            + generate_builtin("g1", reference=PIQP_REFERENCE)
        ),
        {"source": "builtin", "reference": "piqp"},
    )
    sets["ik"] = TestSet(
        "ik",
        "QPs of the wbc.ik cascade (stand, squat, carry stacks), kinematic replay, Talos and G1",
        lambda: replay_builtin("talos") + replay_builtin("g1"),
        {"source": "ik_replay"},
    )
    for robot, label in (("talos", "Talos (nv = 38)"), ("g1", "Unitree G1 (nv = 35)")):
        sets[f"{robot}_builtin"] = TestSet(
            f"{robot}_builtin",
            f"whole-body IK cascades on {label}: stand, squat, reach, carry; 3 levels",
            lambda robot=robot: generate_builtin(robot),  # type: ignore[misc]
            {"source": "builtin", "robot": robot},
        )
        sets[f"ik_{robot}"] = TestSet(
            f"ik_{robot}",
            f"QPs of the wbc.ik cascade on {label}: stand, squat, carry stacks, kinematic replay",
            lambda robot=robot: replay_builtin(robot),  # type: ignore[misc]
            {"source": "ik_replay", "robot": robot},
        )
    return sets


def recorded_path(scenario: str) -> Path:
    """Record file of a recorded test set."""
    return TESTSET_DIR / f"{scenario}.npz"


def get_testset(name_or_path: str) -> TestSet:
    """A test set by name (built-in or recorded) or by path of a record file/folder.

    Raises:
        ConfigError: unknown name (lists the valid ones) or recorded set not built yet.
    """
    builtin = builtin_testsets()
    if name_or_path in builtin:
        return builtin[name_or_path]
    path = Path(name_or_path)
    if name_or_path in RECORDED_SCENARIOS:
        path = recorded_path(name_or_path)
        if not path.exists():
            raise ConfigError(
                f"test set '{name_or_path}' is not built yet; build it with: "
                f"wbc bench solvers --build {name_or_path}"
            )
    if path.exists():
        return TestSet(
            path.stem,
            f"QPs recorded in {path}",
            lambda: load_records(path),
            {"source": "recorded", "path": str(path)},
        )
    raise ConfigError(
        f"unknown test set '{name_or_path}' (not a name, nor an existing file)",
        choices=[*builtin, *RECORDED_SCENARIOS],
    )


def build_recorded(scenario: str, every: int = 1) -> Path:
    """Record the QPs of a task scenario into :func:`recorded_path`.

    It makes the calls of ``wbc run SCENARIO --set controller.engine=wbc --record-qp FILE
    [--record-every N] --quiet`` (:mod:`wbc.cli.run`) without going through the CLI,
    which sits above the benchmark (:mod:`wbc.layers`). A run that fails (e.g. the robot
    falls) still records its QPs: they are a test set too.

    Raises:
        ConfigError: the scenario is invalid or poses no QP (no ``phases:``), or ``every``
            is below 1.
        WbcError: the run recorded nothing.
    """
    import tempfile

    from wbc.control.runner import run_scenario
    from wbc.scenario.load import load_scenario

    if every < 1:
        raise ConfigError(f"--record-every must be at least 1, not {every}")
    task = load_scenario(scenario, ["controller.engine=wbc"])
    out = recorded_path(scenario)
    out.parent.mkdir(parents=True, exist_ok=True)
    run_dir = Path(tempfile.mkdtemp(prefix=f"wbc-record-{scenario}-"))
    recorder = QPRecorder(out, every=every)
    try:
        run_scenario(task, run_dir, quiet=True, recorder=recorder)
    finally:
        recorder.close()
    if not out.exists():
        raise WbcError(f"recording the QPs of '{scenario}' into {out} recorded nothing")
    return out
