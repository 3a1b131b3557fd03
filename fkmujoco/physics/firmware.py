"""The robot's on-board wheel controller, run once per 60 Hz radio frame.

The host sends a body velocity; the firmware turns it into the four wheel
servos' rim-speed set-points. It does what SSL firmware does and nothing a
robot could not: inverse kinematics, a speed cap that keeps the direction,
a current (force) budget shared by the wheels so that a saturated robot
accelerates straight instead of spinning, and integral action that removes
the servo's steady-state error (e.g. the centripetal load while turning).
The MuJoCo velocity servos then apply the forces within the frame.
"""

from __future__ import annotations

import numpy as np

from fkmujoco.constants import CONTROL_DT, RobotParams
from fkmujoco.jit import kernel

TRACKING_TIME = 0.03
"""s: the firmware asks for the force that would close the velocity error in this
time (about the servo's own time constant, 2.4 kg / (4 x 40 N s/m) ~ 0.024 s)."""
INTEGRAL_GAIN = 25.0
"""1/s: body-velocity error integrated into the force request (removes the
steady-state error of a proportional servo: damping, centripetal load)."""
INTEGRAL_LIMIT = 0.3
"""m/s (rad/s for yaw): anti-windup bound of the integrated error."""


def wheel_matrix(robot: RobotParams) -> np.ndarray:
    """(4, 3) map from body velocity (forward, left, yaw rate) to wheel rim speeds.

    A wheel at angle theta from the front, at mount radius R, rolls along
    (-sin theta, cos theta): rim speed = -sin(theta) vx + cos(theta) vy + R w.
    """
    th = np.radians(robot.wheel_angles_deg)
    return np.stack([-np.sin(th), np.cos(th), np.full_like(th, robot.wheel_mount_radius)], axis=1)


class WheelFirmware:
    """Force-space wheel control, vectorised over all robots.

    From the velocity error it asks for a body wrench (mass x error / time,
    plus integral action), splits it over the wheels with the least-squares
    allocation f = J (J^T J)^-1 W, scales the four forces together so that
    none exceeds what its motor can give (current limit, less back-EMF near
    the no-load speed; so a saturated robot still pushes in
    the commanded direction without turning), and hands each servo the
    set-point that makes it produce its share: w_measured + f / kv, led by
    the wheels' expected speed-up over half a frame.
    """

    def __init__(self, robot: RobotParams, n_robots: int):
        self.robot = robot
        j = wheel_matrix(robot)
        self._jt = j.T.copy()
        self._pinv = np.linalg.pinv(j)  # (3, 4): wheel speeds -> body velocity
        self._alloc = (j @ np.linalg.inv(j.T @ j)).T.copy()  # (3, 4): wrench -> forces
        inertia = 0.5 * robot.mass * robot.radius**2
        self._mass = np.array([robot.mass, robot.mass, inertia])
        self._integral = np.zeros((n_robots, 3))
        # wheel acceleration per unit wheel force: J M^-1 J^T, times half a frame
        self._lead = (j @ np.diag(1.0 / self._mass) @ j.T).T * (CONTROL_DT / 2)

        # the kernel's constants in one array: fewer arguments, cheaper dispatch
        self._params = np.array(
            [
                robot.wheel_speed_max,
                robot.wheel_force_max,
                robot.wheel_kv,
                TRACKING_TIME,
                INTEGRAL_GAIN,
                INTEGRAL_LIMIT,
                CONTROL_DT,
            ]
        )
        self._mats = np.ascontiguousarray(
            np.stack([self._jt, self._alloc, self._pinv])
        )  # (3, 3, 4): J^T, allocation, pseudo-inverse
        self._lead_c = np.ascontiguousarray(self._lead)
        # the same constants in one array, for a caller that runs the law from its own
        # compiled frame (:func:`frame_packed`): one argument to hand over, not four
        self._packed = np.concatenate(
            [self._mats.ravel(), self._lead_c.ravel(), self._mass, self._params]
        )

    def reset(self) -> None:
        self._integral[:] = 0.0

    def kernel_arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """(integral state, packed constants): :func:`frame_packed`'s last two arguments,
        for a caller that runs this law inside its own compiled frame (the state is
        updated in place, the same array :meth:`apply` updates)."""
        return self._integral, self._packed

    def reset_robot(self, robot: int) -> None:
        """Forget one robot's integrated error (it was placed somewhere else)."""
        self._integral[robot] = 0.0

    def apply(
        self,
        body_vel: np.ndarray,
        actuator_velocity: np.ndarray,
        ctrl: np.ndarray,
        wheel_ctrl: np.ndarray,
    ) -> None:
        """:meth:`setpoints` in place: rim speeds read from, set-points written to
        MuJoCo's arrays at the (n, 4) actuator ids ``wheel_ctrl`` (one compiled call)."""
        frame_packed(body_vel, actuator_velocity, ctrl, wheel_ctrl, self._integral, self._packed)

    def capped(self, body_vel: np.ndarray) -> np.ndarray:
        """Scale commands beyond the motors' speed down as a whole (keeps direction)."""
        w = body_vel @ self._jt
        peak = np.abs(w).max(axis=1)
        vmax = self.robot.wheel_speed_max
        scale = np.where(peak > vmax, vmax / np.maximum(peak, 1e-12), 1.0)
        return body_vel * scale[:, None]

    def setpoints(self, body_vel: np.ndarray, wheel_speed: np.ndarray) -> np.ndarray:
        """Servo set-points for this frame from the command and the measured rim speeds.

        The numpy statement of the control law; :meth:`apply` runs the same in
        one compiled kernel (tests keep the two equal)."""
        target = self.capped(body_vel)
        measured = wheel_speed @ self._pinv.T
        err = target - measured
        wrench = self._mass * (err / TRACKING_TIME + INTEGRAL_GAIN * self._integral)
        force = wrench @ self._alloc
        # current limit, reduced by back-EMF when the force drives the wheel faster
        fmax = self.robot.wheel_force_max
        speeding = np.sign(force) * wheel_speed / self.robot.wheel_speed_max
        available = fmax * np.clip(1.0 - speeding, 0.02, 1.0)
        ratio = available / np.maximum(np.abs(force), 1e-12)
        scale = np.minimum(1.0, ratio.min(axis=1))
        # integrate only while the motors have force to spare (anti-windup)
        self._integral += np.where((scale < 0.5)[:, None], 0.0, err * CONTROL_DT)
        np.clip(self._integral, -INTEGRAL_LIMIT, INTEGRAL_LIMIT, out=self._integral)
        force *= scale[:, None]
        # lead the set-point by the wheels' expected speed-up over half a frame,
        # so that the servo's force is on target mid-frame rather than at its start
        return wheel_speed + force / self.robot.wheel_kv + force @ self._lead


