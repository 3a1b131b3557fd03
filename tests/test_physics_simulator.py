"""Simulator contract: seeded, validated input, raises on instability, no teleporting."""

import math

import mujoco
import numpy as np
import pytest

from fkmujoco.constants import N_ROBOTS, PHYSICS_SUBSTEPS
from fkmujoco.errors import SimulationError, UserError
from fkmujoco.physics.simulator import Simulator
from fkmujoco.physics.studies import hold_distance, parked_pose
from fkmujoco.state import Commands


@pytest.fixture(scope="module")
def sim():
    return Simulator()


def _drive(sim, frames=60):
    pose = parked_pose()
    pose[0] = (0.0, 0.0, 0.3)
    sim.reset(pose, (1.0, 0.5), ball_vel=(-1.0, 0.2))
    cmd = Commands()
    cmd.body_vel[:, 0] = 1.0
    cmd.body_vel[:, 2] = 0.5
    out = []
    for _ in range(frames):
        s = sim.step(cmd)
        out.append(np.r_[s.robot_pose.ravel(), s.ball_pos])
    return np.array(out)


def test_same_commands_give_the_same_trajectory(sim):
    a = _drive(sim)
    b = _drive(Simulator())
    assert np.array_equal(a, b)


def test_snapshot_shapes_and_time(sim):
    sim.reset(parked_pose(), (0.0, 0.0))
    s = sim.step(Commands())
    assert s.robot_pose.shape == (12, 3) and s.robot_vel.shape == (12, 3)
    assert s.ball_pos.shape == (3,) and s.ball_contact.shape == (12,)
    assert s.t == pytest.approx(1 / 60, rel=1e-3)


def test_robots_stay_upright_and_on_the_floor(sim):
    pose = parked_pose()
    pose[0] = (0.0, 0.0, 0.0)
    sim.reset(pose, (2.0, 2.0))
    cmd = Commands()
    cmd.body_vel[0] = (3.0, 1.0, 4.0)
    for _ in range(60):
        s = sim.step(cmd)
    base = sim.model.body("yellow0/base").id
    assert sim.data.xpos[base][2] == pytest.approx(0.0)
    assert np.allclose(sim.data.xmat[base].reshape(3, 3)[2], (0, 0, 1))
    assert np.hypot(*s.robot_vel[0, :2]) > 1.0


def test_ball_contact_reports_the_toucher(sim):
    pose = parked_pose()
    pose[3] = (1.0, 0.0, math.pi)
    sim.reset(pose, (0.5, 0.0), ball_vel=(2.0, 0.0))
    touched = np.zeros(12, dtype=bool)
    for _ in range(30):
        touched |= sim.step(Commands()).ball_contact
    assert touched[3] and touched.sum() == 1


@pytest.mark.parametrize(
    "pose_row, ball, word",
    [((9.0, 0.0, 0.0), (0.0, 0.0), "robot 0"), ((0.0, 0.0, 0.0), (0.0, 7.0), "ball")],
)
def test_off_field_placement_is_refused(sim, pose_row, ball, word):
    pose = parked_pose()
    pose[0] = pose_row
    with pytest.raises(UserError, match=word):
        sim.reset(pose, ball)


def test_non_finite_command_is_refused(sim):
    sim.reset(parked_pose(), (0.0, 0.0))
    cmd = Commands()
    cmd.body_vel[4, 1] = float("nan")
    with pytest.raises(UserError, match="robot 4"):
        sim.step(cmd)


def test_kick_above_cap_is_refused(sim):
    sim.reset(parked_pose(), (0.0, 0.0))
    cmd = Commands()
    cmd.kick_speed[2] = 9.0
    with pytest.raises(UserError, match="9 m/s"):
        sim.step(cmd)


def test_instability_raises_instead_of_returning_garbage(sim):
    sim.reset(parked_pose(), (0.0, 0.0), ball_vel=(1e30, 0.0))
    with pytest.raises(SimulationError):
        for _ in range(10):
            sim.step(Commands())


def test_kicker_only_moves_the_ball_by_contact(sim):
    # a kick command with the ball held: the ball's speed appears over the
    # physics steps of the frame (plate contact), it is never written
    pose = parked_pose()
    pose[0] = (0.0, 0.0, 0.0)
    sim.reset(pose, (hold_distance(sim), 0.0))
    cmd = Commands()
    cmd.kick_speed[0] = 4.0
    s = sim.step(cmd)
    assert sim.kicks and sim.kicks[0][1] == 0
    assert s.ball_contact[0]
    assert s.ball_vel[0] == pytest.approx(4.0, rel=0.05)


