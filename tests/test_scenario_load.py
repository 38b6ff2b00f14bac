"""Scenario format: loading, --set overrides, errors naming file and key, exit conditions."""

from __future__ import annotations

import pytest

from wbc.cli.main import main
from wbc.errors import ConfigError
from wbc.models.compensation import Compensation
from wbc.scenario import PhaseStatus, apply_override, evaluate, load_scenario
from wbc.scenario.conditions import ExitCondition

TASK_SCENARIOS = ["carry_box", "carry_box_g1", "squat", "stand", "walk"]


@pytest.mark.parametrize("name", TASK_SCENARIOS)
def test_shipped_scenarios_validate(name):
    scenario = load_scenario(name)
    assert scenario.phases, "a scenario has phases"
    assert len({p.name for p in scenario.phases}) == len(scenario.phases)


def test_stand_is_one_stand_phase():
    s = load_scenario("stand")
    assert [(p.name, p.action.value, p.duration) for p in s.phases] == [("stand", "stand", 10.0)]
    assert load_scenario("stand", ["phases.stand.duration=2"]).phases[0].duration == 2.0


def test_overrides_reach_nested_keys_list_items_and_named_phases():
    s = load_scenario(
        "carry_box",
        [
            "world.object.mass=15",
            "world.object.com_offset=[0.04, 0, 0]",
            "controller.compensation=none",
            "world.stands[1].position=[1.6, 0.0, 0.275]",
            "phases.walk.targets.steps=9",
            "phases[1].duration=4.5",
        ],
    )
    assert s.world.object is not None and s.world.object.mass == 15.0
    assert s.world.object.com_offset == (0.04, 0.0, 0.0)
    assert s.controller.compensation is Compensation.NONE
    assert s.world.stands[1].position == (1.6, 0.0, 0.275)
    assert next(p for p in s.phases if p.name == "walk").targets.steps == 9
    assert s.phases[1].duration == 4.5


@pytest.mark.parametrize(
    ("override", "key", "choice"),
    [
        ("controller.compensation=maybe", "controller.compensation", "waist_shift"),
        ("controller.engine=pink", "controller.engine", "placo"),
        ("phases[0].action=dance", "phases[0].action", "squeeze"),
        ("controller.bogus=1", "controller.bogus", "compensation"),
        ("world.object.mass=-2", "world.object.mass", None),
    ],
)
def test_bad_values_name_file_key_and_choices(override, key, choice):
    with pytest.raises(ConfigError) as err:
        load_scenario("carry_box", [override])
    msg = str(err.value)
    assert "carry_box.yaml" in msg and key in msg
    if choice is not None:
        assert choice in msg


@pytest.mark.parametrize(
    ("override", "key", "choices"),
    [
        ("phases.squat.targets.release_distance=0.1", "phases[1].targets.release_distance",
         ["com_drop", "com_shift", "hand_clearance", "grasp_offset", "lean"]),
        ("phases.squeeze.targets.com_drop=0.1", "phases[3].targets.com_drop", None),
        ("phases.release.targets.steps=2", "phases[11].targets.steps", ["release_distance"]),
    ],
)  # fmt: skip
def test_a_target_the_action_does_not_read_is_refused(override, key, choices):
    """A target changes nothing on an action that does not read it: refused, naming the
    phase's key and the targets the action reads (``ACTION_TARGETS``)."""
    with pytest.raises(ConfigError) as err:
        load_scenario("carry_box", [override])
    assert err.value.key == key and "does not read this target" in str(err.value)
    assert (sorted(err.value.choices) if err.value.choices else None) == (
        sorted(choices) if choices else None
    )


def test_a_resolved_scenario_loads_again(tmp_path):
    """``DIR/scenario.yaml`` writes every target of every phase, the unread ones at their
    defaults: it loads as the scenario it came from."""
    import yaml

    scenario = load_scenario("carry_box")
    path = tmp_path / "scenario.yaml"
    path.write_text(yaml.safe_dump(scenario.model_dump(mode="json"), sort_keys=False))
    again = load_scenario(path)
    assert again.model_dump(exclude={"name"}) == scenario.model_dump(exclude={"name"})


def test_bad_override_syntax_and_missing_phase_name():
    with pytest.raises(ConfigError, match="key=value"):
        load_scenario("carry_box", ["controller.compensation"])
    with pytest.raises(ConfigError, match="walk"):  # lists the phase names there are
        load_scenario("carry_box", ["phases.jog.duration=1"])


def test_apply_override_parses_yaml_values():
    data: dict = {"a": {"b": [1, {"name": "x", "c": 0}]}}
    apply_override(data, "a.b[1].c=2.5")
    apply_override(data, "a.b.x.d=[1, 2]")
    apply_override(data, "a.e=true")
    assert data["a"]["b"][1] == {"name": "x", "c": 2.5, "d": [1, 2]}
    assert data["a"]["e"] is True


def test_exit_conditions_compose():
    cond = ExitCondition.model_validate(
        {"any": [{"all": [{"force_above": 50.0}, {"timeout": 1.0}]}, {"lifted": True}]}
    )
    assert not evaluate(cond, PhaseStatus(time=2.0, squeeze_force=40.0))
    assert evaluate(cond, PhaseStatus(time=2.0, squeeze_force=60.0))
    assert not evaluate(cond, PhaseStatus(time=0.5, squeeze_force=60.0))
    assert evaluate(cond, PhaseStatus(time=0.0, lifted=True))
    err = ExitCondition.model_validate({"task_error": {"task": "left_hand", "below": 0.01}})
    assert evaluate(err, PhaseStatus(task_errors={"left_hand": 0.005}))
    assert not evaluate(err, PhaseStatus(task_errors={"left_hand": 0.05}))
    assert not evaluate(err, PhaseStatus())  # unknown task: not reached


def test_exit_condition_needs_exactly_one_key():
    with pytest.raises(ValueError):
        ExitCondition.model_validate({"timeout": 1.0, "lifted": True})
    with pytest.raises(ValueError):
        ExitCondition.model_validate({})


def test_phase_without_duration_or_exit_is_an_error(tmp_path):
    text = (
        "name: t\nrobot: talos\nworld: {object: {mass: 1.0}}\n"
        "phases:\n  - {name: a, action: stand}\n"
    )
    path = tmp_path / "t.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError, match=r"phases\[0\]"):
        load_scenario(path)


def test_validate_cli_exit_codes(capsys):
    assert main(["validate", "carry_box"]) == 0
    assert "valid" in capsys.readouterr().out
    assert main(["validate", "carry_box", "--set", "controller.compensation=x"]) == 2
    assert "controller.compensation" in capsys.readouterr().err
    assert main(["validate", "no_such_scenario"]) == 2


def test_an_element_of_a_default_list_is_set_like_a_written_one():
    """carry_box writes no com_offset (the default): its x is still set by index."""
    s = load_scenario("carry_box", ["world.object.com_offset.0=0.04"])
    assert tuple(s.world.object.com_offset) == (0.04, 0.0, 0.0)
