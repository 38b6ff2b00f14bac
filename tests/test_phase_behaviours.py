"""Each phase behaviour on its own, without a robot or a simulation: a view built by hand
(tests/_phase_view.py) in, the command checked."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from _phase_view import BODY, COM, HANDS, at, estimates, holding, references, view

from wbc.control.filters import Unload
from wbc.control.modes import Grasp, Load
from wbc.control.phase_io import Command, PhaseView
from wbc.control.phases import (
    BEHAVIOURS,
    Lift,
    Place,
    Stand,
    StepBack,
    make_behaviour,
)
from wbc.control.references import References
from wbc.models._common import GRAVITY
from wbc.scenario.model import Action

BOX = np.array([0.45, 0.0, 0.75])  # [m] a held box's centre


def _run(v: PhaseView, ticks: int | None = None) -> tuple[list[Command], PhaseView]:
    """Start the phase's behaviour and update it each tick until ``done`` (or ``ticks``),
    feeding each command's references back: the commands and the last view."""
    b = make_behaviour(v.phase)
    cmds = [b.enter(v)]
    cmds.append(b.start(v))
    if cmds[-1].refs is not None:
        v = dataclasses.replace(v, refs=cmds[-1].refs)
    n = ticks if ticks is not None else round(60.0 / v.dt)
    for i in range(n):
        cmd = b.update(at(v, i * v.dt))
        cmds.append(cmd)
        if cmd.refs is not None:
            v = at(v, i * v.dt, refs=cmd.refs)
        if cmd.done and ticks is None:
            break
    return cmds, v


def _same(a: References, b: References) -> bool:
    fields = [f.name for f in dataclasses.fields(References) if f.compare]  # not caches
    return all(_eq(getattr(a, f), getattr(b, f)) for f in fields)


def _eq(x: object, y: object) -> bool:
    if isinstance(x, dict) and isinstance(y, dict):
        return x.keys() == y.keys() and all(_eq(x[k], y[k]) for k in x)
    if x is None or y is None:
        return x is y
    return bool(np.array_equal(np.asarray(x), np.asarray(y)))


@pytest.mark.parametrize("action", list(BEHAVIOURS))
def test_a_behaviour_leaves_the_view_as_it_was(action: Action) -> None:
    """Phases read the view and return commands: the references they were given stay."""
    refs = holding(BOX)
    walks = action in (Action.WALK, Action.STEP_BACK)
    v = view(action, refs=refs.copy(), estimates=estimates(squeeze={"left": 20.0, "right": 20.0}),
             perceived_box=(BOX, np.array([0.3, 0.4, 0.3])),
             targets={"goal": (0.2, 0.0, 0.1)} if walks else None)  # fmt: skip
    b = make_behaviour(v.phase)
    b.enter(v)
    b.start(v)
    for t in (0.0, 0.5, 1.0, 2.0, 2.5, 3.0):
        assert isinstance(b.update(at(v, t)), Command)
    assert _same(v.refs, refs)


def test_stand_holds_and_ends_at_its_duration() -> None:
    cmds, _ = _run(view(Action.STAND, duration=1.0))
    assert all(c.refs is None for c in cmds)
    assert cmds[-1].done and len(cmds) == 2 + 201  # t = 1.0 s is the 201st tick


def test_stand_with_a_tilt_turns_the_wrists_and_pauses_the_identification() -> None:
    e = estimates(lifted=True, identifying=True)
    v = view(Action.STAND, duration=5.0, targets={"tilt": 0.2}, refs=holding(BOX), estimates=e)
    b = make_behaviour(v.phase)
    assert b.start(v).restart_identification
    assert isinstance(b, Stand)
    mid = Stand.SETTLE_S + 0.5 * b.span  # tilted, held still
    cmd = b.update(at(v, mid))
    w = cmd.refs.wrist_axis["left"]  # type: ignore[union-attr]
    pitch = np.arctan2(w[2], -w[0]) - np.arctan2(v.wrist_axis[2], -v.wrist_axis[0])
    assert abs(pitch) == pytest.approx(0.2, abs=1e-9)
    assert cmd.freeze_identification is False  # held tilted: samples taken
    assert b.update(at(v, Stand.SETTLE_S + 0.05)).freeze_identification is True  # turning
    # without a lifted box there is nothing to tilt
    assert not make_behaviour(v.phase).start(view(Action.STAND, targets={"tilt": 0.2})).refs


