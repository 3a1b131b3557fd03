"""The defense registry and protocol: a user's defense is a class, registered by name."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from fkmujoco.errors import UserError
from fkmujoco.game.defenses import (
    DEFENSE_NAMES,
    GOALIE,
    IDLE,
    Defense,
    DefenseDecision,
    GoalieOnlyDefense,
    RoleAssignment,
    RoleDefense,
    as_defense,
    defense_name,
    describe_defenses,
    make_defense,
    register_defense,
    unregister_defense,
)
from fkmujoco.game.episode import run_episode
from fkmujoco.physics.simulator import Simulator


class Still:
    """Every blue robot stays where it is; the lowest-numbered is the goalie."""

    name = "still"

    def __init__(self, tag: str = "") -> None:
        self.tag = tag
        self.resets = self.calls = 0

    def reset(self) -> None:
        self.resets += 1

    def decide(self, snapshot, kicked):
        self.calls += 1
        pose = snapshot.robot_pose
        return DefenseDecision(
            {i: RoleAssignment(i, GOALIE if i == 6 else IDLE, pose[i].copy()) for i in range(6, 12)}
        )


@pytest.fixture
def registered():
    register_defense("still", Still, description="nobody moves")
    yield
    unregister_defense("still")


BUILTINS = (
    "time", "angle", "combined", "none", "time-shotblock", "angle-shotblock", "combined-shotblock",
)  # fmt: skip


def test_the_builtins_are_registered_in_order():
    assert tuple(DEFENSE_NAMES) == BUILTINS
    assert DEFENSE_NAMES == BUILTINS
    assert describe_defenses().startswith("time, angle, combined, none (goalie only), ")
    assert "time-shotblock (shot-blocking variant)" in describe_defenses()
    assert isinstance(make_defense("combined"), RoleDefense)
    assert isinstance(make_defense("none"), GoalieOnlyDefense)
    assert make_defense("angle").name == "angle"
    variant = make_defense("angle-shotblock")
    assert variant.name == "angle-shotblock" and variant.measure == "angle"
    assert variant.shot_blocking and not make_defense("angle").shot_blocking


def test_a_registered_defense_is_known_everywhere(registered):
    assert "still" in DEFENSE_NAMES and DEFENSE_NAMES[-1] == "still"
    assert "still (nobody moves)" in describe_defenses()
    assert defense_name(" Still ") == "still"
    assert isinstance(make_defense("still", tag="x"), Still)
    assert make_defense("still", tag="x").tag == "x"
    with pytest.raises(UserError, match=r"unknown defense 'zonal' \(choose from .*k, still\)"):
        make_defense("zonal")


def test_the_name_is_gone_once_unregistered():
    register_defense("still", Still)
    unregister_defense("still")
    assert "still" not in DEFENSE_NAMES
    with pytest.raises(UserError, match="unknown defense 'still'"):
        make_defense("still")


def test_names_are_checked_and_not_taken_twice(registered):
    with pytest.raises(UserError, match="already registered"):
        register_defense("still", Still)
    with pytest.raises(UserError, match="already registered"):
        register_defense("time", Still)
    register_defense("still", lambda: Still("again"), replace=True)
    assert make_defense("still").tag == "again"
    for bad in ("", "Two Words", "Upper", None):
        with pytest.raises(UserError, match="defense name"):
            register_defense(bad, Still)
    with pytest.raises(UserError, match="not callable"):
        register_defense("other", "Still")


def test_an_object_without_the_protocol_is_refused():
    class NoDecide:
        name = "broken"

        def reset(self):
            pass

    with pytest.raises(UserError, match=r"defense 'broken' \(NoDecide\) has no decide"):
        as_defense(NoDecide())
    register_defense("broken", NoDecide)
    try:
        with pytest.raises(UserError, match="has no decide"):
            make_defense("broken")
    finally:
        unregister_defense("broken")
    assert isinstance(Still(), Defense) and not isinstance(NoDecide(), Defense)


def test_run_episode_takes_a_registered_name_and_an_object(registered):
    sim = Simulator()
    by_name = run_episode("fk1", "still", (2.5, 1.5), seed=2, sim=sim).info
    mine = Still()
    by_object = run_episode("fk1", mine, (2.5, 1.5), seed=2, sim=sim).info
    assert by_name["defense"] == by_object["defense"] == "still"
    # reset as the episode starts and after placing the robots, then called every frame
    assert mine.resets == 2 and mine.calls > 60
    for key in ("reward", "outcome", "kick_time", "end_time", "receiver", "violations"):
        assert by_name[key] == by_object[key], key


def test_a_builtin_object_plays_as_its_name():
    sim = Simulator()
    a = run_episode("fk3", "combined", (2.5, 1.5), seed=5, sim=sim).info
    b = run_episode("fk3", make_defense("combined"), (2.5, 1.5), seed=5, sim=sim).info
    a.pop("wall_seconds"), b.pop("wall_seconds")
    assert a == b


def test_bad_defense_and_plan_arguments_are_one_line_errors():
    with pytest.raises(UserError, match="unknown defense 'zonal'"):
        run_episode("fk1", "zonal", (2.5, 1.5))
    with pytest.raises(UserError, match="neither a plan id nor a Plan"):
        run_episode(3, "time", (2.5, 1.5))


def test_the_registry_imports_no_kernel():
    """Help texts read the names: that must not compile or load MuJoCo or numba."""
    code = (
        "import sys; from fkmujoco.game.defenses import DEFENSE_NAMES, describe_defenses; "
        "describe_defenses(); list(DEFENSE_NAMES); "
        "print(sorted(m for m in ('numba', 'mujoco', 'fkmujoco.game.defenses.roles') "
        "if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_decisions_from_assignments_keep_their_rows():
    pose = np.arange(36, dtype=float).reshape(12, 3)
    d = DefenseDecision(
        {i: RoleAssignment(i, GOALIE if i == 6 else IDLE, pose[i]) for i in range(6, 12)}
    )
    assert d.robots.tolist() == list(range(6, 12))
    assert d.with_role(GOALIE) == [6]
    np.testing.assert_array_equal(d.target_rows, pose[6:])
