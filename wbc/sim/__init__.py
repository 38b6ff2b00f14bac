"""Simulation: the MuJoCo wrapper, simulated sensors, ground truth, support and ZMP, runs.

- :mod:`wbc.sim.simulation`: :class:`~wbc.sim.simulation.Simulation` (reset, step, read_sensors).
- :mod:`wbc.sim.sensors`: :class:`~wbc.sim.sensors.SensorReadings`, the controller's only input,
  and the one place where sensor conventions are defined.
- :mod:`wbc.sim.ground_truth`: simulator truth, for evaluation only.
- :mod:`wbc.sim.support`: measured ZMP, support polygon, ZMP margin.
- :mod:`wbc.sim.command`: :class:`~wbc.sim.command.JointCommand`, the one command type
  from the controller to the simulation.
- :mod:`wbc.sim.fall`, :mod:`wbc.sim.log`: fall detection, log and metrics files (the run
  loop is :mod:`wbc.control.runner`).
- :mod:`wbc.sim.faults`: pushes, F/T sensor faults, the joint velocity cap and the sensor
  guard that a run loop applies around the simulator (the ``faults:`` section).
"""
