"""``fkmujoco/SSLFreeKick-v0``: robot-level control of the kicking team, for RL research.

The agent drives the six yellow robots (the attack) at the 60 Hz control rate on the
MuJoCo physics, as rSoccer's SSL environments do on rSim; one of the paper's
defenses plays the six blue robots, seeing the world with its per-episode latency,
exactly as in :func:`fkmujoco.game.episode.run_episode` (the same
:func:`~fkmujoco.game.episode.defenders_start` placement,
:func:`~fkmujoco.game.episode.defense_frame` and motion controller). The referee is
the study's :class:`~fkmujoco.game.rules.RuleMonitor`: the episode ends when it
decides (goal, out, save, interception, violation, timeout: no kick within 10 s, no
goal within 10 s of the kick); a violation by the kicking team (double touch, an
attacker near the defense area at the kick) ends it with reward 0 and names the
rule in ``info["rule"]``.

Start: the ball on a free-kick spot (drawn from the quadrant by the env's seeded
generator, or ``ball=``), the yellow team in a plan's setup formation
(``setup_plan=``, default the first plan: kicker behind the ball, receivers at the
plan's setup points, goalie home), the defenders where their defense sends them.

Action, ``Box(-1, 1, (30,))``: six rows (yellow robots 0..5) of five values,
``[forward, left, turn, kick, dribble]``: body-frame velocity ``forward, left`` x
:data:`SPEED_SCALE` m/s and yaw rate ``turn`` x :data:`YAW_RATE_SCALE` rad/s (the
scripted team's command limits), kick speed ``max(kick, 0)`` x the kicker's
maximum (it fires when the ball is in the mouth and the capacitor is charged),
dribbler on when ``dribble > 0``. This is the radio packet the simulator takes.

Observation, ``Box(-OBS_BOUND, OBS_BOUND, (90,), float32)``: for each robot in index
order (yellow 0..5, blue 0..5) ``x/X, y/Y, sin(yaw), cos(yaw), vx/V, vy/V, w/W``,
then the ball's ``x/X, y/Y, z/Z, vx/B, vy/B, vz/B``, with X, Y the half field plus
run-off (the walls), V = :data:`SPEED_SCALE`, W = :data:`YAW_RATE_SCALE`, Z the goal
height, B the rules' maximum ball speed; field frame (x toward the goal attacked),
world-frame velocities, perfect vision; clipped to ``OBS_BOUND``.

Reward: 1 at the step the referee awards a goal, else 0 (``reward="goal"``). With
``reward="shaped"`` every step also gets the change of the potential
``-|ball - goal centre| / field length`` (potential-based shaping, Ng et al. 1999:
it sums to the ball's net approach to the goal over the episode and leaves the
optimal policy unchanged).

Rendering (:mod:`fkmujoco.envs.render`): ``"rgb_array"`` frames of the field now from
the broadcast camera (``width``, ``height``, ``camera_name``); ``"rrd"`` a Rerun
recording of every episode, written by its last step when the referee ends it, else
(truncated by a wrapper such as ``TimeLimit``, which the env cannot see) by the next
``reset()``, ``close()`` or ``render()``.
"""

from __future__ import annotations

import math
import tempfile
from collections import deque
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from fkmujoco.constants import (
    BALL,
    BROADCAST_CAMERA,
    CONTROL_HZ,
    FIELD_2015,
    FRAME_HEIGHT,
    FRAME_WIDTH,
    N_ROBOTS,
    ROBOT,
    ROBOTS_PER_TEAM,
    RULES,
)
from fkmujoco.envs.options import (
    QUADRANT_X,
    QUADRANT_Y,
    QuadrantSpots,
    check_defense,
    check_reset_options,
    resolve_plans,
)
from fkmujoco.envs.render import RENDER_MODES, FrameSource, check_render_mode
from fkmujoco.errors import UserError
from fkmujoco.geometry import free_kick_spot_problem, goal_center
from fkmujoco.skills.motion import MotionLimits

