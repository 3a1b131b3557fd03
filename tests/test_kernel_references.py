"""Every compiled kernel is held to a readable reference (issue 15).

``HELD_BY`` names, for each kernel of the package, the test that holds it (or the
kernel that calls it, whose test then covers it); a new kernel without one fails
:func:`test_every_kernel_has_a_reference`. The small kernels that had no reference of
their own get one here, in plain Python or numpy: the open-goal intervals, the
defense-area distance and the defenders' legal targets, the attack's and the
referee's per-frame checks, the simulator's frame start.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from test_jit_kernels import KERNELS

from fkmujoco import geometry
from fkmujoco.constants import FIELD_2015, FIELD_DIV_B, FieldGeometry
from fkmujoco.game import attack, rules
from fkmujoco.physics import simulator
from fkmujoco.skills import defend

TESTS = Path(__file__).parent
TOL = 1e-12

REFERENCE_TESTS: dict[tuple[str, str], tuple[str, ...]] = {
    ("test_kernel_references.py", "test_attack_kernels"): (
        "game.attack._clear_of_area",
        "game.attack._face_ball",
        "game.attack._yellow_rows",
        "game.attack._all_within",
    ),
    ("test_game_defense_reference.py", "test_frame_kernel_matches_its_reference"): (
        "game.defenses.roles._frame",
    ),
    ("test_game_defense_kernels.py", "test_separation_matches_its_reference"): (
        "game.defenses.separation.separate_rows",
        "skills.defend._separate",
    ),
    ("test_game_defense_reference.py", "test_decide_kernel_matches_decide_reference"): (
        "game.defenses.roles._decide",
    ),
    ("test_skills_defend_kernel.py", "test_py_hypot_is_pythons_hypot"): ("geometry.py_hypot",),
    ("test_skills_defend_kernel.py", "test_targets_match_the_python_bit_for_bit"): (
        "skills.defend_kernel.face_xy",
        "skills.defend_kernel.shot_crossing",
        "skills.defend_kernel.goalie_target",
        "skills.defend_kernel.interceptor_wait",
        "skills.defend_kernel.interceptor_target",
        "skills.intercept.intercept_rolling",
        "skills.intercept._reach_time_py",
    ),
    ("test_game_defense_reference.py", "test_rank_kernel_matches_its_reference"): (
        "game.defenses.threats.threat_order",
    ),
    ("test_game_defense_kernels.py", "test_threat_times_match_threat_time"): (
        "game.defenses.threats.threat_times",
    ),
    ("test_game_episode.py", "test_frame_start_writes_the_defense_rows_into_a_cleared_plan"): (
        "game.episode._start_frame",
    ),
    ("test_game_episode.py", "test_defense_rows_are_the_separation_then_the_frame_start"): (
        "game.episode._defense_rows",
    ),
    ("test_game_receiver_kernel.py", "test_lane_kernel_matches_reference_bit_for_bit"): (
        "game.receiver_kernel.lane_margins",
    ),
    ("test_game_receiver_kernel.py", "test_receiver_reach_times_match_the_grid_bit_for_bit"): (
        "game.receiver_kernel.reach_times",
    ),
    ("test_game_receiver_kernel.py", "test_segment_argmax_is_numpys_argmax_per_segment"): (
        "game.receiver_kernel.segment_argmax",
    ),
    ("test_kernel_references.py", "test_referee_kernels"): (
        "game.rules._near_and_slow",
        "game.rules._too_close",
    ),
    ("test_kernel_references.py", "test_find_kicker_kernel"): (
        "game.defenses.stability.find_kicker_k",
    ),
    ("test_kernel_references.py", "test_defense_area_distance"): (
        "geometry.defense_area_distance",
    ),
    ("test_kernel_references.py", "test_open_goal_kernels"): (
        "geometry.free_intervals",
        "geometry.widest_angle",
        "geometry._widest_angles",
    ),
    ("test_physics_simulator.py", "test_compiled_firmware_matches_its_numpy_statement"): (
        "physics.firmware._frame",
        "physics.firmware.frame_packed",
    ),
    ("test_kernel_references.py", "test_frame_start"): ("physics.simulator._frame_start",),
    ("test_physics_simulator.py", "test_compiled_substeps_match_python_stepping"): (
        "physics.simulator._substeps",
        "physics.simulator._frame",
    ),
    ("test_skills_shot_interval.py", "test_random_scenes_agree_bit_for_bit"): (
        "skills.ball_handling._shot_interval",
    ),
    ("test_game_defense_kernels.py", "test_time_to_matches_the_ball_model"): (
        "skills.ball_model.time_to_distance_at",
    ),
    ("test_skills_ball_model_kernel.py", "test_fresh_passes_match_the_numpy_twins"): (
        "skills.ball_model._fresh_passes",
    ),
    ("test_kernel_references.py", "test_legal_targets"): (
        "skills.defend.legalize_k",
        "skills.defend.marker_target_k",
        "skills.defend._marker_targets",
        "skills.defend._standoff",
    ),
    ("test_skills_intercept_kernel.py", "test_rolling_intercept_matches_the_path_arrays"): (
        "skills.intercept._first_reached",
        "skills.intercept._rolling_path",
        "skills.intercept._rolling_intercept",
    ),
    ("test_kernel_references.py", "test_rotate_rows"): ("skills.motion._rotate_rows",),
    ("test_skills_motion_kernel.py", "test_kernel_matches_reference"): (
        "skills.motion_kernel.motion_command",
    ),
    ("test_skills_motion_kernel.py", "test_drive_is_command_plan_view_then_write_commands"): (
        "skills.motion._drive",
    ),
}
"""(test file, test) -> the kernels it holds to a reference."""
CALLED_BY = {
    "game.defenses.goalie.pick_goalie": "game.defenses.roles._frame",
    "game.defenses.roles._open_angles_of": "game.defenses.roles._frame",
    "game.defenses.roles._mark": "game.defenses.roles._frame",
    "game.defenses.roles._k_permutations": "game.defenses.roles._frame",
    "game.defenses.stability.sticky_choice": "game.defenses.roles._frame",
    "game.receiver_kernel._beyond": "game.receiver_kernel.lane_margins",
    "game.receiver_kernel._grid_time": "game.receiver_kernel.reach_times",
    "geometry._interval_ends": "geometry.free_intervals",
    "skills.defend._push_out": "skills.defend.legalize_k",
    "skills.defend._crowded_k": "skills.defend._separate",
    "skills.intercept._reach_time": "skills.intercept._rolling_intercept",
    "skills.motion_kernel._area_sdf": "skills.motion_kernel.motion_command",
    "skills.motion_kernel._keep_out": "skills.motion_kernel.motion_command",
    "skills.motion_kernel._fmin": "skills.motion_kernel.motion_command",
    "skills.motion_kernel._sign": "skills.motion_kernel.motion_command",
    "skills.motion_kernel._closing_cap": "skills.motion_kernel.motion_command",
    "skills.motion_kernel._avoid": "skills.motion_kernel.motion_command",
    "skills.motion_kernel._avoid_body": "skills.motion_kernel.motion_command",
    "skills.motion_kernel._ball_first": "skills.motion_kernel.motion_command",
}
"""Helper kernel -> a kernel that calls it, whose reference test covers it too."""
HELD_BY = {k: f"{f}::{t}" for (f, t), ks in REFERENCE_TESTS.items() for k in ks}


def test_every_kernel_has_a_reference():
    names = {f"{m.__name__.removeprefix('fkmujoco.')}.{n}" for m, n, _ in KERNELS}
    assert names == set(HELD_BY) | set(CALLED_BY), "name the new kernel's reference test"
    assert not set(HELD_BY) & set(CALLED_BY)
    assert all(caller in HELD_BY for caller in CALLED_BY.values())
    for path, test in REFERENCE_TESTS:
        assert f"def {test}(" in (TESTS / path).read_text(), (path, test)


# ------------------------------------------------------------------ geometry
def _hypot(x: float, y: float) -> float:
    return float(np.hypot(x, y))  # libm's, as compiled code's


def area_distance_reference(x: float, y: float, field: FieldGeometry, side: int) -> float:
    """Signed distance to the defense area at ``side``, for points in front of the goal
    line: the 2015 area is the set within ``defense_radius`` of the segment between
    (goal line, +-stretch/2); Division B's a rectangle (the usual box distance)."""
    depth = side * (side * field.half_length - x)
    if field.defense_area == "quarter_circles":
        dy = max(abs(y) - field.defense_stretch / 2, 0.0)
        return _hypot(depth, dy) - field.defense_radius
    qx = max(-depth, depth - field.defense_depth)
    qy = abs(y) - field.defense_width / 2
    outside = _hypot(max(qx, 0.0), max(qy, 0.0))
    return outside if outside > 0 else max(qx, qy)


