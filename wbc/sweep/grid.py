"""Sweep axes and the points they span: a full grid or seeded random draws.

An axis is written on the command line as ``key=start:stop:step`` (an
inclusive numeric range), ``key=a,b,c`` (a list of values, numbers or
strings), ``key=[0.05,0,0];[0,0,0]`` (values separated by ``;`` when they
hold commas, passed to ``--set`` as YAML) or, for random draws,
``key=low:high`` (uniform in [low, high]). List items are keys too:
``world.object.com_offset.0=-0.05:0.05:0.05``.
``key`` is any dotted key ``wbc run --set`` accepts.
"""

from __future__ import annotations

import hashlib
import itertools
import math
import re
from dataclasses import dataclass

import numpy as np

from wbc.errors import ConfigError

Value = float | int | str | bool

#: Tolerance on the last step of a range, so that 0:0.3:0.1 includes 0.3.
_RANGE_EPS = 1e-9


def parse_scalar(text: str) -> Value:
    """A command-line value: int, float, true/false, or the string itself."""
    lowered = text.strip().lower()
    if lowered in ("true", "false"):
        return lowered == "true"
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text.strip()


def format_value(value: Value) -> str:
    """The text ``--set`` receives for a value (floats without noise digits)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        text = f"{value:.10g}"
        return "0" if text == "-0" else text
    return str(value)


@dataclass(frozen=True)
class Axis:
    """One swept key: explicit ``values``, or a ``(low, high)`` interval for random draws."""

    key: str
    values: tuple[Value, ...] = ()
    interval: tuple[float, float] | None = None

    def grid_values(self) -> tuple[Value, ...]:
        if self.interval is not None:
            raise ConfigError(
                f"axis '{self.key}' is an interval low:high; a grid needs "
                "key=start:stop:step or key=a,b,c (or use --samples N for random draws)",
                key=self.key,
            )
        return self.values


def _number(text: str, spec: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise ConfigError(f"'{text}' is not a number in axis '{spec}'") from None
    if not math.isfinite(value):
        raise ConfigError(f"'{text}' is not a finite number in axis '{spec}'")
    return value


def parse_axis(spec: str) -> Axis:
    """Parse ``key=start:stop:step``, ``key=low:high`` or ``key=a,b,c``.

    Raises:
        ConfigError: malformed spec (no ``=``, empty key, zero or wrong-signed step, ...).
    """
    key, sep, rhs = spec.partition("=")
    key = key.strip()
    if not sep or not key or not rhs.strip():
        raise ConfigError(
            f"axis '{spec}' must be key=start:stop:step, key=low:high or key=a,b,c", key=key or None
        )
    if not re.fullmatch(r"[A-Za-z_][\w\-]*(\.[\w\-]+)*", key):
        raise ConfigError(f"axis key '{key}' is not a dotted key like world.object.mass", key=key)
    if ";" in rhs:  # values that hold commas themselves: key=[0.05,0,0];[0,0,0]
        items = [item.strip() for item in rhs.split(";") if item.strip()]
        return Axis(key, values=tuple(parse_scalar(item) for item in items))
    if ":" in rhs and not rhs.lstrip().startswith(("[", "{")):
        parts = rhs.split(":")
        if len(parts) == 2:
            low, high = (_number(p, spec) for p in parts)
            if high < low:
                raise ConfigError(f"interval '{rhs}' has high < low", key=key)
            return Axis(key, interval=(low, high))
        if len(parts) != 3:
            raise ConfigError(f"range '{rhs}' must be start:stop:step", key=key)
        start, stop, step = (_number(p, spec) for p in parts)
        if step == 0.0 or (stop - start) * step < 0.0:
            raise ConfigError(f"step {step:g} never goes from {start:g} to {stop:g}", key=key)
        count = math.floor((stop - start) / step + _RANGE_EPS) + 1
        if count > 100_000:
            raise ConfigError(f"range '{rhs}' has {count} values (limit 100000)", key=key)
        integral = all(re.fullmatch(r"[+-]?\d+", p.strip()) for p in parts)
        values: list[Value] = []
        for i in range(count):
            v = start + i * step
            values.append(round(v) if integral else round(v, 12))
        return Axis(key, values=tuple(values))
    items = [item for item in rhs.split(",") if item.strip()]
    if not items:
        raise ConfigError(f"axis '{spec}' has no values", key=key)
    return Axis(key, values=tuple(parse_scalar(item) for item in items))


def grid_points(axes: list[Axis]) -> list[dict[str, Value]]:
    """Every combination of the axes' values, the last axis varying fastest."""
    _check_unique(axes)
    if not axes:
        return [{}]
    keys = [a.key for a in axes]
    combos = itertools.product(*(a.grid_values() for a in axes))
    return [dict(zip(keys, combo, strict=True)) for combo in combos]


def random_points(axes: list[Axis], samples: int, seed: int) -> list[dict[str, Value]]:
    """``samples`` seeded draws: uniform in an interval, uniform choice among listed values."""
    _check_unique(axes)
    if samples < 1:
        raise ConfigError(f"--samples must be at least 1, got {samples}")
    rng = np.random.default_rng(seed)
    points: list[dict[str, Value]] = []
    for _ in range(samples):
        point: dict[str, Value] = {}
        for axis in axes:
            if axis.interval is not None:
                low, high = axis.interval
                point[axis.key] = round(float(rng.uniform(low, high)), 6)
            else:
                point[axis.key] = axis.values[int(rng.integers(len(axis.values)))]
        points.append(point)
    return points


def _check_unique(axes: list[Axis]) -> None:
    seen: set[str] = set()
    for axis in axes:
        if axis.key in seen:
            raise ConfigError(f"key '{axis.key}' is swept twice", key=axis.key)
        seen.add(axis.key)


def run_id(point: dict[str, Value]) -> str:
    """A folder name that depends only on the point's values, so a rerun finds it again.

    Readable (``mass=5_compensation=none``) when short, else a hash of the values.
    """
    if not point:
        return "run"
    parts = []
    for key, value in sorted(point.items()):
        words = key.split(".")
        short = ".".join(words[-2:]) if words[-1].isdecimal() else words[-1]  # com_offset.0
        parts.append(f"{short}={format_value(value)}")
    readable = re.sub(r"[^\w=.\-+]", "_", "_".join(parts))
    digest = hashlib.sha1(
        "\n".join(f"{k}={format_value(v)}" for k, v in sorted(point.items())).encode()
    ).hexdigest()[:8]
    if len(readable) <= 80:
        return f"{readable}_{digest}"
    return f"run_{digest}"