ACTION_FIELDS = ("forward", "left", "turn", "kick", "dribble")
"""The five action values of one robot, in order."""
SPEED_SCALE = float(MotionLimits().max_speed)
"""m/s per unit of forward/left: the scripted team's command limit (3 m/s)."""
YAW_RATE_SCALE = float(MotionLimits().max_yaw_rate)
"""rad/s per unit of turn: the scripted team's command limit (5 rad/s)."""
KICK_SCALE = ROBOT.kick_speed_max
"""m/s of kick speed per unit of kick."""
OBS_BOUND = 2.0
"""Observations are clipped to +-this: robots are faster than SPEED_SCALE only when
pushed, the ball leaves the field only over the walls."""
REWARDS = ("goal", "shaped")

_F = FIELD_2015
_ROBOT_SCALE = np.array(
    [
        1 / (_F.half_length + _F.runoff),
        1 / (_F.half_width + _F.runoff),
        1.0,
        1.0,
        1 / SPEED_SCALE,
        1 / SPEED_SCALE,
        1 / YAW_RATE_SCALE,
    ]
)
_BALL_SCALE = np.array(
    [
        1 / (_F.half_length + _F.runoff),
        1 / (_F.half_width + _F.runoff),
        1 / _F.goal_height,
        1 / RULES.max_ball_speed,
        1 / RULES.max_ball_speed,
        1 / RULES.max_ball_speed,
    ]
)
OBS_SIZE = N_ROBOTS * len(_ROBOT_SCALE) + len(_BALL_SCALE)
ACTION_SIZE = ROBOTS_PER_TEAM * len(ACTION_FIELDS)
_ATTACK_RULES = ("double_touch", "attacker_defense_area")
"""Violations by the kicking team (they end play; a defender's are only recorded)."""


def observe(pose: np.ndarray, vel: np.ndarray, ball: np.ndarray, ball_vel: np.ndarray):
    """The normalised observation (see the module docstring) of one world state."""
    robots = np.empty((N_ROBOTS, len(_ROBOT_SCALE)))
    robots[:, 0:2] = pose[:, 0:2]
    robots[:, 2] = np.sin(pose[:, 2])
    robots[:, 3] = np.cos(pose[:, 2])
    robots[:, 4:7] = vel
    robots *= _ROBOT_SCALE
    out = np.empty(OBS_SIZE, dtype=np.float32)
    out[: robots.size] = robots.ravel()
    out[robots.size : robots.size + 3] = ball
    out[robots.size + 3 :] = ball_vel
    out[robots.size :] *= _BALL_SCALE
    np.clip(out, -OBS_BOUND, OBS_BOUND, out=out)
    return out


