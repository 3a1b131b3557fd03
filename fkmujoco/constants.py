"""Every physical constant of the study, in SI units, in one place.

Frame (the only one used anywhere in the package): origin at the centre of the
field, x toward the opponent goal (the goal we attack is at x = +length/2), y to
the left, z up. Angles in radians, measured from +x toward +y.

Sources are named next to each value; ``../shared/reference/ssl-facts.md``
collects them. Values that differ between fields or rule sets live in frozen
dataclasses so that a study can choose another set without editing code.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

# --------------------------------------------------------------------------
# Control and time
# --------------------------------------------------------------------------
CONTROL_HZ = 60
"""SSL vision and radio rate: skills, defenses and rules run once per frame."""
CONTROL_DT = 1.0 / CONTROL_HZ
PHYSICS_SUBSTEPS = 9
"""Physics steps per control frame: the fewest that keep the step at or below
2 ms (8 would give 2.08 ms)."""
PHYSICS_DT = CONTROL_DT / PHYSICS_SUBSTEPS
"""1/540 s = 1.85 ms: at or below 2 ms ball impacts keep their restitution (at
4 ms the contact creates energy), an 8 m/s ball moves 15 mm a step (less than
its 21.5 mm radius), and the stiffest contacts (time constant 4-5 ms) stay
above MuJoCo's 2-step stability floor."""

DEFENSE_LATENCY_FRAMES = (1, 4)
"""The defense sees the world this many frames late, drawn per episode (17-50 ms:
vision, radio and decision latency of a real team)."""

GRAVITY = 9.81

# --------------------------------------------------------------------------
# Teams
# --------------------------------------------------------------------------
ROBOTS_PER_TEAM = 6
N_ROBOTS = 2 * ROBOTS_PER_TEAM
TEAMS = ("yellow", "blue")
"""Index order of robots everywhere: yellow 0..5 (we, the kicking team,
attacking +x) then blue 0..5 (the defense, guarding the goal at +x)."""
ATTACK_TEAM = "yellow"
DEFENSE_TEAM = "blue"
TEAM_RGBA = {"yellow": (0.95, 0.85, 0.10, 1.0), "blue": (0.10, 0.35, 0.95, 1.0)}


@dataclass(frozen=True)
class FieldGeometry:
    """Field of play, run-off, goals and defense areas.

    ``defense_area`` is ``"quarter_circles"`` (2015: two quarter circles of
    ``defense_radius`` centred on the goal line at y = +-defense_stretch/2,
    joined by a straight segment) or ``"rectangle"`` (current Division B:
    ``defense_depth`` x ``defense_width``).
    """

    name: str
    length: float = 9.0
    width: float = 6.0
    runoff: float = 0.7
    wall_thickness: float = 0.1
    wall_height: float = 0.16
    line_width: float = 0.01
    goal_width: float = 1.0
    goal_depth: float = 0.18
    goal_height: float = 0.155
    goal_wall_height: float = 0.16
    goal_wall_thickness: float = 0.02
    center_circle_radius: float = 0.5
    defense_area: str = "quarter_circles"
    defense_radius: float = 1.0
    defense_stretch: float = 0.5
    defense_depth: float = 1.0
    defense_width: float = 2.0

    @property
    def half_length(self) -> float:
        return self.length / 2

    @property
    def half_width(self) -> float:
        return self.width / 2


FIELD_2015 = FieldGeometry(name="2015")
"""The paper's field (RoboCup 2015 rules, ssl-rules-legacy robocup2015-2)."""
FIELD_DIV_B = FieldGeometry(
    name="divb",
    runoff=0.3,
    defense_area="rectangle",
    defense_depth=1.0,
    defense_width=2.0,
)
"""Current Division B: 0.3 m run-off, 2 m x 1 m rectangular defense area."""
FIELDS = {"2015": FIELD_2015, "divb": FIELD_DIV_B}

BROADCAST_CAMERA = "broadcast"
"""The scene's fixed television camera (``physics/scene.py`` places it), from which the
Gymnasium environments' ``rgb_array`` frames are rendered."""
FRAME_WIDTH, FRAME_HEIGHT = 640, 360
"""Pixels of an ``rgb_array`` frame by default: 16:9, the aspect the camera is framed for."""


