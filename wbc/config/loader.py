"""YAML loading and pydantic validation with errors naming file and key."""

from __future__ import annotations

import json
import typing
from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, ConfigDict, ValidationError

from wbc.errors import ConfigError

M = TypeVar("M", bound=BaseModel)


class StrictModel(BaseModel):
    """Base of every config model: unknown keys are errors, values validated on assignment."""

    model_config = ConfigDict(extra="forbid", validate_assignment=True, frozen=False)


def load_yaml(path: str | Path) -> Any:
    """Read a YAML file.

    Raises:
        ConfigError: the file is missing or is not valid YAML (with line and column).
    """
    path = Path(path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise ConfigError("file not found", file=path) from None
    except UnicodeDecodeError as exc:
        raise ConfigError(
            f"not a text (UTF-8) file: byte {exc.start} cannot be decoded", file=path
        ) from None
    except OSError as exc:
        raise ConfigError(f"cannot read file: {exc}", file=path) from None
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc)
        raise ConfigError(f"malformed YAML{where}: {problem}", file=path) from None


def _dotted(loc: tuple[Any, ...]) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out


def _model_in(annotation: Any) -> Any:
    """The model class an annotation holds: itself, or the model of an ``X | None``, a
    ``list[X]`` or a ``dict[str, X]`` (None when there is none)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in typing.get_args(annotation):
        found = _model_in(arg)
        if found is not None:
            return found
    return None


def validate(
    model: type[M],
    data: Any,
    *,
    file: str | Path | None = None,
    prefix: str = "",
    strict: bool = False,
) -> M:
    """Validate ``data`` against ``model``; the first error names file and dotted key.

    Args:
        model: the pydantic model class.
        data: parsed YAML.
        file: file the data came from, for the message.
        prefix: dotted key of ``data`` inside the file, for nested validation.
        strict: no conversion between types: a string (``'3'``, or ``1e400`` unquoted,
            which YAML reads as a string) and ``true`` are no numbers, ``1`` is no
            boolean; lists still fill tuples (validated as JSON in pydantic's strict mode).

    Raises:
        ConfigError: with ``file``, ``key`` and, for literal/enum errors, the valid choices.
    """
    if data is None:
        data = {}
    try:
        if strict:
            text = json.dumps(data, default=str)
            return model.model_validate_json(text, strict=True)
        return model.model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        loc = tuple(err.get("loc", ()))
        key = _dotted(loc)
        if prefix:
            key = f"{prefix}.{key}" if key else prefix
        choices = None
        ctx = err.get("ctx") or {}
        if "expected" in ctx:
            choices = [
                c.strip().strip("'\"")
                for c in str(ctx["expected"]).replace(" or ", ",").split(",")
                if c.strip()
            ]
        msg = err.get("msg", "invalid value")
        if err.get("type") == "extra_forbidden":
            sub: Any = model
            for part in loc[:-1]:
                if isinstance(part, int):  # a list item: the model of the list's items
                    continue
                fields = getattr(sub, "model_fields", None)
                if fields is None or part not in fields:
                    sub = None
                    break
                sub = _model_in(fields[part].annotation)
            fields = getattr(sub, "model_fields", None) if sub is not None else None
            if fields is not None:
                choices = list(fields)
            msg = "unknown key"
        n_more = len(exc.errors()) - 1
        if n_more:
            msg += f" (and {n_more} more error{'s' if n_more > 1 else ''})"
        raise ConfigError(msg, file=file, key=key or None, choices=choices) from None