class SSLFreeKickEnv(gym.Env):
    """The attacking team under the agent's control; see the module docstring."""

    metadata = {"render_modes": RENDER_MODES, "render_fps": CONTROL_HZ}

    def __init__(
        self,
        defense: str = "combined",
        setup_plan: str | None = None,
        plans: object = None,
        ball: object = None,
        x_range: object = QUADRANT_X,
        y_range: object = QUADRANT_Y,
        reward: str = "goal",
        render_mode: str | None = None,
        record_dir: str | Path | None = None,
        width: int = FRAME_WIDTH,
        height: int = FRAME_HEIGHT,
        camera_name: str = BROADCAST_CAMERA,
    ) -> None:
        from fkmujoco.game.plans import get_plan

        self.defense = check_defense(defense)
        plan_set = resolve_plans(plans)
        self.setup_plan = plan_set[0] if setup_plan is None else get_plan(plan_set, setup_plan)
        self.spots = QuadrantSpots(x_range, y_range)
        if ball is None:
            self.ball = None
        else:
            problem = free_kick_spot_problem(ball, _F)
            if problem:
                raise UserError(problem)
            self.ball = np.array([float(ball[0]), float(ball[1])])  # type: ignore[index]
        if reward not in REWARDS:
            raise UserError(f"reward {reward!r} is not one of {', '.join(REWARDS)}")
        self.reward_kind = reward
        self.render_mode = check_render_mode(render_mode, self.metadata["render_modes"])
        self.record_dir = None if record_dir is None else Path(record_dir)
        self._frame_source = (
            FrameSource(width, height, camera_name) if render_mode == "rgb_array" else None
        )
        self.observation_space = spaces.Box(-OBS_BOUND, OBS_BOUND, (OBS_SIZE,), dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, (ACTION_SIZE,), dtype=np.float32)
        self._goal = goal_center(_F, 1)
        self._sim = None
        self._monitor = None
        self._episode = -1  # the number of the episode under way (its recording's name)
        self._recorded_steps: int | None = None  # steps in its recording, None: not written
        self.last_recording: Path | None = None

    # ------------------------------------------------------------------ API
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict]:
        from fkmujoco.game.attack import FreeKickAttack
        from fkmujoco.game.defenses import make_defense
        from fkmujoco.game.episode import DEFENSE_LATENCY_FRAMES, defenders_start
        from fkmujoco.game.rules import RuleMonitor
        from fkmujoco.physics.simulator import Simulator
        from fkmujoco.skills.motion import MotionController, MotionPlan
        from fkmujoco.state import Commands

        check_reset_options("fkmujoco/SSLFreeKick-v0", options)
        self._record_unfinished()  # an episode ended by a wrapper (TimeLimit) or abandoned
        super().reset(seed=seed)
        rng = self.np_random
        if self._sim is None:  # compiled once per env: the costly part of a reset
            self._sim = Simulator()
            controlled = np.arange(N_ROBOTS) >= ROBOTS_PER_TEAM  # the agent drives yellow
            self._motion = MotionController(field=_F, controlled=controlled)
        spot = self.ball.copy() if self.ball is not None else self.spots(rng)
        concrete = self.setup_plan.for_ball(spot, _F)
        yellow = FreeKickAttack(concrete, rng, _F).initial_pose()
        self._defense = make_defense(self.defense)
        ball3 = np.array([spot[0], spot[1], BALL.radius])
        blue = defenders_start(self._defense, yellow, ball3, rng)
        snap = self._sim.reset(np.r_[yellow, blue], (float(spot[0]), float(spot[1])))
        lo, hi = DEFENSE_LATENCY_FRAMES
        self.latency = int(rng.integers(lo, hi + 1))
        self._seen = deque([snap] * (self.latency + 1), maxlen=self.latency + 1)
        self._motion.reset()
        self._monitor = RuleMonitor(kicker=None, field=_F)
        self._cmd = Commands()
        self._mplan = MotionPlan()
        self._snap = snap
        self._attack_over = False
        self._spot = spot
        self._t0 = snap.t
        self._potential = self._ball_potential(snap.ball_pos)
        self._frames: list[tuple] = []
        self._roles: list[dict[int, str]] = []
        self._episode += 1
        self._recorded_steps = None
        if self.render_mode == "rrd":
            self._frames.append(self._frame(snap))
        info = {"ball": [float(spot[0]), float(spot[1])], "defense_latency_frames": self.latency}
        return self._observe(snap), info

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict]:
        from fkmujoco.game.episode import defense_frame
        from fkmujoco.game.rules import ATTACK_GIVE_UP_FRAMES
        from fkmujoco.skills.motion import write_commands

        monitor = self._monitor
        if monitor is None:
            raise UserError("call reset() before step()")
        if monitor.done:
            raise UserError("the episode is over; call reset()")
        a = np.asarray(action, dtype=float)
        if a.shape != (ACTION_SIZE,) or not np.isfinite(a).all():
            raise UserError(
                f"action must be {ACTION_SIZE} finite numbers in [-1, 1], got shape {a.shape}"
            )
        rows = np.clip(a, -1.0, 1.0).reshape(ROBOTS_PER_TEAM, len(ACTION_FIELDS))
        snap, cmd = self._snap, self._cmd
        self._seen.append(snap)
        # the defense (latency frames late) and its motion, as in run_episode
        decision, goalie = defense_frame(
            self._defense, self._seen[0], monitor.kicked, self._mplan, cmd, _F
        )
        vel = self._motion.command_plan_view(snap, self._mplan)
        write_commands(cmd, snap, vel)
        # the agent's radio packet for the yellow robots
        y = slice(0, ROBOTS_PER_TEAM)
        cmd.body_vel[y, 0:2] = rows[:, 0:2] * SPEED_SCALE
        cmd.body_vel[y, 2] = rows[:, 2] * YAW_RATE_SCALE
        cmd.kick_speed[y] = np.maximum(rows[:, 3], 0.0) * KICK_SCALE
        cmd.dribble[y] = rows[:, 4] > 0.0
        snap = self._sim.step(cmd)
        self._snap = snap
        monitor.update(snap, goalie=goalie, attack_active=not self._attack_over)
        if monitor.kicked and monitor.blue_hold_frames >= ATTACK_GIVE_UP_FRAMES:
            # the defense has won the ball: the free kick is over, as the scripted attack
            # gives up in run_episode (possession and a dead ball can now end play)
            self._attack_over = True
        terminated = monitor.done
        reward = float(terminated and monitor.outcome == "goal")
        if self.reward_kind == "shaped":
            potential = self._ball_potential(snap.ball_pos)
            reward += potential - self._potential
            self._potential = potential
        info: dict[str, Any] = {"t": float(snap.t - self._t0), "kicked": monitor.kicked}
        if self.render_mode == "rrd":
            self._frames.append(self._frame(snap))
            labels = decision.labels()
            labels.update({i: "agent" for i in range(ROBOTS_PER_TEAM)})
            self._roles.append(labels)
        if terminated:
            info.update(self._result())
            if self.render_mode == "rrd":
                info["recording"] = str(self._write_recording(info))
        return self._observe(snap), reward, terminated, False, info

    def render(self) -> np.ndarray | str | None:
        """``"rgb_array"``: the field now, from the broadcast camera. ``"rrd"``: the path of
        the latest recording, written first if the episode under way has steps that none
        holds yet (after a truncation, or to look at an episode in play)."""
        if self.render_mode == "rgb_array":
            if self._sim is None:
                raise UserError("call reset() before render()")
            return self._frame_source.frame(self._sim)
        if self.render_mode == "rrd":
            self._record_unfinished()
            return None if self.last_recording is None else str(self.last_recording)
        return None

    def close(self) -> None:
        """Write the episode under way (``"rrd"``) and free the OpenGL context (``"rgb_array"``)."""
        self._record_unfinished()
        if self._frame_source is not None:
            self._frame_source.close()

    # ------------------------------------------------------------------ parts
    def _observe(self, snap) -> np.ndarray:
        return observe(snap.robot_pose, snap.robot_vel, snap.ball_pos, snap.ball_vel)

    def _ball_potential(self, ball: np.ndarray) -> float:
        return -math.hypot(ball[0] - self._goal[0], ball[1] - self._goal[1]) / _F.length

    def _result(self) -> dict:
        """The referee's verdict in the study's JSON names, and the rule broken if any."""
        res = self._monitor.result()
        rule = None
        if res["outcome"] == "violation":
            rule = next(v["kind"] for v in res["violations"] if v["kind"] in _ATTACK_RULES)
        return {
            "outcome": res["outcome"],
            "reason": res["reason"],
            "rule": rule,
            "kick_time": res["kick_time"],
            "outcome_time": res["outcome_time"],
            "kicker": res["kicker"],
            "violations": res["violations"],
            "ball": [float(self._spot[0]), float(self._spot[1])],
            "defense": self.defense,
            "setup_plan": self.setup_plan.id,
            "defense_latency_frames": self.latency,
        }

    @staticmethod
    def _frame(snap) -> tuple:
        return (snap.t, snap.robot_pose, snap.robot_vel, snap.ball_pos, snap.ball_vel)

    def _record_unfinished(self) -> None:
        """Write the episode under way if it has steps its recording does not hold: the
        referee has not ended it (a terminated episode was written by its last step)."""
        if self.render_mode == "rrd" and self._monitor is not None and self._roles:
            if self._recorded_steps != len(self._roles):
                self._write_recording(self._result())

    def _write_recording(self, info: dict) -> Path:
        from fkmujoco.recording.episode import write_episode_recording
        from fkmujoco.state import EpisodeTrace

        roles = [self._roles[0] if self._roles else {}, *self._roles]
        trace = EpisodeTrace.from_frames(
            self._frames,
            roles=roles,
            events=self._monitor.events,
            info={
                **info,
                "plan": "agent",
                "reward": int(info["outcome"] == "goal"),
                "finished": self._monitor.done,  # False: truncated, or still in play
            },
        )
        if self.record_dir is None:
            self.record_dir = Path(tempfile.mkdtemp(prefix="fkmujoco-ssl-"))
        self.record_dir.mkdir(parents=True, exist_ok=True)
        path = self.record_dir / f"episode_{self._episode:04d}.rrd"
        write_episode_recording(trace, path)
        self._recorded_steps = len(self._roles)
        self.last_recording = path
        return path
