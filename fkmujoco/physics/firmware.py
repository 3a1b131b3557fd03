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

    def reset(self) -> None:
        self._integral[:] = 0.0

    def capped(self, body_vel: np.ndarray) -> np.ndarray:
        """Scale commands beyond the motors' speed down as a whole (keeps direction)."""
        w = body_vel @ self._jt
        peak = np.abs(w).max(axis=1)
        vmax = self.robot.wheel_speed_max
        scale = np.where(peak > vmax, vmax / np.maximum(peak, 1e-12), 1.0)
        return body_vel * scale[:, None]

    def setpoints(self, body_vel: np.ndarray, wheel_speed: np.ndarray) -> np.ndarray:
        """Servo set-points for this frame from the command and the measured rim speeds."""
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
