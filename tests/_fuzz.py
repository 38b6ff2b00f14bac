"""Hypothesis strategies shared by the fuzz tests (``tests/test_fuzz_*.py``).

- :func:`yaml_text`: text that looks like YAML and often is not.
- :func:`mutated`: a valid document with one random edit (a key deleted, renamed or
  added, a value replaced by one of the wrong type, negative, NaN, ...).
- :func:`assert_only_wbc_errors`: the property every loader must have.
"""

from __future__ import annotations

import copy
from collections.abc import Callable
from typing import Any

import yaml
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

from wbc.errors import WbcError

#: Bounded runtime: the fuzz tests run in CI at every push.
FUZZ = settings(
    max_examples=60,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
    derandomize=True,
)

_TOKENS = [
    ":",
    ": ",
    "- ",
    "-",
    "{",
    "}",
    "[",
    "]",
    ",",
    "\n",
    "\n  ",
    "\t",
    "#",
    "&a ",
    "*a",
    "!!str ",
    "!!python/object:os.system ",
    "'",
    '"',
    "|",
    ">",
    "? ",
    "%YAML 1.2\n",
    "---\n",
    "...\n",
    "name",
    "mass",
    "frames",
    "type",
    "weight",
    "level",
    "-1",
    "1e309",
    ".nan",
    ".inf",
    "null",
    "true",
    "0x1f",
    "~",
    "\\",
    "\x00",
    "é",
    "key: value\n",
    "a: [1, 2\n",
    "{a: b",
    "\ufeff",
]

#: Values of every wrong kind, including the ones validators forget.
junk_values = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(min_value=-(10**6), max_value=10**6),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([-1.0, -0.001, 0.0, 1e308, float("nan"), float("inf"), -float("inf")]),
    st.text(max_size=12),
    st.lists(st.one_of(st.integers(-5, 5), st.text(max_size=4)), max_size=4),
    st.dictionaries(st.text(max_size=6), st.integers(-3, 3), max_size=3),
)


def yaml_text() -> st.SearchStrategy[str]:
    """Concatenations of YAML tokens and random characters."""
    piece = st.one_of(st.sampled_from(_TOKENS), st.text(max_size=6))
    return st.lists(piece, max_size=40).map("".join)


def _paths(node: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    out = [prefix]
    if isinstance(node, dict):
        for key, value in node.items():
            out += _paths(value, (*prefix, key))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            out += _paths(value, (*prefix, i))
    return out


def _get(node: Any, path: tuple[Any, ...]) -> Any:
    for part in path:
        node = node[part]
    return node


@st.composite
def mutated(draw: st.DrawFn, document: Any, n_edits: int = 2) -> Any:
    """``document`` with 1 to ``n_edits`` random edits."""
    doc = copy.deepcopy(document)
    for _ in range(draw(st.integers(1, n_edits))):
        paths = _paths(doc)
        path = draw(st.sampled_from(paths))
        action = draw(st.sampled_from(["replace", "delete", "add_key", "rename", "negate"]))
        if not path:
            doc = draw(junk_values) if action == "replace" else doc
            continue
        parent, last = _get(doc, path[:-1]), path[-1]
        if action == "replace":
            parent[last] = draw(junk_values)
        elif action == "delete":
            del parent[last]
        elif action == "add_key" and isinstance(parent, dict):
            parent[draw(st.text(min_size=1, max_size=8))] = draw(junk_values)
        elif action == "rename" and isinstance(parent, dict):
            parent[f"{last}_"] = parent.pop(last)
        elif action == "negate" and isinstance(parent[last], int | float):
            parent[last] = -abs(parent[last]) - 1
    return doc


def dump(doc: Any) -> str:
    return yaml.safe_dump(doc, allow_unicode=True, sort_keys=False)


def assert_only_wbc_errors(load: Callable[[], Any]) -> WbcError | None:
    """Call ``load``; it may succeed or raise a WbcError, nothing else. Returns the error."""
    try:
        load()
    except WbcError as exc:
        text = str(exc)
        assert text.strip(), "an error needs a message"
        assert "Traceback" not in text
        return exc
    return None