def test_compiled_firmware_matches_its_numpy_statement():
    from fkmujoco.constants import ROBOT
    from fkmujoco.physics.firmware import WheelFirmware

    rng = np.random.default_rng(0)
    ref, fast = WheelFirmware(ROBOT, 12), WheelFirmware(ROBOT, 12)
    ids = np.arange(72).reshape(12, 6)[:, :4].copy()
    for _ in range(100):
        body_vel = rng.normal(0, 2, (12, 3))
        wheel_speed = rng.normal(0, 3, (12, 4))
        act_vel, ctrl = np.zeros(72), np.zeros(72)
        act_vel[ids] = wheel_speed
        expected = ref.setpoints(body_vel, wheel_speed)
        fast.apply(body_vel, act_vel, ctrl, ids)
        assert np.allclose(ctrl[ids], expected, rtol=1e-12, atol=1e-12)
        assert np.allclose(fast._integral, ref._integral, atol=1e-14)


def test_frames_out_of_touch_reach_step_identically():
    # frames where no robot can reach the ball run the substeps in one call, with
    # MuJoCo's sensors skipped; with the bound disabled (every frame checked substep
    # by substep, sensors on) the trajectory and the touches are the same
    from fkmujoco.physics.bench import WaypointDriver, _start

    def run(check_every_substep):
        s = Simulator()
        if check_every_substep:
            s._bound[0] = 1e3
        _start(s)
        driver, cmd, snap = WaypointDriver(np.random.default_rng(0)), Commands(), s.snapshot()
        out = []
        for _ in range(300):
            driver(snap, cmd)
            snap = s.step(cmd)
            out.append(np.r_[snap.robot_pose.ravel(), snap.ball_pos, snap.ball_contact])
        return np.array(out)

    flags = Simulator().model.opt.disableflags
    fast, full = run(False), run(True)
    assert fast[:, -12:].any()  # the ball is touched in this run
    assert np.array_equal(fast, full)
    assert Simulator().model.opt.disableflags == flags  # the shared model is left as it was


@pytest.mark.parametrize(("heading", "ball_y"), [(0.0, 0.0), (2.5, 0.1)])
def test_touch_bound_keeps_glancing_and_head_on_touches(heading, ball_y):
    # a robot at 3.5 m/s into a ball rolling towards it, head-on and glancing
    def run(check_every_substep):
        s = Simulator()
        if check_every_substep:
            s._bound[0] = 1e3
        pose = parked_pose()
        pose[0] = (-1.0, 0.0, heading)
        s.reset(pose, (0.0, ball_y), ball_vel=(-1.0, 0.0))
        cmd = Commands()
        cmd.body_vel[0] = (3.5 * math.cos(heading), -3.5 * math.sin(heading), 0.0)
        out = []
        for _ in range(60):
            snap = s.step(cmd)
            out.append(np.r_[snap.ball_pos, snap.ball_contact, snap.robot_pose.ravel()])
        return np.array(out)

    fast, full = run(False), run(True)
    assert fast[:, 3:15].any()
    assert np.array_equal(fast, full)


def test_compiled_substeps_match_python_stepping(monkeypatch):
    """The substep loop that reads the touch sensors runs in one compiled call (mj_step
    called through its address); stepped from Python instead, a free kick (dribbling, a
    pass, a shot) gives the same states, touches and kicks, bit for bit."""
    import fkmujoco.physics.simulator as simulator
    from fkmujoco.game.episode import run_episode

    def run():
        sim = Simulator()
        res = run_episode("fk3", "combined", (2.5, 1.5), seed=3, record=True, sim=sim)
        t = res.trace
        return np.c_[t.robot_pose.reshape(len(t.t), -1), t.ball_pos, t.ball_vel], sim.kicks

    assert simulator._MJ_STEP != 0  # the compiled path is the one in use
    compiled, kicks = run()
    monkeypatch.setattr(simulator, "_MJ_STEP", 0)
    python, kicks_py = run()
    assert len(kicks) >= 1
    assert np.array_equal(compiled, python) and kicks == kicks_py


def test_snapshots_are_copies_of_the_state(sim):
    """Each snapshot owns its arrays (a recording keeps every frame's), read through
    strided views of qpos / qvel; they equal the address-table reads."""
    from fkmujoco.physics.bench import _start

    _start(sim)
    cmd = Commands()
    cmd.body_vel[:, 0] = 1.0
    a = sim.step(cmd)
    b = sim.step(cmd)
    ix, d = sim.idx, sim.data
    assert np.array_equal(b.robot_pose, d.qpos[ix.pose_qpos])
    assert np.array_equal(b.robot_vel, d.qvel[ix.pose_qvel])
    for arr in (a.robot_pose, a.robot_vel, a.ball_pos, a.ball_vel):
        assert not np.shares_memory(arr, d.qpos) and not np.shares_memory(arr, d.qvel)
    assert not np.array_equal(a.robot_pose, b.robot_pose)  # the first one did not move on
    assert a.kicker_ready.all()


def test_dribble_commands_reach_their_own_actuators(sim):
    """The dribblers' controls are written through a strided view of ctrl: each robot's
    command lands on its own dribbler, and on nothing else."""
    from fkmujoco.physics.bench import _start

    _start(sim)
    cmd = Commands()
    cmd.dribble[[3, 8]] = True
    sim.step(cmd)
    ctrl, ix = sim.data.ctrl, sim.idx
    want = np.zeros(N_ROBOTS)
    want[[3, 8]] = sim.options.robot.dribbler_speed
    assert np.array_equal(ctrl[ix.dribbler_ctrl], want)
    assert not ctrl[ix.kicker_ctrl].any()