@pytest.mark.parametrize("field", [FIELD_2015, FIELD_DIV_B], ids=["2015", "div_b"])
def test_defense_area_distance(field):
    rng = np.random.default_rng(11)
    for _ in range(1000):
        side = int(rng.choice([-1, 1]))
        x = side * rng.uniform(0.0, field.half_length)
        y = rng.uniform(-field.half_width, field.half_width)
        got = geometry.distance_to_defense_area((x, y), field, side)
        assert got == area_distance_reference(x, y, field, side)


def open_intervals_reference(o, obstacles, r, gx, half, side=1) -> list[tuple[float, float]]:
    """The goal line's open intervals seen from ``o``: the shadows of the discs
    (obstacle centre, ``r``) on the line x = gx, sorted, merged, and their complement in
    [-half, half]."""
    ox, oy = o
    if side * (gx - ox) <= 1e-6:
        return []
    shadows = []
    for cx, cy in obstacles:
        if _hypot(cx - ox, cy - oy) <= r:
            return []
        if side * (cx - ox) <= 0 or side * (gx - cx) < -r:
            continue
        ends = []
        centre = math.atan2(cy - oy, cx - ox)
        half_ang = math.asin(min(1.0, r / _hypot(cx - ox, cy - oy)))
        for a in (centre - half_ang, centre + half_ang):
            t = (gx - ox) / math.cos(a) if abs(math.cos(a)) > 1e-12 else -1.0
            ends.append(oy + t * math.sin(a) if t > 0 else math.copysign(1e9, math.sin(a)))
        shadows.append((min(ends), max(ends)))
    free, cur = [], -half
    for lo, hi in sorted(shadows):
        if lo > cur and hi > cur:
            free.append((cur, min(lo, half)))
        cur = max(cur, hi)
        if cur >= half:
            break
    if cur < half:
        free.append((cur, half))
    return free


