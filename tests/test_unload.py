"""The hand-over of a set-down box to its support (phases.place.targets.unload_time): from
the touch-down the hands' load is ramped to 0, the compensation keeps the box's mass until
the hands let go; and the compensation's box reference blends to the palms
(controller.box_reference_blend_s)."""

from types import SimpleNamespace

import numpy as np
import pytest
from _phase_view import at, estimates, holding, view

from wbc.control.controller import CarryController
from wbc.control.filters import Unload
from wbc.control.modes import Carried, Modes, Unloading
from wbc.control.phases import Place
from wbc.scenario.model import Action


def test_the_hand_load_ramps_from_its_touch_down_value_to_zero():
    u = Unload(start=10.0, mass=9.9, load=30.0, duration=1.0)
    t = np.linspace(10.0, 11.5, 301)
    load = np.array([u.hand_load(x) for x in t])
    assert load[0] == pytest.approx(30.0)
    assert np.all(np.diff(load) <= 1e-12)  # never back up
    assert load[-1] == pytest.approx(0.0)
    assert u.hand_load(10.5) == pytest.approx(15.0)  # half way at half the time
    # smooth: no step larger than the ramp's peak rate (1.875 load / duration) allows
    assert np.max(-np.diff(load)) <= 1.875 * 30.0 * (t[1] - t[0]) + 1e-9


def test_without_a_duration_the_load_goes_at_once():
    assert Unload(start=0.0, mass=1.0, load=50.0, duration=0.0).hand_load(0.0) == 0.0


def test_the_compensation_keeps_the_mass_until_the_fade_out():
    u = Unload(start=0.0, mass=9.9, load=30.0, duration=1.0)
    assert [u.compensated_mass(x) for x in (0.0, 1.0, 5.0)] == [9.9, 9.9, 9.9]
    u.fade_out(6.0, 2.0)
    assert u.compensated_mass(6.0) == pytest.approx(9.9)
    assert u.compensated_mass(7.0) == pytest.approx(4.95)
    assert u.compensated_mass(8.0) == pytest.approx(0.0)
    u.fade_out(9.0, 0.0)
    assert u.compensated_mass(9.0) == 0.0


def _controller(time, unload=None, blend_s=0.0, box_blend=None):
    hands = {s: SimpleNamespace(force=np.array([0.0, 0.0, -40.0])) for s in ("left", "right")}
    cfg = SimpleNamespace(box_reference_blend_s=blend_s, load_rise_rate=0.0, handover=False)
    return SimpleNamespace(
        modes=Modes(load=Carried() if unload is None else Unloading(unload)),
        readings=SimpleNamespace(time=time),
        estimator=SimpleNamespace(hands=hands, identifying=True, lifted=False),
        config=SimpleNamespace(controller=cfg),
        _box_blend=box_blend,
        dt=0.005,
        _f_load=0.0,
        _f_load_time=float("nan"),
        _handing_over=lambda: False,  # controller.handover off
    )


def test_the_feed_forward_hand_load_is_measured_before_the_touch_down_and_ramped_after():
    c = _controller(1.0)
    assert CarryController._hand_load(c) == pytest.approx([0.0, 0.0, -40.0])
    c.modes.load = Unloading(Unload(start=1.0, mass=9.9, load=60.0, duration=1.0))
    # at the touch-down: half the load it carried then on each hand, whatever is measured
    assert CarryController._hand_load(c) == pytest.approx([0.0, 0.0, -30.0])
    c.readings.time = 2.5
    assert CarryController._hand_load(c) == pytest.approx([0.0, 0.0, 0.0])


def test_a_measured_push_up_is_no_load():
    c = _controller(0.0)
    for h in c.estimator.hands.values():
        h.force = np.array([0.0, 0.0, 25.0])
    assert CarryController._hand_load(c)[2] == 0.0


@pytest.mark.parametrize("blend_s", [0.0, 1.0])
def test_the_box_reference_jump_fades_out(blend_s):
    delta = np.array([0.05, 0.0, 0.02])
    c = _controller(0.0, blend_s=blend_s, box_blend=(3.0, delta))
    offsets = [CarryController._box_offset(c, t) for t in (3.0, 3.5, 4.0, 5.0)]
    if blend_s == 0.0:  # off: the reference moves at once
        assert all(np.allclose(o, 0.0) for o in offsets)
        return
    assert offsets[0] == pytest.approx(delta)
    assert offsets[1] == pytest.approx(0.5 * delta)
    assert np.allclose(offsets[2], 0.0) and np.allclose(offsets[3], 0.0)
    assert np.allclose(CarryController._box_offset(_controller(0.0, blend_s=1.0), 3.0), 0.0)


@pytest.mark.parametrize(("mass", "bound"), [(0.05, -10.0), (2.0, 0.7 * 19.62), (10.0, 68.67)])
def test_the_touch_down_load_suits_light_and_heavy_boxes(mass, bound):
    # a share of the weight for a G1 (2 kg) or Talos box; for the 50 g "empty" box no share
    # can be told from the sensors' noise: the stand pushing it up into the hands
    assert Place.touch_down_load(mass * 9.81) == pytest.approx(bound)


