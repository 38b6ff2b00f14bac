"""The layers of the package: a module imports only its own layer and the layers below.

Each entry of :data:`LAYERS` is a layer, lowest first, with the packages (or
top-level modules) it holds. A module belongs to the entry named by the first
two parts of its name (``wbc.ik.tasks.com`` -> ``wbc.ik``). Two rules, checked
by ``tests/test_layers.py`` on every import of ``wbc/`` (inside functions and
``try`` blocks too):

* a package never imports one of a higher layer;
* the packages of one layer may import each other, but never in a cycle.

Why ``wbc.faults`` sits where it does: the fault *model* that the simulation
loop applies (the ``faults:`` section, pushes, F/T faults, the joint velocity
cap, the sensor guard and :class:`~wbc.sim.faults.hooks.FaultHooks`) lives in
:mod:`wbc.sim.faults`, because it wraps the simulator, below the controller (the
runner, :mod:`wbc.control.runner`, wires it). :mod:`wbc.faults` is the controller
side (the QP failure policy), so it sits in the control layer, above :mod:`wbc.sim`.
"""

from __future__ import annotations

#: The layers, lowest first: ``(name, packages)``.
LAYERS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("foundation", ("wbc", "wbc.errors", "wbc.registry", "wbc.config", "wbc.paths", "wbc.layers")),
    ("robot and models", ("wbc.robot", "wbc.models")),
    ("simulation, gait, IK", ("wbc.sim", "wbc.gait", "wbc.ik", "wbc.plots")),
    ("control", ("wbc.faults", "wbc.scenario", "wbc.control")),
    ("tools", ("wbc.viz", "wbc.qpbench", "wbc.sweep", "wbc.validation", "wbc.bench", "wbc.cli")),
)

_LAYER_OF = {package: i for i, (_, packages) in enumerate(LAYERS) for package in packages}


def package_of(module: str) -> str:
    """The :data:`LAYERS` entry of a module name (``wbc.ik.tasks.com`` -> ``wbc.ik``).

    Raises:
        KeyError: the module is not in ``wbc``, or its package is in no layer.
    """
    parts = module.split(".")
    if parts[0] != "wbc":
        raise KeyError(f"{module} is not a module of wbc")
    package = ".".join(parts[:2])
    if package not in _LAYER_OF:
        raise KeyError(f"{package} is in no layer of wbc.layers.LAYERS")
    return package


def layer_of(module: str) -> int:
    """Index in :data:`LAYERS` of a module's layer (0 = lowest).

    Raises:
        KeyError: as :func:`package_of`.
    """
    return _LAYER_OF[package_of(module)]
