"""One free kick in the simulation: reproducible, validated, physical, recorded."""

import json

import numpy as np
import pytest

from fkmujoco.cli import main
from fkmujoco.constants import CONTROL_DT
from fkmujoco.errors import UserError
from fkmujoco.game.episode import run_episode
from fkmujoco.game.rules import OUTCOMES
from fkmujoco.physics.simulator import Simulator

REQUIRED = {
    "plan",
    "defense",
    "ball",
    "seed",
    "reward",
    "outcome",
    "kick_time",
    "end_time",
    "receiver",
    "violations",
    "sim_seconds",
    "wall_seconds",
}


@pytest.fixture(scope="module")
def sim():
    return Simulator()


@pytest.fixture(scope="module")
def recorded(sim):
    return run_episode("fk3", "combined", (2.5, 1.5), seed=3, record=True, sim=sim)


def _strip(info):
    return {k: v for k, v in info.items() if k != "wall_seconds"}


def test_result_has_the_contract_fields(recorded):
    info = recorded.info
    assert REQUIRED <= set(info)
    assert info["outcome"] in OUTCOMES and info["reward"] in (0, 1)
    assert info["reward"] == int(info["outcome"] == "goal")
    json.dumps(info)


def test_same_seed_same_episode(sim, recorded):
    again = run_episode("fk3", "combined", (2.5, 1.5), seed=3, sim=Simulator())
    assert _strip(again.info) == _strip(recorded.info)


def test_other_seed_other_episode(sim, recorded):
    other = run_episode("fk3", "combined", (2.5, 1.5), seed=4, sim=sim)
    assert _strip(other.info) != _strip(recorded.info)


def test_nothing_is_teleported(recorded):
    tr = recorded.trace
    step = np.diff(tr.robot_pose[:, :, :2], axis=0)
    assert np.hypot(step[..., 0], step[..., 1]).max() < 4.5 * CONTROL_DT
    ball = np.diff(tr.ball_pos[:, :2], axis=0)
    assert np.hypot(ball[:, 0], ball[:, 1]).max() < 8.6 * CONTROL_DT


def test_defenders_keep_off_the_ball_before_the_kick(recorded):
    tr, info = recorded.trace, recorded.info
    before = tr.t < (info["kick_time"] or tr.t[-1])
    d = np.hypot(*(tr.robot_pose[before][:, 6:, :2] - tr.ball_pos[before][:, None, :2]).T)
    assert d.min() - 0.09 > 0.45  # the rule's 0.5 m, measured from the body


def test_goalie_only_is_beatable(sim):
    rewards = [
        run_episode("fk3", "none", (2.5, 1.5), seed=s, sim=sim).info["reward"] for s in range(3)
    ]
    assert sum(rewards) >= 2


def test_stopping_early_keeps_the_reward(sim):
    for seed in range(3):
        full = run_episode("fk1", "time", (3.0, 2.0), seed=seed, early_stop=False, sim=sim).info
        early = run_episode("fk1", "time", (3.0, 2.0), seed=seed, sim=sim).info
        assert full["reward"] == early["reward"] == full["reward_full"]
        assert early["end_time"] <= full["end_time"]


@pytest.mark.parametrize(
    "plan, defense, ball, word",
    [
        ("fk9", "time", (2.5, 1.5), "fk9"),
        ("fk1", "zonal", (2.5, 1.5), "zonal"),
        ("fk1", "time", (5.0, 1.5), "off the field"),
        ("fk1", "time", (3.9, 0.2), "defense area"),
    ],
)
def test_bad_input_names_the_value(sim, plan, defense, ball, word):
    with pytest.raises(UserError, match=word):
        run_episode(plan, defense, ball, sim=sim)


def test_kick_cli_json_and_errors(capsys):
    argv = ["kick", "--plan", "fk2", "--defense", "angle", "--ball", "2", "1", "--json"]
    assert main(argv) == 0
    info = json.loads(capsys.readouterr().out)
    assert REQUIRED <= set(info) and info["plan"] == "fk2"
    assert main(["kick", "--plan", "fk2", "--defense", "angle", "--ball", "2", "x"]) == 2
    err = capsys.readouterr().err.strip()
    assert "'x'" in err and "\n" not in err
    assert main(["kick", "--plan", "fk2", "--defense", "angle", "--ball", "9", "1"]) == 2
    assert "off the field" in capsys.readouterr().err