def _lifting(rate, identifying, load_n, time=0.0):
    hands = {
        s: SimpleNamespace(force=np.array([0.0, 0.0, -0.5 * load_n])) for s in ("left", "right")
    }
    return SimpleNamespace(
        modes=Modes(),
        readings=SimpleNamespace(time=time),
        estimator=SimpleNamespace(hands=hands, identifying=identifying, lifted=False),
        config=SimpleNamespace(controller=SimpleNamespace(load_rise_rate=rate, handover=False)),
        dt=0.005,
        _f_load=0.0,
        _f_load_time=float("nan"),
        _handing_over=lambda: False,  # controller.handover off
    )


def test_before_the_lift_no_load_is_assumed_with_a_rise_rate():
    c = _lifting(60.0, identifying=False, load_n=80.0)
    assert CarryController._hand_load(c)[2] == 0.0
    c = _lifting(0.0, identifying=False, load_n=80.0)  # off: the measured load
    assert CarryController._hand_load(c)[2] == pytest.approx(-40.0)


def test_the_assumed_load_rises_at_the_rate_and_falls_at_once():
    c = _lifting(60.0, identifying=True, load_n=150.0)
    per_hand = []
    for i in range(400):  # 2 s
        c.readings.time = i * c.dt
        per_hand.append(-CarryController._hand_load(c)[2])
    assert per_hand[199] == pytest.approx(0.5 * 60.0 * 1.0, rel=0.01)  # 30 N per hand after 1 s
    assert max(per_hand) <= 75.0 + 1e-9 and per_hand[-1] == pytest.approx(60.0, rel=0.01)
    # the same tick again: no second step of the limit
    assert -CarryController._hand_load(c)[2] == per_hand[-1]
    for h in c.estimator.hands.values():
        h.force = np.array([0.0, 0.0, -10.0])
    c.readings.time += c.dt
    assert -CarryController._hand_load(c)[2] == pytest.approx(10.0)


def test_the_compensated_object_blends_to_the_identified_one():
    from wbc.control.estimation import Estimator

    est = SimpleNamespace(
        lifted=True, mass=15.0, com_grasp=np.array([0.04, 0.0, 0.0]), vertical_observable=False
    )
    e = SimpleNamespace(
        sensor_midpoint=np.array([0.5, 0.0, 0.6]),
        estimate=est,
        identification=True,
        load_slow=9.81 * 12.0,  # the measured load says 12 kg at the midpoint
        readings=SimpleNamespace(time=7.0),
        model_blend_s=1.5,
        _identified_since=None,
        grasp_pose=(np.array([0.5, 0.0, 0.6]), np.eye(3)),  # the grasp frame at the midpoint
        _served=None,  # the controller's model follows the estimate as it is
    )
    m0, p0 = Estimator.object_model(e)
    assert m0 == pytest.approx(12.0) and p0 == pytest.approx([0.5, 0.0, 0.6])
    e.readings.time = 7.75
    m1, p1 = Estimator.object_model(e)
    assert m1 == pytest.approx(13.5) and p1[0] == pytest.approx(0.52)
    e.readings.time = 8.5
    m2, p2 = Estimator.object_model(e)
    assert m2 == 15.0 and p2[0] == pytest.approx(0.54)


def _touched_place(sink_speed):
    """A place touched down at 2 s with a 15 kg box, the hands still carrying 22 %."""
    p = Place.__new__(Place)
    p.targets = SimpleNamespace(sink_speed=sink_speed, unload_time=1.0)
    p.weight = 147.0  # [N] 15 kg
    p.touched = 2.0
    p.sunk = 0.0
    v = view(Action.PLACE, t=2.0, refs=holding([1.55, 0.5, 0.58]), estimates=estimates(load=32.0))
    return p, v


def _step(p, v, t, load=None):
    """One tick at ``t`` [s]; the view then holds the references the command returned."""
    e = v.estimates if load is None else estimates(load=load)
    cmd = p.update(at(v, t, estimates=e))
    return cmd, at(v, t, refs=cmd.refs, estimates=e)


def test_after_the_touch_down_the_held_point_sinks_while_the_hands_carry_the_box():
    p, v = _touched_place(0.01)
    for i in range(100):  # 0.5 s
        _, v = _step(p, v, 2.0 + i * v.dt)
    assert v.refs.box_center[2] == pytest.approx(0.58 - 0.005)
    _, v = _step(p, v, 2.6, load=0.05 * p.weight)  # the stand has it now: no further
    assert v.refs.box_center[2] == pytest.approx(0.575)
    for i in range(400):  # never more than SINK_MAX
        _, v = _step(p, v, 2.6 + i * v.dt, load=32.0)
    assert v.refs.box_center[2] == pytest.approx(0.58 - Place.SINK_MAX)


def test_without_a_sink_speed_the_held_point_stays():
    p, v = _touched_place(0.0)
    cmd, v = _step(p, v, 2.5)
    assert cmd.done is False and v.refs.box_center[2] == 0.58
    assert _step(p, v, 3.0)[0].done is True  # the unload time has passed