def test_walls_and_goals_stay_static_bodies_the_broadphase_can_prune():
    """No colliding geom belongs to the world body, in the scene or the simulator's lean
    model: MuJoCo tests world geoms against every collidable body at every step without
    a broadphase (about 3.5 us of a 28 us step), so each wall and each goal is a static
    body of its own, kept through ``fuse_static``."""
    import mujoco

    from fkmujoco.physics.scene import SceneOptions, scene_xml
    from fkmujoco.physics.simulator import compiled_model

    for m in (mujoco.MjModel.from_xml_string(scene_xml()), compiled_model(SceneOptions())):
        world = [g for g in range(m.ngeom) if m.geom_bodyid[g] == 0]
        assert not any(m.geom_contype[g] or m.geom_conaffinity[g] for g in world)
        for name in ("wall_north", "wall_south", "wall_east", "wall_west"):
            assert m.body(name).weldid == 0 and m.geom_bodyid[m.geom(name).id] == m.body(name).id
        for side in ("right", "left"):
            body = m.body(f"goal_{side}").id
            parts = ("side_l", "side_r", "back", "crossbar")
            assert all(m.geom_bodyid[m.geom(f"goal_{side}_{p}").id] == body for p in parts)


def test_simulated_model_drops_only_what_nothing_reads():
    """The simulator's model is the scene without its visual-only geoms, static frames
    and unused sites: the same moving bodies and masses, joints, actuators and sensors,
    and the same motion bit for bit as the full scene under the same controls."""
    import mujoco

    from fkmujoco.physics.bench import run_controlled
    from fkmujoco.physics.scene import SceneOptions, scene_xml
    from fkmujoco.physics.simulator import compiled_model

    full = mujoco.MjModel.from_xml_string(scene_xml())
    lean = compiled_model(SceneOptions())
    assert lean.ngeom < full.ngeom and lean.nsite < full.nsite and lean.nbody < full.nbody
    assert (lean.nq, lean.nv, lean.nu, lean.nsensor) == (full.nq, full.nv, full.nu, full.nsensor)
    moving = [full.body(b).name for b in range(full.nbody) if full.body_mass[b] > 0]
    for name in moving:
        assert lean.body(name).mass == full.body(name).mass
        assert np.array_equal(lean.body(name).inertia, full.body(name).inertia)
    assert not any(
        lean.geom_contype[g] == 0 and lean.geom_conaffinity[g] == 0 and lean.geom_group[g] == 2
        for g in range(lean.ngeom)
    )
    _, start, ctrls = run_controlled(1.0, seed=3, record=True)
    kind = mujoco.mjtState.mjSTATE_FULLPHYSICS
    paths = []
    for m in (lean, full):
        d = mujoco.MjData(m)
        mujoco.mj_setState(m, d, start, kind)
        path = []
        for c in ctrls:
            d.ctrl[:] = c
            mujoco.mj_step(m, d, PHYSICS_SUBSTEPS)
            path.append(np.r_[d.qpos, d.qvel])
        paths.append(np.array(path))
    assert np.array_equal(paths[0], paths[1])


def test_option_flags_view_is_the_models_disableflags(sim):
    """The compiled frame switches the sensors off through a view of the model's
    ``opt.disableflags``: the view reads what the bindings write and the other way
    round, finding it leaves the model as it was, and the compiled path is in use."""
    from fkmujoco.physics.simulator import _MJ_STEP, _option_flags_view

    opt = sim.model.opt
    before = opt.disableflags
    view = _option_flags_view(sim.model)
    assert view is not None and view.shape == (1,) and int(view[0]) == before
    assert opt.disableflags == before
    try:
        opt.disableflags = before | int(mujoco.mjtDisableBit.mjDSBL_SENSOR)
        assert int(view[0]) == opt.disableflags
        view[0] = before | int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
        assert opt.disableflags == before | int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
    finally:
        opt.disableflags = before
    assert sim._frame_fn == _MJ_STEP != 0


def test_kicker_ready_follows_the_recharge(sim):
    """Each snapshot's kicker_ready is ``t - last kick >= recharge`` robot by robot (as
    computed before it became a shared read-only array that changes only when a kicker
    recharges), through a kick and its recharge."""
    pose = parked_pose()
    pose[0] = (0.0, 0.0, 0.0)
    sim.reset(pose, (hold_distance(sim), 0.0))
    cmd = Commands()
    cmd.kick_speed[0] = 4.0
    seen = []
    for _ in range(50):
        s = sim.step(cmd)
        cmd.kick_speed[0] = 0.0
        want = (s.t - sim._last_kick) >= sim.options.robot.kick_recharge
        assert np.array_equal(s.kicker_ready, want) and not s.kicker_ready.flags.writeable
        seen.append(bool(s.kicker_ready[0]))
    assert sim.kicks and not seen[0] and seen[-1]  # fired, recharging, then ready again
