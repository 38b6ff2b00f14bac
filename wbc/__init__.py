"""wbc: task-priority whole-body control for humanoids carrying heavy objects.

Implements, in MuJoCo simulation, Harada et al., "A Humanoid Robot Carrying a
Heavy Object" (ICRA 2005). See ``docs/architecture.md`` for a tour.
"""

from wbc.errors import WbcError

__version__ = "0.1.0"
__all__ = ["WbcError", "__version__"]
