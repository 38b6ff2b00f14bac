"""Recording QPs to disk and loading them back, bit-exact.

File format (``wbc-qp-records`` version 1, described in docs/benchmarks.md):
one ``numpy.savez_compressed`` archive (``.npz``) with

* ``index``: UTF-8 JSON bytes (uint8 array): ``{"format": "wbc-qp-records",
  "version": 1, "records": [entry, ...]}``; an entry holds the sizes ``n``,
  ``n_ineq`` and ``n_eq`` (``null`` when G/h or A/b are None, 0 for an empty
  block), ``has_lb``, ``has_ub``, ``has_x0``, ``P_triu`` (P stored as its upper
  triangle because it is exactly symmetric), the tags and ``meta``;
* ``P``, ``q``, ``G``, ``h``, ``A``, ``b``, ``lb``, ``ub``, ``x0``: float64
  vectors, the concatenation of every record's array flattened row-major (P as
  ``P[triu_indices(n)]`` when ``P_triu``). Offsets follow from the sizes.

A path that is a folder holds shards ``shard_00000.npz``, ... of that format,
read in name order.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterable
from pathlib import Path
from types import TracebackType
from typing import Any

import numpy as np

from wbc.errors import WbcError
from wbc.qpbench.problem import TAG_FIELDS, QPRecord

FORMAT_NAME = "wbc-qp-records"
FORMAT_VERSION = 1
ARRAY_FIELDS = ("P", "q", "G", "h", "A", "b", "lb", "ub", "x0")


class RecordFileError(WbcError):
    """A QP record file is missing, of another format, or truncated."""


def save_records(path: str | Path, records: Iterable[QPRecord]) -> Path:
    """Write records to one ``.npz`` file (written to a temporary file, then renamed)."""
    path = Path(path)
    chunks: dict[str, list[np.ndarray]] = {name: [] for name in ARRAY_FIELDS}
    entries: list[dict[str, Any]] = []
    for rec in records:
        P_triu = bool(np.array_equal(rec.P, rec.P.T))
        P_data = rec.P[np.triu_indices(rec.n)] if P_triu else rec.P.reshape(-1)
        chunks["P"].append(P_data)
        for name in ARRAY_FIELDS[1:]:
            value = getattr(rec, name)
            if value is not None:
                chunks[name].append(np.asarray(value, dtype=np.float64).reshape(-1))
        entry: dict[str, Any] = {
            "n": rec.n,
            "n_ineq": None if rec.G is None else rec.n_ineq,
            "n_eq": None if rec.A is None else rec.n_eq,
            "has_lb": rec.lb is not None,
            "has_ub": rec.ub is not None,
            "has_x0": rec.x0 is not None,
            "P_triu": P_triu,
        }
        entry.update(rec.tags)
        entry["meta"] = dict(rec.meta)
        entries.append(entry)
    index = {"format": FORMAT_NAME, "version": FORMAT_VERSION, "records": entries}
    arrays = {
        name: np.concatenate(parts) if parts else np.zeros(0) for name, parts in chunks.items()
    }
    arrays["index"] = np.frombuffer(json.dumps(index).encode("utf-8"), dtype=np.uint8)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp.npz")
    np.savez_compressed(tmp, **arrays)  # type: ignore[arg-type]
    os.replace(tmp, path)
    return path


def _read_file(path: Path) -> list[QPRecord]:
    try:
        with np.load(path, allow_pickle=False) as data:
            index = json.loads(bytes(data["index"]).decode("utf-8"))
            arrays = {name: data[name] for name in ARRAY_FIELDS}
    except (OSError, KeyError, ValueError) as exc:
        raise RecordFileError(f"{path}: not a {FORMAT_NAME} file ({exc})") from exc
    if index.get("format") != FORMAT_NAME or index.get("version") != FORMAT_VERSION:
        raise RecordFileError(
            f"{path}: format {index.get('format')!r} version {index.get('version')!r}, "
            f"expected {FORMAT_NAME!r} version {FORMAT_VERSION}"
        )
    offsets = dict.fromkeys(ARRAY_FIELDS, 0)

    def take(name: str, size: int) -> np.ndarray:
        start = offsets[name]
        if start + size > arrays[name].size:
            raise RecordFileError(f"{path}: array {name} is truncated")
        offsets[name] = start + size
        return arrays[name][start : start + size].copy()

    records = []
    for e in index["records"]:
        n = int(e["n"])
        if e["P_triu"]:
            P = np.zeros((n, n))
            rows, cols = np.triu_indices(n)
            P[rows, cols] = take("P", rows.size)
            P[cols, rows] = P[rows, cols]
        else:
            P = take("P", n * n).reshape(n, n)
        q = take("q", n)
        G = h = A = b = None
        if e["n_ineq"] is not None:
            G, h = take("G", e["n_ineq"] * n).reshape(-1, n), take("h", e["n_ineq"])
        if e["n_eq"] is not None:
            A, b = take("A", e["n_eq"] * n).reshape(-1, n), take("b", e["n_eq"])
        lb = take("lb", n) if e["has_lb"] else None
        ub = take("ub", n) if e["has_ub"] else None
        x0 = take("x0", n) if e["has_x0"] else None
        tags = {name: e[name] for name in TAG_FIELDS}
        records.append(
            QPRecord(P=P, q=q, G=G, h=h, A=A, b=b, lb=lb, ub=ub, x0=x0, meta=e["meta"], **tags)
        )
    return records


def load_records(path: str | Path) -> list[QPRecord]:
    """Load every record of a ``.npz`` file, or of all shards of a folder, in order.

    Raises:
        RecordFileError: no such file, or not a file of this format.
    """
    path = Path(path)
    if path.is_dir():
        files = sorted(path.glob("*.npz"))
        if not files:
            raise RecordFileError(f"{path}: folder holds no .npz shard")
        return [rec for f in files for rec in _read_file(f)]
    if not path.is_file():
        raise RecordFileError(f"{path}: no such QP record file")
    return _read_file(path)


class QPRecorder:
    """Collects the QPs a controller poses and writes them on :meth:`close`.

    Args:
        path: ``.npz`` file to write; with ``shard_size``, a folder of shards.
        every: keep only ticks with ``tick % every == 0`` (all levels of a kept
            tick are kept; records with ``tick < 0`` are always kept).
        shard_size: if set, write a shard file each time this many records are
            held, so long runs do not keep every QP in memory.

    Use as a context manager, or call :meth:`close` (idempotent) at the end.
    """

    def __init__(self, path: str | Path, every: int = 1, shard_size: int | None = None) -> None:
        if every < 1:
            raise ValueError(f"every must be >= 1, got {every}")
        if shard_size is not None and shard_size < 1:
            raise ValueError(f"shard_size must be >= 1, got {shard_size}")
        self.path = Path(path)
        self.every = every
        self.shard_size = shard_size
        self._pending: list[QPRecord] = []
        self._n_shards = 0
        self.n_written = 0
        self.closed = False

    def add(self, record: QPRecord) -> bool:
        """Keep ``record`` (unless skipped by ``every``); returns True if kept."""
        if self.closed:
            raise RecordFileError(f"{self.path}: recorder is closed")
        if record.tick >= 0 and record.tick % self.every != 0:
            return False
        self._pending.append(record)
        if self.shard_size is not None and len(self._pending) >= self.shard_size:
            self._write_shard()
        return True

    def _write_shard(self) -> None:
        save_records(self.path / f"shard_{self._n_shards:05d}.npz", self._pending)
        self._n_shards += 1
        self.n_written += len(self._pending)
        self._pending = []

    def close(self) -> None:
        """Write what is held; the file exists (possibly empty) after this call."""
        if self.closed:
            return
        if self.shard_size is None:
            save_records(self.path, self._pending)
            self.n_written += len(self._pending)
            self._pending = []
        elif self._pending or self._n_shards == 0:
            self._write_shard()
        self.closed = True

    def __enter__(self) -> QPRecorder:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()
