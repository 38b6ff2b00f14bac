"""The per-tick log of a run (``log.npz``) and the metrics file (``metrics.json``).

Log format: a compressed NumPy archive (``numpy.savez_compressed``). Each entry
is one named column with one row per logged tick: shape (T,) for scalars,
(T, k) for vectors (e.g. ``q`` is (T, nq)). Every log has ``time`` [s]. Column
names say what they hold; columns taken from the simulator's ground truth
start with ``true_``. Units are SI ([m], [N], [N m], [rad], [s]). A JSON string
entry ``_meta`` holds the robot name, joint names and a description of the
columns. Read it with::

    log = np.load("log.npz")                 # log["time"], log["zmp"], ...
    df = wbc.sim.log.to_dataframe("log.npz") # pandas, vectors split into zmp_0, zmp_1, ...
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from wbc.errors import SimulationError


class LogWriter:
    """Collects named columns tick by tick and saves them as ``log.npz``.

    Args:
        meta: JSON-serialisable description stored in the ``_meta`` entry.
    """

    def __init__(self, meta: dict[str, Any] | None = None) -> None:
        self.meta = dict(meta or {})
        self._columns: dict[str, list[Any]] = {}
        self._text: set[str] = set()  # the text columns (numpy ``U`` dtype)
        self._rows = 0

    def __len__(self) -> int:
        return self._rows

    def record(self, **columns: float | np.ndarray) -> None:
        """Append one row; every row must hold the same column names. Values are stored as
        floats, except text arrays (numpy ``U`` dtype, e.g. constraint names)."""
        if self._rows and columns.keys() != self._columns.keys():
            missing = set(self._columns) ^ set(columns)
            raise SimulationError(f"log row has different columns: {sorted(missing)}")
        store = self._columns
        for name, value in columns.items():
            # a float or a float array is kept as it is (np.asarray(value, dtype=float) would
            # return the same array; arrays() converts the floats): the other values now
            if type(value) is not float and not (
                type(value) is np.ndarray and value.dtype == np.float64
            ):
                if isinstance(value, np.ndarray) and value.dtype.kind == "U":
                    self._text.add(name)
                    value = np.asarray(value)
                else:
                    value = np.asarray(value, dtype=float)
            if self._rows:
                store[name].append(value)
            else:
                store[name] = [value]
        self._rows += 1

    def arrays(self) -> dict[str, np.ndarray]:
        """The columns as arrays, shape (T,) or (T, k)."""
        # np.array, not np.stack: the same array, 8x faster on a run's 10^4 small rows
        return {
            name: np.array(values) if name in self._text else np.array(values, dtype=float)
            for name, values in self._columns.items()
        }

    def save(self, path: str | Path) -> Path:
        """Write ``log.npz`` (compressed); returns the path."""
        path = Path(path)
        arrays = self.arrays()
        meta = dict(self.meta, columns={k: list(v.shape[1:]) for k, v in arrays.items()})
        np.savez_compressed(path, _meta=np.array(json.dumps(meta)), **arrays)  # type: ignore[arg-type]
        return path


def load_log(path: str | Path) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """Read a ``log.npz``: the columns and the ``_meta`` dictionary."""
    with np.load(Path(path)) as npz:
        columns = {k: npz[k] for k in npz.files if k != "_meta"}
        meta = json.loads(str(npz["_meta"])) if "_meta" in npz.files else {}
    return columns, meta


def to_dataframe(path: str | Path) -> Any:
    """The log as a ``pandas.DataFrame`` (needs pandas), vector columns split as ``name_i``."""
    import pandas as pd

    columns, _ = load_log(path)
    flat: dict[str, np.ndarray] = {}
    for name, values in columns.items():
        if values.ndim == 1:
            flat[name] = values
        else:
            for i in range(values.shape[1]):
                flat[f"{name}_{i}"] = values[:, i]
    return pd.DataFrame(flat)


def _jsonable(value: Any) -> Any:
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return _jsonable(value.tolist())
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None  # JSON has no inf/nan
    return value


def write_metrics(path: str | Path, metrics: dict[str, Any]) -> Path:
    """Write ``metrics.json`` (NumPy values converted, inf and nan as null)."""
    path = Path(path)
    path.write_text(json.dumps(_jsonable(metrics), indent=2, sort_keys=True) + "\n")
    return path


def log_columns(readings: Any, sim: Any) -> dict[str, Any]:
    """Log columns a replay needs, for runners whose rows lack them (format: :mod:`wbc.viz.runlog`).

    ``q`` (Pinocchio order), the four F/T wrenches in the world frame as
    ``f_<sensor>``, ``tau_<sensor>``, ``p_<sensor>`` (``left_wrist`` ... ``right_ankle``,
    as :mod:`wbc.control.runner` logs them) and the box orientation ``true_object_quat``
    (xyzw, simulator truth: for display and evaluation only).
    """
    row: dict[str, Any] = {"q": np.asarray(readings.q, dtype=float).copy()}
    for role, w in getattr(readings, "wrenches", {}).items():
        name = role.removesuffix("_ft")
        row[f"f_{name}"], row[f"tau_{name}"], row[f"p_{name}"] = w.force, w.torque, w.point
    pose = sim.ground_truth.object_pose() if sim is not None else None
    if pose is not None:
        quat = pin.Quaternion(np.asarray(pose[1], dtype=float)).normalized()
        row["true_object_quat"] = np.array([quat.x, quat.y, quat.z, quat.w])
    return row
