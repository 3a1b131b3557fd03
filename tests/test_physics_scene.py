"""The composed scene: it compiles, matches its committed MJCF, and agrees with constants."""

import math
import xml.etree.ElementTree as ET

import mujoco
import numpy as np
import pytest

from fkmujoco.constants import BALL, FIELD_2015, FIELD_DIV_B, N_ROBOTS, ROBOT
from fkmujoco.physics.scene import ROBOT_XML, SCENE_XML, SceneOptions, scene_xml


@pytest.fixture(scope="module")
def model():
    return mujoco.MjModel.from_xml_string(scene_xml())


def test_committed_scene_matches_builder(model):
    # fkmujoco/models/ssl_field.xml is what `fkmujoco scene --out` writes; keep it in step
    # (compared compiled, so that a PyMJCF formatting change does not matter)
    saved = mujoco.MjModel.from_xml_path(str(SCENE_XML))
    hint = "regenerate: fkmujoco scene --force --out fkmujoco/models/ssl_field.xml"
    for attr in ("nbody", "ngeom", "nsite", "nu", "nq", "nsensor", "npair"):
        assert getattr(saved, attr) == getattr(model, attr), (attr, hint)
    for attr in (
        "geom_size", "geom_pos", "geom_friction", "geom_solref", "body_mass", "body_inertia",
        "actuator_gainprm", "actuator_forcerange", "actuator_ctrlrange", "jnt_stiffness",
        "pair_friction", "pair_solimp", "dof_damping",
    ):  # fmt: skip
        assert np.allclose(getattr(saved, attr), getattr(model, attr), atol=1e-6), (attr, hint)
    assert saved.opt.timestep == pytest.approx(model.opt.timestep)


def test_committed_scene_loads_from_path():
    m = mujoco.MjModel.from_xml_path(str(SCENE_XML))
    assert m.nu == N_ROBOTS * 6  # 4 wheels, kicker, dribbler per robot
    assert m.opt.timestep <= 0.002


def test_twelve_robots_with_named_actuators(model):
    for team in ("yellow", "blue"):
        for i in range(6):
            for act in ("wheel1", "wheel2", "wheel3", "wheel4", "kicker", "dribbler"):
                assert model.actuator(f"{team}{i}/{act}").id >= 0


def test_robot_file_agrees_with_constants():
    root = ET.parse(ROBOT_XML).getroot()
    inertial = root.find(".//body[@name='base']/inertial")
    assert float(inertial.get("mass")) == pytest.approx(ROBOT.mass)
    hull = root.find(".//geom[@name='hull_robot']")
    r, half = (float(v) for v in hull.get("size").split())
    assert r == pytest.approx(ROBOT.radius) and 2 * half <= ROBOT.height
    for k, angle in enumerate(ROBOT.wheel_angles_deg, start=1):
        site = root.find(f".//site[@name='wheel{k}']")
        x, y, _ = (float(v) for v in site.get("pos").split())
        assert math.degrees(math.atan2(y, x)) % 360 == pytest.approx(angle, abs=0.2)
        assert math.hypot(x, y) == pytest.approx(ROBOT.wheel_mount_radius, abs=1e-3)


def test_robot_body_fits_the_rules_cylinder(model):
    # the body (hull mesh) fits a 0.18 m x 0.15 m cylinder; the dribbler bar
    # sits in the mouth in front of it (docs/physics.md states by how much)
    mesh = model.mesh("yellow0/hull")
    start, n = model.mesh_vertadr[mesh.id], model.mesh_vertnum[mesh.id]
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)  # yellow0 sits at the origin, heading +x
    g = model.geom("yellow0/hull_ball").id
    local = model.mesh_vert[start : start + n]
    v = data.geom_xpos[g] + local @ data.geom_xmat[g].reshape(3, 3).T
    assert np.hypot(v[:, 0], v[:, 1]).max() <= ROBOT.radius + 1e-3
    assert v[:, 2].max() <= ROBOT.height


def test_ball_mass_and_inertia(model):
    b = model.body("ball").id
    assert model.body_mass[b] == pytest.approx(BALL.mass)
    expected = BALL.inertia_factor * BALL.mass * BALL.radius**2
    assert np.allclose(model.body_inertia[b], expected)


def test_goal_mouth_width(model):
    left = model.geom("goal_right_side_l")
    right = model.geom("goal_right_side_r")
    gap = left.pos[1] - right.pos[1] - left.size[1] - right.size[1]
    assert gap == pytest.approx(FIELD_2015.goal_width)


def test_division_b_field_builds():
    m = mujoco.MjModel.from_xml_string(scene_xml(SceneOptions(field=FIELD_DIV_B)))
    wall = m.geom("wall_east")
    assert wall.pos[0] == pytest.approx(FIELD_DIV_B.half_length + FIELD_DIV_B.runoff + 0.05)
