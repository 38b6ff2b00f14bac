"""Registries of the YAML ``type:`` names of tasks and constraints."""

from __future__ import annotations

from typing import Any

from wbc.registry import Registry

#: task classes by YAML ``type:`` (filled by ``@TASKS.register`` in ``wbc.ik.tasks``)
TASKS: Registry[Any] = Registry("task")
#: constraint classes by YAML ``type:`` (filled in ``wbc.ik.constraints``)
CONSTRAINTS: Registry[Any] = Registry("constraint")