def test_open_goal_kernels():
    rng = np.random.default_rng(12)
    f = FIELD_2015
    gx, r, half = f.half_length, 0.09 + 0.0215, f.goal_width / 2 - 0.0215
    some = 0
    for _ in range(800):
        o = (rng.uniform(-1.0, 4.3), rng.uniform(-2.5, 2.5))
        obs = np.c_[rng.uniform(0.0, 4.6, 7), rng.uniform(-1.5, 1.5, 7)][: rng.integers(0, 8)]
        want = open_intervals_reference(o, obs.tolist(), r, gx, half)
        free, m = geometry.free_intervals(o[0], o[1], obs, r, gx, half, 1)
        assert [tuple(v) for v in free[:m].tolist()] == want
        angles = [
            abs(math.atan2(hi - o[1], gx - o[0]) - math.atan2(lo - o[1], gx - o[0]))
            for lo, hi in want
            if hi - lo > 1e-6
        ]
        widest = max((min(d, 2 * math.pi - d) for d in angles), default=0.0)
        assert geometry.widest_angle(o[0], o[1], obs, r, gx, half, 1) == widest
        some += widest > 0 and len(want) > 1
    assert some > 40
    px, py = rng.uniform(0, 4, 50), rng.uniform(-2, 2, 50)
    obs = np.c_[rng.uniform(2, 4.4, 4), rng.uniform(-1, 1, 4)]
    many = geometry._widest_angles(px, py, obs, r, gx, half, 1)
    assert many.tolist() == [
        geometry.widest_angle(a, b, obs, r, gx, half, 1) for a, b in zip(px, py, strict=True)
    ]