def test_a_plain_squat_lowers_the_com() -> None:
    cmds, v = _run(view(Action.SQUAT, duration=1.0, targets={"com_drop": 0.1, "com_shift": 0.02}))
    assert cmds[-1].done
    assert v.refs.com_z == pytest.approx(COM[2] - 0.1)
    assert v.refs.balance_xy == pytest.approx([0.02, 0.0])
    assert not v.refs.hands_active and not any(c.tare for c in cmds)


def test_a_squat_for_a_box_brings_the_palms_to_their_clearance_and_tares() -> None:
    box, size = np.array([0.5, 0.0, 0.6]), np.array([0.3, 0.4, 0.3])
    v = view(Action.SQUAT, duration=1.0, targets={"hand_clearance": 0.05},
             perceived_box=(box, size))  # fmt: skip
    cmds, v = _run(v)
    r = v.refs
    assert cmds[-1].done and r.hands_active
    assert r.box_center == pytest.approx(box) and r.half_width == pytest.approx(0.2 + 0.02)
    assert r.gap == {"left": 0.05, "right": 0.05}
    assert r.hand_target("left") == pytest.approx(box + np.array([0.0, 0.27, 0.0]))
    tared = [i for i, c in enumerate(cmds[2:]) if c.tare]
    assert tared and tared[0] * v.dt == pytest.approx(0.7)  # the last 0.3 s


def test_the_approach_closes_the_palms_until_the_contact_force() -> None:
    v = view(Action.APPROACH, targets={"contact_force": 15.0}, refs=holding(BOX, gap=0.05))
    b = make_behaviour(v.phase)
    assert b.start(v).grasp is Grasp.CONTACT
    cmd = b.update(v)
    speed = v.squeeze.approach_speed
    assert cmd.refs.gap["left"] == pytest.approx(0.05 - speed * v.dt)  # type: ignore[union-attr]
    touching = at(v, 1.0, estimates=estimates(squeeze={"left": 10.0, "right": 22.0}))
    assert b.update(touching) == Command(done=True)


@pytest.mark.parametrize("ramp", [False, True])
def test_the_squeeze_holds_where_the_palms_met_the_box(ramp: bool) -> None:
    e = estimates(squeeze={"left": 18.0, "right": 16.0})
    v = view(Action.SQUEEZE, duration=0.5, refs=holding(BOX), estimates=e,
             controller={"squeeze": {"ramp_from_contact": ramp}})  # fmt: skip
    b = make_behaviour(v.phase)
    cmd = b.start(v)
    assert cmd.grasp is Grasp.SQUEEZE
    assert cmd.squeeze_from == (16.0 if ramp else None)
    mid = v.palm_midpoint
    assert cmd.refs.box_center == pytest.approx([mid[0], BOX[1], mid[2]])  # type: ignore[union-attr]
    force = v.squeeze.force
    full = estimates(squeeze={"left": 0.9 * force, "right": force})
    assert not b.update(at(v, 0.4, estimates=full)).done  # too early
    assert b.update(at(v, 0.5, estimates=full)).done
    assert not b.update(at(v, 0.5)).done  # not squeezed yet


def test_the_lift_raises_the_box_and_identifies() -> None:
    v = view(Action.LIFT, duration=1.0, targets={"lift_height": 0.05}, refs=holding(BOX),
             palm_midpoint=BOX.copy(), controller={"handover": False})  # fmt: skip
    cmds, v = _run(v)
    assert cmds[1].identify is True
    assert cmds[-1].done and v.refs.box_center == pytest.approx(BOX + np.array([0.0, 0.0, 0.05]))


def test_the_hand_over_raises_the_box_only_once_it_has_left_its_stand() -> None:
    """With ``controller.handover`` the held point waits where the palms hold the box (no
    comply to the palms) while the hands take its load, and rises over the phase's duration
    from the lift-off (the palms risen, or the detector's plateau)."""
    palms = BOX + np.array([0.004, 0.0, 0.003])  # the palms a few mm off the reference
    v = view(Action.LIFT, duration=1.0, targets={"lift_height": 0.05}, refs=holding(BOX),
             palm_midpoint=palms)  # fmt: skip
    b = make_behaviour(v.phase)
    assert b.start(v).refs.box_center == pytest.approx(BOX)  # type: ignore[union-attr]
    waiting = b.update(at(v, 2.0))
    assert waiting.refs.box_center == pytest.approx(BOX) and not waiting.done  # type: ignore[union-attr]
    off = estimates(off_support=True)
    assert b.update(at(v, 2.5, estimates=off)).refs.box_center == pytest.approx(BOX)  # type: ignore[union-attr]
    half = b.update(at(v, 3.0, estimates=off)).refs.box_center[2]  # type: ignore[union-attr]
    assert BOX[2] < half < BOX[2] + 0.05
    end = b.update(at(v, 3.5, estimates=off))
    assert end.done and end.refs.box_center == pytest.approx(BOX + np.array([0.0, 0.0, 0.05]))  # type: ignore[union-attr]


