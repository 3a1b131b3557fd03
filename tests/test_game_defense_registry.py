"""The defense registry and protocol: a user's defense is a class, registered by name."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from fkmujoco.errors import UserError
from fkmujoco.game.defenses import (
    DEFENSES,
    GOALIE,
    IDLE,
    Defense,
    DefenseDecision,
    GoalieOnlyDefense,
    RoleAssignment,
    RoleDefense,
    as_defense,
    make_defense,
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
    DEFENSES.register("still", Still, description="nobody moves")
    yield
    DEFENSES.unregister("still")


BUILTINS = (
    "time", "angle", "combined", "none", "time-shotblock", "angle-shotblock", "combined-shotblock",
)  # fmt: skip


def test_the_builtins_are_registered_in_order():
    assert tuple(DEFENSES) == DEFENSES.names() == BUILTINS
    assert DEFENSES.describe().startswith("time, angle, combined, none (goalie only), ")
    assert "time-shotblock (shot-blocking variant)" in DEFENSES.describe()
    assert all(DEFENSES[n].lazy for n in BUILTINS)  # import paths: nothing loaded to list them
    assert isinstance(make_defense("combined"), RoleDefense)
    assert isinstance(make_defense("none"), GoalieOnlyDefense)
    assert make_defense("angle").name == "angle"
    variant = make_defense("angle-shotblock")
    assert variant.name == "angle-shotblock" and variant.measure == "angle"
    assert variant.shot_blocking and not make_defense("angle").shot_blocking


def test_a_registered_defense_is_known_everywhere(registered):
    assert "still" in DEFENSES and DEFENSES.names()[-1] == "still" and " STILL" in DEFENSES
    assert "still (nobody moves)" in DEFENSES.describe()
    assert DEFENSES.key(" Still ") == "still" and DEFENSES["still"].target is Still
    assert isinstance(make_defense("still", tag="x"), Still)
    assert make_defense("still", tag="x").tag == "x"
    with pytest.raises(UserError, match=r"unknown defense 'zonal' \(choose from .*k, still\)"):
        make_defense("zonal")


def test_the_name_is_gone_once_unregistered():
    DEFENSES.register("still", Still)
    DEFENSES.unregister("still")
    assert "still" not in DEFENSES
    with pytest.raises(UserError, match="unknown defense 'still'"):
        make_defense("still")


def test_names_are_checked_and_not_taken_twice(registered):
    with pytest.raises(UserError, match="already registered"):
        DEFENSES.register("still", Still)
    with pytest.raises(UserError, match="already registered"):
        DEFENSES.register("time", Still)
    DEFENSES.register("still", lambda: Still("again"), replace=True)
    assert make_defense("still").tag == "again"
    for bad in ("", "Two Words", "Upper", None):
        with pytest.raises(UserError, match="defense name"):
            DEFENSES.register(bad, Still)
    with pytest.raises(UserError, match="not callable"):
        DEFENSES.register("other", 3)
    with pytest.raises(UserError, match="'Still' is not 'package.module:attribute'"):
        DEFENSES.register("other", "Still")


def test_a_lazy_entry_is_imported_when_first_built():
    DEFENSES.register("still-lazy", "tests.test_game_defense_registry:Still", kwargs={"tag": "k"})
    DEFENSES.register("missing", "tests.no_such_module:Still")
    try:
        assert make_defense("still-lazy").tag == "k"
        assert make_defense("still-lazy", tag="given").tag == "given"  # the caller's win
        with pytest.raises(UserError, match="no module 'tests.no_such_module'"):
            make_defense("missing")
    finally:
        DEFENSES.unregister("still-lazy")
        DEFENSES.unregister("missing")


def test_an_object_without_the_protocol_is_refused():
    class NoDecide:
        name = "broken"

        def reset(self):
            pass

    with pytest.raises(UserError, match=r"defense 'broken' \(NoDecide\) has no decide"):
        as_defense(NoDecide())
    DEFENSES.register("broken", NoDecide)
    try:
        with pytest.raises(UserError, match="has no decide"):
            make_defense("broken")
    finally:
        DEFENSES.unregister("broken")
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
        "import sys; from fkmujoco.game.defenses import DEFENSES; "
        "DEFENSES.describe(); list(DEFENSES); "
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