def test_libm_hypot_is_numpys_hypot():
    rng = np.random.default_rng(13)
    n = 100_000
    for xy in (
        rng.normal(0.0, 3.0, (n, 2)),
        np.c_[np.exp(rng.uniform(-745, 700, n)), np.exp(rng.uniform(-745, 700, n))],
        np.c_[rng.normal(0, 1e-310, n), rng.normal(0, 1e-300, n)],
    ):
        got = np.array([geometry.libm_hypot(a, b) for a, b in xy.tolist()])
        assert np.array_equal(got, np.hypot(xy[:, 0], xy[:, 1]))
    for a, b in ((math.inf, math.nan), (math.nan, 1.0), (0.0, -0.0)):
        got, want = geometry.libm_hypot(a, b), float(np.hypot(a, b))
        assert got == want or (math.isnan(got) and math.isnan(want))


# ------------------------------------------------------------------ defenders' targets
def legalize_reference(x, y, bx, by, kicked, goalie, field, rules_, side=1):
    """:func:`defend.legalize` as its docstring says: out of the own defense area by
    DEFENSE_AREA_MARGIN (a gradient step on the distance, up to four), away from the ball
    before the kick, inside the field; alternated up to four times."""
    r_min = defend.min_ball_centre_distance(rules_)
    hx, hy = field.half_length - defend.FIELD_MARGIN, field.half_width - defend.FIELD_MARGIN

    def dist(px, py):
        return geometry.distance_to_defense_area((px, py), field, side)

    for _ in range(4):
        x0, y0 = x, y
        if not goalie:
            for _ in range(4):
                d = dist(x, y)
                if d >= defend.DEFENSE_AREA_MARGIN - 1e-9:
                    break
                h = 1e-4
                gx, gy = dist(x + h, y) - dist(x - h, y), dist(x, y + h) - dist(x, y - h)
                n = _hypot(gx, gy)
                gx, gy = (gx / n, gy / n) if n > 1e-12 else (-side, 0.0)
                x, y = (
                    x + gx * (defend.DEFENSE_AREA_MARGIN - d),
                    y + gy * (defend.DEFENSE_AREA_MARGIN - d),
                )
        if not kicked:
            dx, dy = x - bx, y - by
            n = _hypot(dx, dy)
            if n < r_min:
                ux, uy = (dx / n, dy / n) if n > 1e-9 else (side * field.half_length - bx, -by)
                m = max(_hypot(ux, uy), 1e-9)
                x, y = bx + ux / m * r_min, by + uy / m * r_min
        x, y = min(max(x, -hx), hx), min(max(y, -hy), hy)
        if (x, y) == (x0, y0):
            break
    return x, y


