"""A plausible episode without a simulator, for tests, the benchmark and the
documentation screenshots until real episodes land.

The motion is kinematic (no physics): attackers move from near the ball to
their setup points, the kicker passes from (2.5, 1.5) to the receiver, who
shoots; the defense holds a goalie, an interceptor, blockers and markers.
Values are deterministic for a given seed so tests can compare exactly.
"""

from __future__ import annotations

import numpy as np

from fkmujoco.constants import BALL, CONTROL_DT, FIELD_2015, N_ROBOTS, ROBOT
from fkmujoco.state import EpisodeTrace, Event

KICKER = 0
RECEIVER = 2
BALL_SPOT = (2.5, 1.5)


def _ease(s: np.ndarray) -> np.ndarray:
    """Smoothstep, so robots start and stop without velocity jumps."""
    s = np.clip(s, 0.0, 1.0)
    return s * s * (3.0 - 2.0 * s)


def synthetic_trace(n_frames: int = 600, seed: int = 0) -> EpisodeTrace:
    """A 60 Hz episode of ``n_frames`` frames (600 = 10 s).

    Timeline (fractions of the episode): setup until 0.35, pass at 0.35,
    receive at 0.55, shot at 0.58, goal at 0.68; afterwards the ball rests in
    the goal. Shorter traces keep the same shape.
    """
    rng = np.random.default_rng(seed)
    t = np.arange(n_frames) * CONTROL_DT
    s = np.linspace(0.0, 1.0, n_frames)
    gx = FIELD_2015.half_length
    ball_spot = np.array(BALL_SPOT)

    setups = {1: (3.2, -0.6), 2: (3.3, 0.9), 3: (1.6, -1.2), 4: (2.2, 2.4)}
    targets = {1: (3.4, -0.9), 2: (3.5, 0.6), 3: (1.8, -1.6), 4: (2.6, 2.2)}
    starts = np.array(
        [
            (ball_spot[0] - 0.15, ball_spot[1]),
            (1.0, -0.5),
            (1.2, 0.6),
            (0.2, -1.5),
            (0.8, 2.0),
            (-2.5, 0.0),
            (gx - 0.15, 0.0),  # blue goalie
            (3.0, 1.2),
            (3.6, 0.6),
            (3.4, -0.2),
            (2.2, 0.4),
            (1.2, -0.8),
        ]
    )
    ends = starts.copy()
    for i, p in setups.items():
        ends[i] = p
    ends[7] = (2.9, 1.0)
    ends[8] = (3.45, 0.75)
    ends[9] = (3.3, -0.5)
    ends[10] = (2.0, -0.1)
    ends[11] = (1.5, -1.1)

    t_pass, t_recv, t_shot, t_goal = (int(f * (n_frames - 1)) for f in (0.35, 0.43, 0.46, 0.50))
    setup_s = _ease(s / 0.3)[:, None, None]
    xy = starts[None] + (ends - starts)[None] * setup_s
    xy = xy + 0.01 * np.sin(7 * s[:, None, None] + rng.uniform(0, 6, (1, N_ROBOTS, 2)))

    # the receiver moves from setup to target while the pass travels
    recv_s = _ease((np.arange(n_frames) - t_pass) / max(t_recv - t_pass, 1))[:, None]
    xy[:, RECEIVER] = (
        np.array(setups[RECEIVER])
        + (np.array(targets[RECEIVER]) - np.array(setups[RECEIVER])) * recv_s
    )
    # the goalie tracks the ball's y
    yaw = np.zeros((n_frames, N_ROBOTS))

    ball = np.zeros((n_frames, 3))
    ball[:, 2] = BALL.radius
    target = np.array(targets[RECEIVER])
    mouth = ROBOT.mouth_distance + BALL.radius
    aim = np.array([gx, -0.3])
    recv_ball = target + mouth * (ball_spot - target) / np.linalg.norm(ball_spot - target)
    for k in range(n_frames):
        if k <= t_pass:
            ball[k, :2] = ball_spot
        elif k <= t_recv:
            a = (k - t_pass) / (t_recv - t_pass)
            ball[k, :2] = ball_spot + (recv_ball - ball_spot) * (1 - (1 - a) ** 1.6)
        elif k <= t_shot:
            ball[k, :2] = recv_ball
        elif k <= t_goal:
            a = (k - t_shot) / (t_goal - t_shot)
            ball[k, :2] = recv_ball + (aim + np.array([0.1, 0.0]) - recv_ball) * a
        else:
            ball[k, :2] = aim + np.array([0.1, 0.0])
    xy[:, 6, 1] = np.clip(0.6 * ball[:, 1], -0.4, 0.4)

    # heading: attackers face the ball, defenders face the ball too
    d = ball[:, None, :2] - xy
    yaw = np.arctan2(d[..., 1], d[..., 0])
    pose = np.concatenate([xy, yaw[..., None]], axis=-1)
    vel = np.gradient(pose, CONTROL_DT, axis=0)
    vel[..., 2] = np.gradient(np.unwrap(yaw, axis=0), CONTROL_DT, axis=0)
    ball_vel = np.gradient(ball, CONTROL_DT, axis=0)

    defense = {6: "goalie", 10: "interceptor", 8: "blocker", 9: "blocker", 7: "marker#1"}
    defense[11] = "marker#2"
    roles: list[dict[int, str]] = []
    for k in range(n_frames):
        r = dict(defense)
        r[KICKER] = "kicker"
        r[RECEIVER] = "receiver"
        if k > t_recv:  # the receiver becomes the shooter and the markers swap
            r[RECEIVER] = "shooter"
            r[7], r[11] = "marker#2", "marker#1"
        roles.append(r)

    speed = float(np.linalg.norm(recv_ball - ball_spot)) / ((t_recv - t_pass) * CONTROL_DT) * 1.6
    events = [
        Event(
            float(t[int(0.3 * (n_frames - 1))]),
            "setup_reached",
            "all attackers at their setup points",
        ),
        Event(
            float(t[int(0.32 * (n_frames - 1))]),
            "pass_planned",
            f"pass to yellow {RECEIVER}",
            RECEIVER,
        ),
        Event(float(t[t_pass]), "kick", f"Y{KICKER} kicks at {speed:.1f} m/s", KICKER),
        Event(float(t[t_pass]), "pass", f"pass Y{KICKER} -> Y{RECEIVER}", KICKER),
        Event(float(t[t_recv]), "receive", f"Y{RECEIVER} receives", RECEIVER),
        Event(float(t[t_shot]), "shot", f"Y{RECEIVER} shoots at y={aim[1]:.2f}", RECEIVER),
        Event(float(t[t_goal]), "goal", "goal for yellow", RECEIVER),
    ]
    plan_points = {
        i: {"setup": tuple(map(float, setups[i])), "target": tuple(map(float, targets[i]))}
        for i in setups
    }
    info = {
        "plan": "synthetic-two-touch",
        "defense": "zone-marking",
        "ball": [float(ball_spot[0]), float(ball_spot[1])],
        "seed": seed,
        "reward": 1.0,
        "outcome": "goal",
        "kick_time": float(t[t_pass]),
        "end_time": float(t[-1]),
        "outcome_time": float(t[t_goal]),
        "receiver": RECEIVER,
        "plan_points": {str(i): {k: list(v) for k, v in p.items()} for i, p in plan_points.items()},
        "synthetic": True,
    }
    return EpisodeTrace.build(
        t, pose, vel, ball, ball_vel, roles=roles, events=events, info=info,
        plan_points=plan_points,
    )  # fmt: skip