# ---- rule audit: causes of the committed study's fouls, fixed in the behaviour ----------
def test_defender_targets_are_kept_apart_before_the_kick():
    """Blockers 0.20 m from the interceptor's spot (the motion keeps 0.25 m) pushed each
    other inside the 0.5 m circle: targets are now DEFENDER_SEPARATION apart."""
    from fkmujoco.constants import FIELD_2015
    from fkmujoco.game.defenses import DefenseDecision, RoleAssignment, separate_defenders
    from fkmujoco.skills.defend import DEFENDER_SEPARATION

    ball = np.array([2.0, 0.5])
    wait = np.array([2.7, 0.36, np.pi])
    near = wait + [0.0, 0.2, 0.0]
    dec = DefenseDecision(
        {
            6: RoleAssignment(6, "goalie", np.array([4.2, 0.1, np.pi])),
            7: RoleAssignment(7, "interceptor", wait.copy()),
            8: RoleAssignment(8, "blocker", near.copy()),
            9: RoleAssignment(9, "marker", np.array([1.0, 2.0, 0.0])),
        }
    )
    separate_defenders(dec, ball, FIELD_2015)
    t = {i: a.target[:2] for i, a in dec.assignments.items()}
    assert np.allclose(t[7], wait[:2]) and np.allclose(t[6], [4.2, 0.1])
    assert np.allclose(t[9], [1.0, 2.0])  # uncrowded: untouched
    assert np.hypot(*(t[8] - t[7])) >= DEFENDER_SEPARATION
    # stepped back along its own ray from the ball
    u0, u1 = near[:2] - ball, t[8] - ball
    assert abs(u0[0] * u1[1] - u0[1] * u1[0]) < 1e-9 and np.hypot(*u1) > np.hypot(*u0)


def test_kick_waits_until_attackers_are_clear_of_the_area():
    from fkmujoco.constants import ROBOT, RULES
    from fkmujoco.game.attack import KICK_AREA_SLACK, attackers_clear_of_area
    from fkmujoco.state import Snapshot

    pose = np.zeros((12, 3))
    pose[:6, :2] = [[1.9, 1.0], [2.5, 0.0], [1.0, 2.0], [1.0, -2.0], [0.0, 0.0], [-4.2, 0]]
    vel = np.zeros((12, 3))
    snap = Snapshot(0.0, pose, vel, np.array([2.0, 1.0, 0.02]), np.zeros(3))
    assert attackers_clear_of_area(snap)
    edge = 3.5 - RULES.attacker_defense_area_margin - ROBOT.radius  # body exactly 0.2 m out
    pose[1, :2] = [edge - KICK_AREA_SLACK / 2, 0.0]  # legal, but within the slack
    assert not attackers_clear_of_area(snap)
    pose[1, :2] = [edge - 2 * KICK_AREA_SLACK, 0.0]
    assert attackers_clear_of_area(snap)
    vel[1, :2] = [1.0, 0.0]  # running at the area: in the slack 0.1 s ahead
    assert not attackers_clear_of_area(snap)


def test_free_kick_dribble_in_aims_at_the_spot_not_the_pushed_ball():
    """Aimed into the ball where it is, a kicker whose roller has not caught the ball yet
    pushes it along (5 cm puts it in play, then the next contact is a double touch)."""
    from fkmujoco.skills.ball_handling import DRIBBLE_IN_OVERLAP, HOLD_DISTANCE, KickAt
    from fkmujoco.state import Snapshot

    spot = np.array([2.0, 1.0])
    aim = np.array([3.0, 1.0])  # along +x
    ball = spot + [0.015, 0.0]  # already pushed 1.5 cm
    pose = np.zeros((12, 3))
    pose[:, 0] = -3.0
    pose[:, 1] = np.linspace(-2.5, 2.5, 12)
    pose[0] = (ball[0] - 0.14, ball[1], 0.0)  # on the line, behind, not yet in the mouth
    snap = Snapshot(0.0, pose, np.zeros((12, 3)), np.array([*ball, 0.0215]), np.zeros(3))
    free_kick = KickAt(0, aim, 4.0, anchor=spot).update(snap)
    assert free_kick.target[0] == pytest.approx(spot[0] - (HOLD_DISTANCE - DRIBBLE_IN_OVERLAP))
    loose = KickAt(0, aim, 4.0).update(snap)  # a ball in play: follow it
    assert loose.target[0] == pytest.approx(ball[0] - (HOLD_DISTANCE - DRIBBLE_IN_OVERLAP))