def test_legal_targets():
    rng = np.random.default_rng(14)
    f = FIELD_2015
    pushed = 0
    for _ in range(600):
        x, y = rng.uniform(2.0, 4.6), rng.uniform(-1.8, 1.8)
        bx, by = rng.uniform(2.0, 3.5), rng.uniform(-1.5, 1.5)
        kicked, goalie = bool(rng.random() < 0.5), bool(rng.random() < 0.2)
        got = defend.legalize_xy(x, y, bx, by, kicked, goalie, f)
        want = legalize_reference(x, y, bx, by, kicked, goalie, f, defend.RULES)
        assert abs(got[0] - want[0]) <= TOL and abs(got[1] - want[1]) <= TOL
        pushed += got != (x, y)
        # the marker: MARK_DISTANCE (or less) from the opponent toward the goal centre
        ox, oy = rng.uniform(0.5, 4.0), rng.uniform(-2.5, 2.5)
        ux, uy = f.half_length - ox, -oy
        n = _hypot(ux, uy)
        r = min(defend.MARK_DISTANCE, n)
        mx, my = legalize_reference(
            ox + ux / n * r, oy + uy / n * r, bx, by, kicked, False, f, defend.RULES
        )
        tx, ty, tyaw = defend.marker_target_xy(ox, oy, bx, by, kicked)
        assert abs(tx - mx) <= TOL and abs(ty - my) <= TOL
        assert tyaw == math.atan2(by - ty, bx - tx)
        many = defend.marker_targets_xy(np.array([[ox, oy]]), bx, by, kicked)
        assert many[0].tolist() == [tx, ty, tyaw]
        # the shot-blocking variant: 55 % of the way out from the goal, at most 3 m from it
        frac, cap = defend.SHOT_BLOCK_MARKER
        r = max(n - min(frac * n, cap), 0.0)
        mx, my = legalize_reference(
            ox + ux / n * r, oy + uy / n * r, bx, by, kicked, False, f, defend.RULES
        )
        vx, vy, _ = defend.marker_target_xy(
            ox, oy, bx, by, kicked, goal_standoff=defend.SHOT_BLOCK_MARKER
        )
        assert abs(vx - mx) <= TOL and abs(vy - my) <= TOL
        many = defend.marker_targets_xy(
            np.array([[ox, oy]]), bx, by, kicked, goal_standoff=defend.SHOT_BLOCK_MARKER
        )
        assert many[0, :2].tolist() == [vx, vy]
    assert pushed > 150


# ------------------------------------------------------------------ attack and referee
def test_attack_kernels():
    rng = np.random.default_rng(15)
    params = geometry.defense_area_params(FIELD_2015)
    for _ in range(300):
        pose = np.c_[rng.uniform(2.5, 4.0, 12), rng.uniform(-1.5, 1.5, 12), rng.uniform(-3, 3, 12)]
        vel = rng.normal(0.0, 1.0, (12, 3))
        need = 0.3
        ahead = pose[:6, :2] + vel[:6, :2] * 0.1
        clear = all(
            min(
                area_distance_reference(*p, FIELD_2015, 1),
                area_distance_reference(*q, FIELD_2015, 1),
            )
            >= need
            for p, q in zip(pose[:6, :2].tolist(), ahead.tolist(), strict=True)
        )
        assert attack._clear_of_area(pose, vel, 6, need, 0.1, *params) == clear
        points = rng.uniform(-2, 2, (4, 2))
        target = np.zeros((12, 3))
        skip = int(rng.integers(1, 6))
        attack._face_ball(target, points, 1, skip, 0.5, -0.3)
        want = np.zeros((12, 3))
        rows = [1 + k for k in range(4) if 1 + k != skip]
        want[rows, :2] = points[[r - 1 for r in rows]]
        want[rows, 2] = [math.atan2(-0.3 - want[r, 1], 0.5 - want[r, 0]) for r in rows]  # libm's
        assert np.array_equal(target, want)
        # the attack's frame rows: keep-out, ball avoidance and the goalie home for all six,
        # the receivers as _face_ball places them (or no receiver, with no points)
        for pts in (points, np.empty((0, 2))):
            plan_t, keep, avoid = (
                np.full((12, 3), np.nan),
                np.zeros(12, np.int64),
                np.zeros(12, bool),
            )
            home = rng.normal(size=3)
            attack._yellow_rows(plan_t, keep, avoid, pts, skip, 0.5, -0.3, home, 2)
            want = np.full((12, 3), np.nan)
            if len(pts):
                attack._face_ball(want, pts, 1, skip, 0.5, -0.3)
            want[5] = home
            assert np.array_equal(plan_t, want, equal_nan=True)
            assert keep.tolist() == [2] * 6 + [0] * 6 and avoid.tolist() == [True] * 6 + [False] * 6
        radius = rng.uniform(0.5, 3.0)
        within = bool(np.all(np.hypot(*(pose[1:5, :2] - points).T) < radius))
        assert attack._all_within(pose, 1, points, radius) == within