SYNTHETIC_PLANS = ("direct-shot", "pass-far-post", "pass-back")


def synthetic_experiment(
    path, n_kicks: int = 40, n_runs: int = 2, seed: int = 0, policy: str = "gp-ucb"
) -> dict:
    """Write a plausible experiment recording and return what was logged.

    Each plan's true goal probability is a smooth bump over the
    forward-left quadrant; the "GP" maps shrink sigma around visited spots
    and move the mean toward the truth there. Returned arrays let tests
    compare what the reader finds with what was written.
    """
    from fkmujoco.recording.experiment import ExperimentRecorder

    rng = np.random.default_rng(seed)
    gx = np.arange(0.5, 4.01, 0.25)
    gy = np.arange(0.5, 2.51, 0.25)
    xx, yy = np.meshgrid(gx, gy)  # (ny, nx)
    centres = {"direct-shot": (3.5, 0.6), "pass-far-post": (2.5, 2.0), "pass-back": (1.0, 1.2)}
    truth = {
        p: 0.15 + 0.6 * np.exp(-((xx - cx) ** 2 + (yy - cy) ** 2) / 1.2)
        for p, (cx, cy) in centres.items()
    }
    plans = list(SYNTHETIC_PLANS)
    logged: dict = {"kicks": [], "maps": {}, "curve": None, "plans": plans, "gx": gx, "gy": gy}
    regrets = np.zeros((n_runs, n_kicks))
    with ExperimentRecorder(
        path, policy=policy, defense="zone-marking", plans=plans, grid_x=gx, grid_y=gy
    ) as rec:
        for run in range(n_runs):
            sigma = {p: np.full(xx.shape, 0.5) for p in plans}
            mean = {p: np.full(xx.shape, 0.3) for p in plans}
            for k in range(n_kicks):
                i, j = rng.integers(0, len(gy)), rng.integers(0, len(gx))
                ucb = {p: mean[p][i, j] + 2.0 * sigma[p][i, j] for p in plans}
                plan = max(ucb, key=ucb.get)
                best = max(truth[p][i, j] for p in plans)
                regret = float(best - truth[plan][i, j])
                reward = float(rng.random() < truth[plan][i, j])
                near = np.exp(-((xx - gx[j]) ** 2 + (yy - gy[i]) ** 2) / 0.5)
                sigma[plan] = sigma[plan] * (1 - 0.5 * near)
                mean[plan] = mean[plan] + 0.5 * near * (truth[plan] - mean[plan])
                rec.log_kick(k, run, (gx[j], gy[i]), plan, reward, regret)
                regrets[run, k] = regret
                logged["kicks"].append((k, run, float(gx[j]), float(gy[i]), plan, reward, regret))
                if run == 0:
                    rec.log_gp_maps(k, mean, sigma)
                    logged["maps"][k] = ({p: m.copy() for p, m in mean.items()}, dict(sigma))
        cum = np.cumsum(regrets, axis=1)
        curve_mean = cum.mean(axis=0)
        curve_ci = (
            1.96 * cum.std(axis=0, ddof=1) / np.sqrt(n_runs) if n_runs > 1 else 0 * curve_mean
        )
        rec.log_regret_curve(policy, curve_mean, curve_ci)
        logged["curve"] = (curve_mean, curve_ci)
    return logged