def test_an_empty_box_is_raised_after_the_hand_overs_longest_wait() -> None:
    v = view(Action.LIFT, duration=1.0, targets={"lift_height": 0.05}, refs=holding(BOX),
             palm_midpoint=BOX.copy())  # fmt: skip
    b = make_behaviour(v.phase)
    b.start(v)
    assert b.update(at(v, Lift.HANDOVER_S - 0.1)).refs.box_center == pytest.approx(BOX)  # type: ignore[union-attr]
    b.update(at(v, Lift.HANDOVER_S))
    assert b.update(at(v, Lift.HANDOVER_S + 1.0)).done


def test_a_refused_lift_lowers_the_box_back_then_fails() -> None:
    v = view(Action.LIFT, duration=1.0, refs=holding(BOX), palm_midpoint=BOX.copy(),
             overload=lambda: 150.0, controller={"handover": False})  # fmt: skip
    b = make_behaviour(v.phase)
    b.start(v)
    raised = b.update(at(v, 0.5, overload=lambda: None)).refs
    assert raised is not None and raised.box_center[2] > BOX[2]
    cmd = b.update(at(v, 0.5, refs=raised))
    assert cmd == Command(refuse_lift=150.0)  # refused: nothing else changes
    refused = at(v, 0.5 + Lift.LOWER_S / 2, refs=raised, lift_refused=True)
    half = b.update(refused)
    assert BOX[2] < half.refs.box_center[2] < raised.box_center[2] and not half.fail  # type: ignore[union-attr]
    end = b.update(at(refused, 0.5 + Lift.LOWER_S))
    assert end.fail and end.refs.box_center == pytest.approx(BOX)  # type: ignore[union-attr]
    assert not end.done


def test_the_stand_up_brings_the_box_to_the_carry_pose() -> None:
    v = view(Action.STAND_UP, duration=1.0, refs=holding(BOX, com_z=0.7),
             targets={"carry_height": 0.9, "carry_reach": 0.4, "com_drop": 0.02})  # fmt: skip
    cmds, v = _run(v)
    assert cmds[-1].done
    assert v.refs.box_center == pytest.approx([0.4, BOX[1], 0.9])
    assert v.refs.com_z == pytest.approx(COM[2] - 0.02)


def test_a_walk_carries_the_box_to_its_goal() -> None:
    v = view(Action.WALK, targets={"goal": (0.3, 0.0, 0.0)}, refs=holding(BOX),
             estimates=estimates(lifted=True, object_mass=10.0, object_com=BOX.copy()),
             controller={"walk_arm_position_control": True})  # fmt: skip
    cmds, end = _run(v)
    start = cmds[1]
    assert start.walk is not None and start.hold_arms is True
    assert start.freeze_identification is True and start.refs.walking  # type: ignore[union-attr]
    assert cmds[-1].done and not end.refs.walking and end.refs.zmp_override is None
    assert all(c.carry is not None for c in cmds[2:])  # the controller's carried targets follow
    for s in ("left", "right"):
        moved = v.refs.feet[s][:2, 3] + np.array([0.3, 0.0])
        assert end.refs.feet[s][:2, 3] == pytest.approx(moved, abs=0.01)
    assert end.refs.box_center[0] - BOX[0] == pytest.approx(0.3, abs=0.01)  # carried along
    assert end.refs.box_center[2] == BOX[2]


def test_a_walk_already_at_its_goal_is_done_at_once() -> None:
    cmds, _ = _run(view(Action.WALK, targets={"goal": (0.0, 0.0, 0.0)}))
    assert cmds[1].walk is None and cmds[-1].done and len(cmds) == 3


def _place(**changes: object) -> PhaseView:
    m = 10.0
    e = estimates(lifted=True, identifying=True, object_mass=m, load=m * GRAVITY)
    fields: dict[str, object] = dict(
        duration=2.0, targets={"unload_time": 1.0}, refs=holding(BOX), estimates=e,
        place_position=np.array([0.5, 0.0, 0.6]), palm_midpoint=BOX.copy(),
    )  # fmt: skip
    fields.update(changes)
    return view(Action.PLACE, **fields)  # type: ignore[arg-type]