def test_free_kick_dribble_in_meets_a_ball_nudged_sideways_square():
    """Across the aim line the dribble-in follows the ball: the spot alone put the mouth
    2 cm beside a ball nudged sideways, and the kicker pressed at its side until the 10 s
    ran out (fk4 vs Angle at (2.5, 0.5), seed 4101446602, in the 2026-12-13 study)."""
    from fkmujoco.skills.ball_handling import DRIBBLE_IN_OVERLAP, HOLD_DISTANCE, KickAt
    from fkmujoco.state import Snapshot

    spot = np.array([2.0, 1.0])
    aim = np.array([3.0, 1.0])  # along +x
    ball = spot + [0.01, 0.02]  # 1 cm ahead, 2 cm to the left
    pose = np.zeros((12, 3))
    pose[:, 0] = -3.0
    pose[:, 1] = np.linspace(-2.5, 2.5, 12)
    pose[0] = (ball[0] - 0.14, ball[1], 0.0)
    snap = Snapshot(0.0, pose, np.zeros((12, 3)), np.array([*ball, 0.0215]), np.zeros(3))
    target = KickAt(0, aim, 4.0, anchor=spot).update(snap).target[:2]
    u = (aim - ball) / np.linalg.norm(aim - ball)
    across = np.array([-u[1], u[0]])
    assert (target - ball) @ across == pytest.approx(0.0, abs=1e-12)  # on the ball's line
    assert (target - spot) @ u == pytest.approx(-(HOLD_DISTANCE - DRIBBLE_IN_OVERLAP))


def test_kick_with_the_ball_nudged_off_the_spot_is_taken(sim):
    """The one kick of the 2026-12-13 study never taken (see the test above)."""
    info = run_episode("fk4", "angle", (2.5, 0.5), 4101446602, sim=sim).info
    assert info["kick_time"] is not None and info["kick_time"] < 6.0, info["kick_time"]
    assert info["violations"] == []


@pytest.mark.parametrize(
    "plan, defense, ball, seed, kind",
    [
        # fouled in the committed study; fouls again without the targets' separation
        ("fk5", "combined", (2.5, 1.0), 1406371295, "defender_distance"),
        # fouls again with the 11 cm clearance margin (a fresh-sample kick)
        ("fk2", "angle", (4.0, 2.0), 900078, "defender_distance"),
        # fouled in the committed study; fouls again without the kick's keep-out gate
        ("fk4", "combined", (3.0, 2.5), 312311729, "attacker_defense_area"),
    ],
)
def test_formerly_fouled_kicks_are_legal(sim, plan, defense, ball, seed, kind):
    """Kicks that fouled before the rule audit's fixes replay legal."""
    info = run_episode(plan, defense, ball, seed=seed, sim=sim).info
    assert info["violations"] == [], (kind, info["violations"])


@pytest.mark.parametrize(
    "plan, defense, seed", [("fk5", "angle", 612232487), ("fk2", "combined", 3225526636)]
)
def test_kicker_commits_when_two_passes_score_alike(sim, plan, defense, seed):
    """The 2 kicks of the 2026-12-13 study that were never taken: the best receiver flipped
    between robots whose passes go opposite ways, so the kicker's hover pose jumped across
    the ball at every re-evaluation and it kicked at 9.1 s or not at all. With the choice's
    hysteresis it lines up and kicks well before the 10 s limit."""
    info = run_episode(plan, defense, (2.5, 1.0), seed, sim=sim).info
    assert info["kick_time"] is not None and info["kick_time"] < 6.0, info["kick_time"]
    assert info["violations"] == []


