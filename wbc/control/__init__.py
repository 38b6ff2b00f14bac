"""The carry controller and the one runner.

``wbc.control.run(scenario_or_path, overrides=[...], out_dir=...) -> RunResult`` is the
Python call of ``wbc run`` (:func:`wbc.control.runner.run`); it is imported on first use,
so importing a part of the controller does not load the runner.
"""

from __future__ import annotations

from typing import Any

__all__ = ["RunResult", "run"]


def __getattr__(name: str) -> Any:
    if name in __all__:
        from wbc.control import runner

        return getattr(runner, name)
    raise AttributeError(f"module 'wbc.control' has no attribute '{name}'")