def test_the_place_sets_the_box_down_and_hands_it_over_at_the_touch_down() -> None:
    v = _place()
    b = make_behaviour(v.phase)
    assert b.enter(v).hold_arms is False  # the box is set down under grasp impedance
    assert b.start(v).load is Load.CARRIED  # filtered: no set-down yet
    early = b.update(at(v, 0.2))
    assert early.load is Load.CARRIED and not early.unload
    descending = b.update(at(v, 1.0))
    assert descending.load is Load.SETTING_DOWN and not descending.unload
    low = descending.refs.box_center[2]  # type: ignore[union-attr]
    assert 0.6 < low < BOX[2]
    e = dataclasses.replace(v.estimates, load=0.5 * 10.0 * GRAVITY, set_down_mass=9.5)
    touch = b.update(at(v, 1.1, estimates=e))
    assert isinstance(touch.unload, Unload) and not touch.done
    assert touch.unload.mass == 9.5 and touch.unload.load == pytest.approx(0.5 * 10.0 * GRAVITY)
    assert touch.unload.start == pytest.approx(11.1)
    assert not b.update(at(v, 1.1 + 0.9, estimates=e)).done
    assert b.update(at(v, 1.1 + 1.0, estimates=e)).done  # unload_time after the touch-down


def test_an_unfiltered_place_follows_the_measured_load_at_once() -> None:
    v = _place(controller={"set_down_filter": False})
    b = make_behaviour(v.phase)
    assert b.start(v).load is Load.SETTING_DOWN
    assert b.update(at(v, 0.1)).load is Load.SETTING_DOWN


def test_a_light_box_touches_down_when_the_stand_pushes_it_up() -> None:
    assert Place.touch_down_load(0.05 * GRAVITY) == -Place.PRESS_N


def test_the_release_opens_the_hands() -> None:
    v = view(Action.RELEASE, duration=1.0, targets={"release_distance": 0.08},
             refs=holding(BOX, gap=-0.01))  # fmt: skip
    cmds, v = _run(v)
    assert cmds[1].grasp is Grasp.OPEN and cmds[1].identify is False
    assert cmds[-1].done and v.refs.gap == pytest.approx({"left": 0.08, "right": 0.08})


def test_the_step_back_brings_the_hands_home_then_walks_back() -> None:
    r = holding(BOX, com_z=0.75)
    r.palm_axis = {"left": np.array([0.0, -1.0, 0.0]), "right": np.array([0.0, 1.0, 0.0])}
    v = view(Action.STEP_BACK, duration=1.0, targets={"goal": (-0.2, 0.0, 0.0)}, refs=r)
    cmds, end = _run(v)
    start = cmds[1]
    assert start.fade_unload == StepBack.HOME_S
    assert not start.refs.hands_active and start.refs.palm_axis["left"] is None  # type: ignore[union-attr]
    home = [i for i, c in enumerate(cmds[2:]) if c.walk is not None]
    assert len(home) == 1 and home[0] * v.dt == pytest.approx(StepBack.HOME_S)
    assert cmds[-1].done and end.refs.com_z == pytest.approx(COM[2])
    # the hands at their nominal place, moved back with the feet
    for s in ("left", "right"):
        assert end.refs.hand_free[s] == pytest.approx(HANDS[s] + [-0.2, 0.0, 0.0], abs=0.01)


def test_the_step_back_starts_its_free_hands_where_the_held_ones_were() -> None:
    """No jump of the hands' targets when the released hands go free (the free targets were
    left at the squat's pregrasp: the IK's hands jumped 7 cm for a tick)."""
    r = holding(BOX)
    r.hand_free = {s: np.asarray(BOX) + np.array([-0.3, 0.0, -0.2]) for s in ("left", "right")}
    v = view(Action.STEP_BACK, duration=1.0, targets={"goal": (-0.2, 0.0, 0.0)}, refs=r)
    b = make_behaviour(v.phase)
    b.enter(v)
    start = b.start(v)
    assert start.refs is not None and not start.refs.hands_active
    for s in ("left", "right"):
        assert start.refs.hand_target(s) == pytest.approx(r.hand_target(s))


def test_the_walk_height_counts_the_held_object_only_while_holding() -> None:
    e = estimates(object_mass=10.0, object_com=np.array([0.4, 0.0, 1.0]))
    v = view(Action.WALK, estimates=e)
    assert v.walk_height(0.8) == pytest.approx((BODY.mass * 0.8 + 10.0) / (BODY.mass + 10.0))
    assert dataclasses.replace(v, holding=False).walk_height(0.8) == 0.8
    assert references().copy().feet["left"] is not references().feet["left"]