def test_attack_gives_up_when_the_defense_has_won_the_ball(sim):
    """A defender held the ball 0.5 s uncontested, then our shooter stole it back and
    scored (before the attack gave up, stopping early lost that goal): now the attack
    stops in the full run too, so the early and the full reward agree.

    Which seeds give up depends on the CPU (a last-digit difference in MuJoCo's SIMD
    kernels grows into another episode; seed 82 of fk2 did on the Xeon, not on an EPYC),
    so the test takes the first seeds that do at a spot where about a third of the kicks
    give up (fk1 against Angle at (1.5, 1.0): 9 of seeds 0-24 on the EPYC); 30 seeds
    without one would be a change of the game, not of the machine."""
    found = []
    for seed in range(30):
        early = run_episode("fk1", "angle", (1.5, 1.0), seed, sim=sim)
        if any(e.kind == "attack_over" for e in early.events):
            full = run_episode("fk1", "angle", (1.5, 1.0), seed, sim=sim, early_stop=False)
            assert early.info["reward"] == full.info["reward_full"], seed
            assert any(e.kind == "attack_over" for e in full.events), seed
            found.append(seed)
            if len(found) == 2:
                break
    assert found, "no kick of fk1 against Angle at (1.5, 1.0) gave up in seeds 0-29"


def test_frame_start_writes_the_defense_rows_into_a_cleared_plan():
    """The episode's one compiled call per frame: the plan and commands cleared, then
    each defender's target, keep-out, ball avoidance and arrival speed by role."""
    from fkmujoco.game.defenses import DefenseDecision, RoleAssignment
    from fkmujoco.game.episode import (
        _PLAN_CONSTANTS,
        DEFENDER_ARRIVE_SPEED,
        DEFENDER_BALL_CLEARANCE,
        _start_frame,
    )
    from fkmujoco.skills.motion import KEEP_OUT_OWN, MotionPlan
    from fkmujoco.state import Commands

    dec = DefenseDecision(
        {
            7: RoleAssignment(7, "interceptor", np.array([1.0, 2.0, 0.5]), may_touch_ball=True),
            6: RoleAssignment(6, "goalie", np.array([4.2, 0.1, 3.0]), may_touch_ball=True),
            9: RoleAssignment(9, "marker", np.array([2.0, -1.0, 0.0]), threat_rank=1, marked=2),
        }
    )
    plan, cmd = MotionPlan(), Commands()
    for kicked in (False, True):
        plan.target[:] = 7.0  # stale values of the last frame
        plan.avoid_ball[:] = True
        plan.max_speed[:] = 1.0
        cmd.kick_speed[:] = 3.0
        cmd.dribble[:] = True
        g = _start_frame(
            dec.robots, dec.role_codes, dec.target_rows, dec.touch, kicked,
            plan.target, plan.avoid_ball, plan.ball_clearance, plan.keep_out_defense,
            plan.max_speed, plan.arrive_speed, plan.max_yaw_rate, cmd.kick_speed,
            cmd.dribble, _PLAN_CONSTANTS,
        )  # fmt: skip
        assert g == 6
        assert np.array_equal(
            plan.target[[6, 7, 9]], [[4.2, 0.1, 3.0], [1.0, 2.0, 0.5], [2.0, -1.0, 0.0]]
        )
        assert np.isnan(plan.target[[0, 8, 10, 11]]).all() and np.isnan(plan.max_speed).all()
        assert not cmd.kick_speed.any() and not cmd.dribble.any()
        assert plan.keep_out_defense.tolist() == [0] * 7 + [KEEP_OUT_OWN, 0, KEEP_OUT_OWN, 0, 0]
        if not kicked:  # every defender keeps its distance from the ball
            assert plan.avoid_ball.tolist() == [False] * 6 + [True, True, False, True, False, False]
            assert (plan.ball_clearance[[6, 7, 9]] == DEFENDER_BALL_CLEARANCE).all()
            assert not plan.arrive_speed.any()
        else:  # goalie and interceptor may play the ball and arrive moving
            assert plan.avoid_ball.tolist() == [False] * 9 + [True, False, False]
            assert np.isnan(plan.ball_clearance).all()
            assert plan.arrive_speed.tolist() == [0.0] * 6 + [DEFENDER_ARRIVE_SPEED] * 2 + [0.0] * 4