@kernel
def _frame(body_vel, act_vel, ctrl, wheel_ctrl, integral, mats, lead, mass, params):
    """:meth:`WheelFirmware.setpoints` robot by robot, reading and writing MuJoCo's arrays.

    At 12 robots numpy's cost is its ~1 us per call, not the arithmetic: the
    same law in one loop is ten times cheaper.
    """
    vmax, fmax, kv, t_track, k_i, i_lim, dt = (
        params[0], params[1], params[2], params[3], params[4], params[5], params[6],
    )  # fmt: skip
    jt, alloc, pinv = mats[0], mats[1], mats[2]
    ws = np.empty(4)
    force = np.empty(4)
    err = np.empty(3)
    for i in range(body_vel.shape[0]):
        for k in range(4):
            ws[k] = act_vel[wheel_ctrl[i, k]]
        # speed cap keeping the direction
        peak = 0.0
        for k in range(4):
            w = body_vel[i, 0] * jt[0, k] + body_vel[i, 1] * jt[1, k] + body_vel[i, 2] * jt[2, k]
            peak = max(peak, abs(w))
        cap = vmax / max(peak, 1e-12) if peak > vmax else 1.0
        # velocity error -> wrench -> least-squares wheel forces
        for a in range(3):
            measured = pinv[a, 0] * ws[0] + pinv[a, 1] * ws[1] + pinv[a, 2] * ws[2]
            measured += pinv[a, 3] * ws[3]
            err[a] = body_vel[i, a] * cap - measured
        for k in range(4):
            f = 0.0
            for a in range(3):
                f += mass[a] * (err[a] / t_track + k_i * integral[i, a]) * alloc[a, k]
            force[k] = f
        # current limit, reduced by back-EMF when the force drives the wheel faster
        scale = 1.0
        for k in range(4):
            speeding = np.sign(force[k]) * ws[k] / vmax
            available = fmax * min(max(1.0 - speeding, 0.02), 1.0)
            scale = min(scale, available / max(abs(force[k]), 1e-12))
        # integrate only while the motors have force to spare (anti-windup)
        if not scale < 0.5:
            for a in range(3):
                integral[i, a] += err[a] * dt
        for a in range(3):
            integral[i, a] = min(max(integral[i, a], -i_lim), i_lim)
        for k in range(4):
            force[k] *= scale
        # lead the set-point by the wheels' expected speed-up over half a frame
        for k in range(4):
            led = force[0] * lead[0, k] + force[1] * lead[1, k] + force[2] * lead[2, k]
            led += force[3] * lead[3, k]
            ctrl[wheel_ctrl[i, k]] = ws[k] + force[k] / kv + led


@kernel
def frame_packed(body_vel, act_vel, ctrl, wheel_ctrl, integral, packed):
    """:func:`_frame` on the constants packed by :class:`WheelFirmware` (J^T, allocation,
    pseudo-inverse (3, 3, 4), lead (4, 4), mass (3,), params (7,), back to back)."""
    _frame(
        body_vel, act_vel, ctrl, wheel_ctrl, integral,
        packed[0:36].reshape(3, 3, 4), packed[36:52].reshape(4, 4), packed[52:55],
        packed[55:62],
    )  # fmt: skip