# --------------------------------------------------------------------------
# Rules (2015)
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class Rules:
    defender_ball_distance: float = 0.5
    """Opponents keep at least this far from the ball until it is kicked."""
    free_kick_defense_distance: float = 0.7
    """A free kick closer than this to the defense area is moved out to it."""
    free_kick_line_distance: float = 0.2
    """A free kick is taken at least this far inside the field lines: the SSL rules place
    a restart ball 0.2 m from the touch line and, at a corner, 0.2 m from both lines
    (RoboCup-SSL/ssl-rules, "Ball Leaves The Field"; the 2015 text's figure could not be
    read here). Nearer a line the kicker has no room to line up inside the field."""
    attacker_defense_area_margin: float = 0.2
    """Attackers stay this far outside the opponent defense area at the kick."""
    kick_time_limit: float = 10.0
    """The ball must be put in play within this time."""
    max_ball_speed: float = 8.0
    """Maximum legal ball speed (2015; 6.5 m/s today)."""
    reward_window: float = 10.0
    """t_FK: a goal within this time after the kick is credited to the plan."""
    kicked_distance: float = 0.05
    """The ball counts as kicked (in play) once it has moved this far."""


RULES = Rules()
MAX_BALL_SPEED_DIV_B = 6.5
"""m/s: today's legal ball speed (Division B rules); the 2015 rules' is ``Rules.max_ball_speed``."""


# --------------------------------------------------------------------------
# Robot
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class RobotParams:
    """One SSL robot. Geometry from the rules; drive from grSim/rSim/ER-Force.

    The wheel force limit is the smaller of the motor's current-limited force
    at the wheel rim (``motor_torque / wheel_radius``) and traction
    (``traction_mu`` x the weight on one wheel); it sets the acceleration.
    ``wheel_speed_max`` is the rim speed at the motor's no-load speed; it sets
    the top speed. Both act per wheel, so the robot's acceleration and top
    speed depend on the direction of travel.
    """

    radius: float = 0.09
    height: float = 0.15
    mass: float = 2.4
    mouth_half_width: float = 0.035
    """Half the width of the flat front (chord at cos(angle)*radius)."""
    wheel_angles_deg: tuple[float, ...] = (60.0, 135.0, 225.0, 300.0)
    wheel_radius: float = 0.027
    wheel_mount_radius: float = 0.078
    motor_torque: float = 0.1
    """Peak wheel torque after the gear, N m (continuous-duty EC-45-class motor)."""
    traction_mu: float = 0.6
    wheel_speed_max: float = 4.2
    """No-load rim speed (motor top speed x gear x wheel radius), m/s: the
    available force falls linearly to zero there (back-EMF)."""
    wheel_kv: float = 40.0
    """Velocity-servo gain of one wheel, N per (m/s) of rim-speed error."""
    yaw_damping: float = 0.002
    linear_damping: float = 0.6
    """Rolling resistance of the omni wheels, N per (m/s)."""
    kick_speed_max: float = 8.0
    kick_recharge: float = 0.5
    """Capacitor recharge time between kicks, s."""
    dribbler_speed: float = 300.0
    """Dribbler roller speed, rad/s (backspin on the ball)."""

    @property
    def mouth_distance(self) -> float:
        """Distance from the robot centre to the flat front."""
        return math.sqrt(self.radius**2 - self.mouth_half_width**2)

    @property
    def wheel_force_max(self) -> float:
        weight_per_wheel = self.mass * GRAVITY / len(self.wheel_angles_deg)
        return min(self.motor_torque / self.wheel_radius, self.traction_mu * weight_per_wheel)


ROBOT = RobotParams()