def test_defense_rows_are_the_separation_then_the_frame_start():
    """``defense_frame``'s one compiled call (``_defense_rows``) leaves the decision, the
    plan and the commands as ``separate_defenders`` (before the kick) followed by
    ``_start_frame`` did, bit for bit, on crowded random decisions of every role."""
    from fkmujoco.constants import FIELD_2015
    from fkmujoco.game.defenses import DefenseDecision, RoleAssignment, separate_defenders
    from fkmujoco.game.defenses.separation import separation_constants
    from fkmujoco.game.episode import _PLAN_CONSTANTS, _defense_rows, _start_frame
    from fkmujoco.skills.motion import MotionPlan
    from fkmujoco.state import Commands

    rng = np.random.default_rng(31)
    roles = ("goalie", "interceptor", "blocker", "blocker", "marker", "marker")
    moved = 0
    for k in range(300):
        ball = np.array([rng.uniform(0.5, 3.5), rng.uniform(-2.0, 2.0)])
        centre = ball + rng.normal(0.0, 0.8, 2)
        order = rng.permutation(6)
        dec = DefenseDecision(
            {
                6 + int(i): RoleAssignment(
                    6 + int(i),
                    roles[j],
                    np.r_[centre + rng.normal(0, 0.3, 2), 0.0],
                    may_touch_ball=j < 2,
                )  # fmt: skip
                for j, i in enumerate(order)
            }
        )
        kicked = k % 3 == 0
        ref = DefenseDecision.of_rows(
            dec.robots, dec.role_codes, dec.target_rows.copy(), dec.touch, dec.ranks,
            dec.marks, None,
        )  # fmt: skip
        plans, cmds = (MotionPlan(), MotionPlan()), (Commands(), Commands())
        if not kicked:
            separate_defenders(ref, ball, FIELD_2015)
        want = _start_frame(
            ref.robots, ref.role_codes, ref.target_rows, ref.touch, kicked,
            plans[1].target, plans[1].avoid_ball, plans[1].ball_clearance,
            plans[1].keep_out_defense, plans[1].max_speed, plans[1].arrive_speed,
            plans[1].max_yaw_rate, cmds[1].kick_speed, cmds[1].dribble, _PLAN_CONSTANTS,
        )  # fmt: skip
        before = dec.target_rows.copy()
        got = _defense_rows(
            dec.robots, dec.role_codes, dec.target_rows, dec.touch, kicked,
            float(ball[0]), float(ball[1]), *separation_constants(FIELD_2015),
            plans[0].target, plans[0].avoid_ball, plans[0].ball_clearance,
            plans[0].keep_out_defense, plans[0].max_speed, plans[0].arrive_speed,
            plans[0].max_yaw_rate, cmds[0].kick_speed, cmds[0].dribble, _PLAN_CONSTANTS,
        )  # fmt: skip
        assert got == want
        assert np.array_equal(dec.target_rows, ref.target_rows)
        for name in ("target", "avoid_ball", "ball_clearance", "keep_out_defense",
                     "max_speed", "arrive_speed", "max_yaw_rate"):  # fmt: skip
            a, b = getattr(plans[0], name), getattr(plans[1], name)
            assert np.array_equal(a, b, equal_nan=a.dtype.kind == "f"), name
        moved += not np.array_equal(before, dec.target_rows)
    assert moved > 20  # the separation moved targets


def test_info_logs_the_committed_pass_score_and_its_terms(recorded):
    """``pass_*`` are the committed choice's: the score the pass_planned event printed,
    a product of terms in [0, 1), and a runner-up from the plan's other receivers."""
    info = recorded.info
    [ev] = [e for e in recorded.trace.events if e.kind == "pass_planned"]
    assert f"score {info['pass_score']:.2f}" in ev.text
    assert 0.0 < info["pass_score"] < 1.0 and 0.0 <= info["pass_runner_up"] < 1.0
    assert info["pass_open_angle"] > 0 and info["pass_shot_distance"] > 0
    assert info["pass_point"] is not None and info["receiver"] is not None
