"""QP records: validation, conversion to qpsolvers, bit-exact files, sharding, every-Nth tick."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wbc.qpbench import InvalidQPRecord, QPRecord, QPRecorder, RecordFileError, load_records
from wbc.qpbench.record import save_records


def random_record(rng: np.random.Generator, tick: int = 0, level: int = 0) -> QPRecord:
    n = int(rng.integers(2, 7))
    M = rng.normal(size=(n, n))
    P = M @ M.T + 1e-3 * np.eye(n)
    if rng.random() < 0.3:
        P = P + 1e-9 * rng.normal(size=(n, n))  # not exactly symmetric: stored in full
    m_in = int(rng.integers(0, 4)) if rng.random() < 0.7 else None
    m_eq = int(rng.integers(0, 3)) if rng.random() < 0.7 else None
    lb = -rng.random(n) if rng.random() < 0.5 else None
    if lb is not None and n > 2:
        lb[0] = -np.inf
    return QPRecord(
        P=P,
        q=rng.normal(size=n),
        G=None if m_in is None else rng.normal(size=(m_in, n)),
        h=None if m_in is None else rng.normal(size=m_in),
        A=None if m_eq is None else rng.normal(size=(m_eq, n)),
        b=None if m_eq is None else rng.normal(size=m_eq),
        lb=lb,
        ub=rng.random(n) if rng.random() < 0.5 else None,
        x0=rng.normal(size=n) if rng.random() < 0.5 else None,
        robot="talos",
        scenario="carry_box",
        phase="lift",
        tick=tick,
        level=level,
        n_levels=3,
        meta={"task": "com", "weight": 0.5, "ok": True, "k": 3},
    )


def test_round_trip_is_bit_exact(tmp_path: Path) -> None:
    rng = np.random.default_rng(0)
    records = [random_record(rng, tick=i // 3, level=i % 3) for i in range(40)]
    path = save_records(tmp_path / "qp.npz", records)
    loaded = load_records(path)
    assert len(loaded) == len(records)
    for a, b in zip(records, loaded, strict=True):
        assert a.equals(b)
        assert (a.G is None) == (b.G is None) and (a.A is None) == (b.A is None)


def test_equals_detects_a_one_ulp_change() -> None:
    rng = np.random.default_rng(1)
    a = random_record(rng)
    b = QPRecord(**{**a.__dict__, "q": np.nextafter(a.q, np.inf)})
    assert not a.equals(b)


def test_recorder_every_and_shards(tmp_path: Path) -> None:
    rng = np.random.default_rng(2)
    records = [random_record(rng, tick=t, level=lv) for t in range(10) for lv in range(2)]
    with QPRecorder(tmp_path / "every.npz", every=3) as recorder:
        kept = [recorder.add(r) for r in records]
    assert sum(kept) == 8  # ticks 0, 3, 6, 9, both levels
    assert [r.tick for r in load_records(tmp_path / "every.npz")] == [0, 0, 3, 3, 6, 6, 9, 9]
    recorder = QPRecorder(tmp_path / "shards", shard_size=7)
    for r in records:
        recorder.add(r)
    recorder.close()
    recorder.close()  # idempotent
    assert len(list((tmp_path / "shards").glob("*.npz"))) == 3
    loaded = load_records(tmp_path / "shards")
    assert all(a.equals(b) for a, b in zip(records, loaded, strict=True))
    with pytest.raises(RecordFileError):
        recorder.add(records[0])


def test_empty_recorder_writes_a_readable_file(tmp_path: Path) -> None:
    QPRecorder(tmp_path / "empty.npz").close()
    assert load_records(tmp_path / "empty.npz") == []


def test_bad_files_raise(tmp_path: Path) -> None:
    with pytest.raises(RecordFileError, match="no such"):
        load_records(tmp_path / "missing.npz")
    np.savez(tmp_path / "other.npz", x=np.zeros(3))
    with pytest.raises(RecordFileError, match="not a"):
        load_records(tmp_path / "other.npz")


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"P": np.eye(3), "q": np.zeros(2)}, "P must have shape"),
        ({"P": np.eye(2), "q": np.zeros(2), "G": np.ones((1, 3)), "h": np.ones(1)}, "G must"),
        ({"P": np.eye(2), "q": np.zeros(2), "G": np.ones((1, 2))}, "G and h"),
        ({"P": np.eye(2), "q": np.zeros(2), "A": np.ones((2, 2)), "b": np.ones(3)}, "b must"),
        ({"P": np.eye(2), "q": np.zeros(2), "lb": np.zeros(3)}, "lb must"),
        ({"P": np.eye(2), "q": np.zeros(2), "x0": np.zeros((2, 2))}, "x0 must be a vector"),
    ],
)
def test_invalid_shapes_name_the_array(kwargs: dict, match: str) -> None:
    with pytest.raises(InvalidQPRecord, match=match):
        QPRecord(**kwargs)


def test_qpsolvers_problem_round_trip() -> None:
    rng = np.random.default_rng(3)
    rec = random_record(rng)
    back = QPRecord.from_problem(rec.to_problem(), x0=rec.x0, **rec.tags, meta=rec.meta)
    assert rec.equals(back)
    # a single constraint row given as a vector is accepted
    one = QPRecord(P=np.eye(2), q=np.zeros(2), G=np.ones(2), h=np.ones(1))
    assert one.n_ineq == 1


@settings(max_examples=25, deadline=None)
@given(
    n=st.integers(1, 6),
    m_in=st.one_of(st.none(), st.integers(0, 4)),
    m_eq=st.one_of(st.none(), st.integers(0, 3)),
    seed=st.integers(0, 2**32 - 1),
    specials=st.booleans(),
)
def test_round_trip_property(
    tmp_path_factory: pytest.TempPathFactory,
    n: int,
    m_in: int | None,
    m_eq: int | None,
    seed: int,
    specials: bool,
) -> None:
    """Any shapes, None or empty blocks, signed zeros, subnormals and infinities survive."""
    rng = np.random.default_rng(seed)
    q = rng.normal(size=n)
    lb = -rng.random(n)
    if specials:
        q[0] = -0.0
        lb[0] = -np.inf
        q[-1] = 5e-324  # smallest subnormal
    rec = QPRecord(
        P=rng.normal(size=(n, n)),  # not symmetric: stored in full
        q=q,
        G=None if m_in is None else rng.normal(size=(m_in, n)),
        h=None if m_in is None else rng.normal(size=m_in),
        A=None if m_eq is None else rng.normal(size=(m_eq, n)),
        b=None if m_eq is None else rng.normal(size=m_eq),
        lb=lb,
        tick=seed % 1000,
    )
    path = tmp_path_factory.mktemp("prop") / "r.npz"
    (back,) = load_records(save_records(path, [rec]))
    assert rec.equals(back)
    assert np.signbit(back.q[0]) == np.signbit(rec.q[0])