def test_referee_kernels():
    rng = np.random.default_rng(16)
    for _ in range(500):
        pose = np.c_[rng.uniform(-1, 1, (12, 2)), np.zeros(12)]
        vel = rng.normal(0.0, 0.3, (12, 3))
        b, bv = rng.uniform(-1, 1, 2), rng.normal(0.0, 0.3, 2)
        near = np.hypot(*(pose[:, :2] - b).T) <= 0.4
        slow = np.hypot(*(bv - vel[:, :2]).T) < 0.3
        want = sum(1 << (i - 6) for i in range(6, 12) if near[i] and slow[i])
        assert rules._near_and_slow(pose, vel, *b, *bv, 6, 12, 0.4, 0.3) == want
        close = bool(np.any(np.hypot(*(pose[6:, :2] - b).T) - 0.09 < 0.5))
        assert rules._too_close(pose, *b, 6, 12, 0.09, 0.5) == close


# ------------------------------------------------------------------ physics and motion
def test_frame_start():
    rng = np.random.default_rng(17)
    pose_q = np.arange(36).reshape(12, 3)
    pose_v = pose_q.copy()
    for _ in range(500):
        qpos, qvel = rng.uniform(-3, 3, 50), rng.normal(0, 2, 50)
        body_vel, kick = rng.normal(0, 1, (12, 3)), np.where(rng.random(12) < 0.1, 3.0, 0.0)
        if rng.random() < 0.1:
            body_vel[rng.integers(12), rng.integers(3)] = np.nan
        bound = np.array([0.2, 1 / 60, 1.5, 20.0, 0.01])
        bad = [i for i in range(12) if not np.isfinite([*body_vel[i], kick[i]]).all()]
        v_robot = np.hypot(qvel[pose_v[:, 0]], qvel[pose_v[:, 1]]).max()
        v_ball = math.sqrt(qvel[40] ** 2 + qvel[41] ** 2 + qvel[42] ** 2)
        dt = 1 / 60
        reach = 0.2 + dt * (v_ball + 1.5 * v_robot + 20.0 * dt) + 0.01
        near = bool(
            (np.hypot(qpos[40] - qpos[pose_q[:, 0]], qpos[41] - qpos[pose_q[:, 1]]) <= reach).any()
        )
        got = simulator._frame_start(body_vel, kick, qpos, qvel, pose_q, pose_v, 40, 40, bound)
        assert got == (bad[0] if bad else -1, bool(kick.any()), near)


def test_rotate_rows():
    from fkmujoco.constants import CONTROL_DT
    from fkmujoco.skills.motion import _rotate_rows

    rng = np.random.default_rng(18)
    pose, vel = rng.uniform(-4, 4, (12, 3)), rng.normal(0, 2, (12, 3))
    out = np.empty((12, 3))
    _rotate_rows(pose, vel, out, CONTROL_DT / 2)
    yaw = pose[:, 2] + vel[:, 2] * (CONTROL_DT / 2)
    c, s = np.cos(yaw), np.sin(yaw)
    want = np.c_[c * vel[:, 0] + s * vel[:, 1], -s * vel[:, 0] + c * vel[:, 1], vel[:, 2]]
    assert np.array_equal(out, want)


def test_find_kicker_kernel():
    from fkmujoco.game.defenses import stability

    rng = np.random.default_rng(19)
    latched = 0
    for _ in range(3000):
        pose = np.c_[rng.uniform(-1.0, 1.0, (12, 2)), np.zeros(12)]
        bx, by = rng.uniform(-0.3, 0.3, 2).tolist()
        if rng.random() < 0.3:  # two robots the same distance from the ball
            pose[3, :2] = 2 * np.array([bx, by]) - pose[1, :2]
        current = int(rng.integers(-1, 6))
        want = stability.find_kicker(pose.tolist(), bx, by, None if current < 0 else current)
        got = stability.find_kicker_k(
            pose, bx, by, current, stability.KICKER_RADIUS, stability.ROLE_HYSTERESIS
        )
        assert got == (-1 if want is None else want)
        latched += want is not None and want == current
    assert latched > 100