# --------------------------------------------------------------------------
# Ball
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class BallParams:
    """Golf ball and its contact with the carpet.

    The two-phase roll-out is not coded anywhere: it emerges from MuJoCo's
    condim-6 elliptic-cone contact. ``sliding_friction`` sets the sliding
    deceleration (mu*g), ``rolling_friction`` (a length, m) the rolling
    deceleration, and ``inertia_factor`` the switch to rolling at
    1/(1+k) of the kick speed.
    """

    radius: float = 0.0215
    mass: float = 0.046
    inertia_factor: float = 0.6
    """I = k m r^2. A solid sphere has 0.4 (switch at 5/7 = 0.71 of the kick
    speed); the soft carpet contact adds compliance, and k = 0.6 puts the
    measured switch at 0.665, between TIGERs' 0.64 and ER-Force's 0.69."""
    sliding_friction: float = 0.306
    """mu: sliding deceleration mu*g = 3.0 m/s^2 (TIGERs -3.0)."""
    torsional_friction: float = 0.005
    rolling_friction: float = 9.6e-4
    """Rolling-resistance length: deceleration ~ g*c/((1+k) r) = 0.27 m/s^2
    (TIGERs 0.26, ER-Force 0.35-0.49)."""
    floor_solimp: tuple[float, float, float] = (0.01, 0.95, 0.002)
    solref: tuple[float, float] = (0.005, 0.3)
    """Ball against walls, posts and robot hulls: much stiffer than MuJoCo's
    default (0.02, 1), with which a fast ball sinks 40 mm into a robot and
    rebounds at e = 0.06; a time constant of 3 physics steps is the stiffest
    that stays stable. Restitution is measured in the physics report."""
    priority: int = 1
    """The ball's contact parameters win against the walls and goal frames
    (priority 0), the robots' ball-facing parts win against the ball's
    (priority 2, fkmujoco/models/ssl_robot.xml). MuJoCo 4.1 dropped ``solmix``, which
    the ball used (weight 1000) to the same end before."""
    wall_friction: tuple[float, float, float] = (1.0, 0.005, 0.0001)
    """Ball against walls and goal frames. With priority the winning geom's
    friction is the contact's, so the ball's geom carries what the contact had
    when MuJoCo took the larger of the two: the walls' (MuJoCo's default)."""


BALL = BallParams()


# --------------------------------------------------------------------------
# Kicker calibration
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class KickerCalibration:
    """Force pulse that gives a requested ball speed.

    The plate (``plate_mass``) is pushed for ``pulse_steps`` physics steps by
    F = u(v) * (plate + ball mass) / T, where u is read off a table by linear
    interpolation: ``plain`` for a ball resting in the mouth, ``dribbling``
    for a ball held by the spinning roller (it leaves with backspin and
    loses more to the roller). The tables are measurements, not constants:
    they live in ``fkmujoco/data/kicker_calibration.json``, which
    ``fkmujoco physics --calibrate`` (fixed-point iteration on the kick study)
    rewrites and :func:`fkmujoco.physics.calibration.kicker_calibration`
    reads; refit them whenever the contact, the solver, the timestep or a mass
    changes.
    """

    speeds: tuple[float, ...]
    plain: tuple[float, ...]
    dribbling: tuple[float, ...]
    pulse_steps: int = 2
    plate_mass: float = 0.1


@dataclass(frozen=True)
class LearnerDefaults:
    """The online learner's defaults (docs/learning.md, "Defaults and why"): the GP
    bank's and the policies' own, and those of ``fkmujoco learn``, read from here
    by all three (this module imports nothing heavy, so ``--help`` can show them)."""

    length_scale: float = 1.0
    """m. Plans succeed or fail for geometric reasons (open angles, pass lengths)
    that change over about a metre; the grid step is 0.5 m, so one kick informs
    its neighbours without washing out the 1-2 m regions where a plan is best."""
    amplitude: float = 0.3
    """Prior standard deviation of rbar around the prior mean: rbar lies in [0, 1]
    and real plans score 0-60 %, so +-0.3 covers them without over-exploring."""
    noise: float = 0.2
    """Variance of one 0/1 reward: p (1 - p) is 0.16-0.25 for p in 0.2-0.5."""
    prior_mean: float = 0.3
    """A free kick near the goal scores roughly a third of the time."""
    epsilon: float = 0.1
    delta: float = 0.1
    plan_correlation: float = 0.5


LEARNER = LearnerDefaults()
