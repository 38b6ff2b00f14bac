"""One registry for every YAML ``type:`` name.

A family (tasks, constraints, solvers, world objects, exit conditions ...) is
a :class:`Registry`; classes join it with the :meth:`Registry.register`
decorator, which refuses duplicate names. Lookups of unknown names raise
:class:`~wbc.errors.UnknownTypeError` listing the registered names.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Generic, TypeVar

from wbc.errors import UnknownTypeError

T = TypeVar("T")


class Registry(Generic[T]):
    """Maps YAML type names to classes of one family.

    Args:
        family: human-readable family name used in error messages, e.g. ``"task"``.
    """

    def __init__(self, family: str) -> None:
        self.family = family
        self._entries: dict[str, T] = {}

    def register(self, name: str) -> Callable[[T], T]:
        """Decorator registering a class under ``name``; duplicates are refused."""

        def decorator(obj: T) -> T:
            if name in self._entries:
                raise ValueError(f"{self.family} type '{name}' is registered twice")
            self._entries[name] = obj
            return obj

        return decorator

    def get(self, name: str, *, file: str | None = None, key: str | None = None) -> T:
        """Return the entry registered under ``name``.

        Raises:
            UnknownTypeError: ``name`` is not registered; the message lists valid names.
        """
        try:
            return self._entries[name]
        except KeyError:
            raise UnknownTypeError(
                f"unknown {self.family} type '{name}'", file=file, key=key, choices=self._entries
            ) from None

    def names(self) -> list[str]:
        """Sorted registered names."""
        return sorted(self._entries)

    def __contains__(self, name: object) -> bool:
        return name in self._entries

    def __iter__(self) -> Iterator[str]:
        return iter(sorted(self._entries))
