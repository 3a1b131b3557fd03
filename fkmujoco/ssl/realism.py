"""How far the vision packets and the radio are from perfect: named realism profiles.

A profile sets position and heading noise (Gaussian, per camera and frame), missed ball
detections, the vision delay (capture to send) and processing time (``t_sent -
t_capture``), and the share of robot commands and feedback lost in transit: the
settings of the ER-Force simulator's realism (``RealismConfigErForce``, which a client
may also send; :func:`apply_erforce`). The profiles:

* ``none``: perfect: what MuJoCo computes, the moment it computes it.
* ``study``: what the study's defense sees (:func:`fkmujoco.game.episode.run_episode`):
  exact positions, late by ``DEFENSE_LATENCY_FRAMES`` (1-4 frames, 17-50 ms, drawn per
  free kick), nothing lost.
* ``realistic``: the ER-Force simulator's "Realistic" profile
  (robotics-erlangen/framework ``config/simulator-realism/Realistic.txt``): 1.4 mm ball
  and 1.3 mm robot noise, 0.01 rad heading noise, 5 % missed ball detections, 35 ms
  vision delay, 10 ms processing, 3 % of commands and 10 % of feedback lost; its ball
  occlusion, break-beam ghosts and camera-position error are not modelled.

Delays are whole frames here (the 60 Hz frame is when the world is seen): a delay is
rounded to the nearest number of frames (35 ms -> 2 frames, 33 ms).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from fkmujoco.constants import CONTROL_DT, DEFENSE_LATENCY_FRAMES
from fkmujoco.errors import UserError
from fkmujoco.ssl.errors import simulator_error

CAMERA_OVERLAP = 0.2
"""m: each quadrant camera sees this far past the field's centre lines (grSim's value)."""


@dataclass(frozen=True)
class Realism:
    name: str
    ball_sigma: float = 0.0
    """m, 1 sigma, on the ball's x and y."""
    robot_sigma: float = 0.0
    """m, 1 sigma, on each robot's x and y."""
    heading_sigma: float = 0.0
    """rad, 1 sigma, on each robot's orientation."""
    ball_missing: float = 0.0
    """Probability that a camera misses the ball in a frame."""
    delay: float = 0.0
    """s from capture to sending (rounded to whole frames)."""
    delay_frames: tuple[int, int] | None = None
    """Instead of ``delay``: a range of whole frames, one drawn per free kick."""
    processing: float = 0.0
    """s reported between capture and sending (``t_sent - t_capture``)."""
    command_loss: float = 0.0
    """Share of robot commands lost before they reach the robot."""
    response_loss: float = 0.0
    """Share of robot feedback entries lost on the way back."""
    camera_overlap: float = CAMERA_OVERLAP

    @property
    def fixed_delay_frames(self) -> int:
        return int(round(self.delay / CONTROL_DT))


PROFILES: dict[str, Realism] = {
    "none": Realism("none"),
    "study": Realism("study", delay_frames=DEFENSE_LATENCY_FRAMES),
    "realistic": Realism(
        "realistic",
        ball_sigma=0.0014,
        robot_sigma=0.0013,
        heading_sigma=0.01,
        ball_missing=0.05,
        delay=0.035,
        processing=0.010,
        command_loss=0.03,
        response_loss=0.1,
        camera_overlap=1.0,
    ),
}


def realism_profile(name: str) -> Realism:
    """The profile called ``name``, or a UserError naming the known ones."""
    key = str(name).strip().lower()
    if key not in PROFILES:
        raise UserError(f"realism profile {name!r} is not one of {', '.join(PROFILES)}")
    return PROFILES[key]


_ERFORCE_FIELDS = {
    "stddev_ball_p": "ball_sigma",
    "stddev_robot_p": "robot_sigma",
    "stddev_robot_phi": "heading_sigma",
    "missing_ball_detections": "ball_missing",
    "robot_command_loss": "command_loss",
    "robot_response_loss": "response_loss",
    "camera_overlap": "camera_overlap",
}
_ERFORCE_NANOSECONDS = {"vision_delay": "delay", "vision_processing_time": "processing"}
_ERFORCE_OFF = {
    # what fkmujoco does not model, and the value that asks for none of it
    "stddev_ball_area": 0.0,
    "enable_invisible_ball": False,
    "ball_visibility_threshold": 0.0,
    "dribbler_ball_detections": 0.0,
    "camera_position_error": 0.0,
    "simulate_dribbling": True,  # the roller is always physical: never a glued ball
}


def apply_erforce(realism: Realism, config, errors: list) -> Realism:
    """``realism`` changed by the set fields of a ``RealismConfigErForce``; a field
    fkmujoco does not model, or a value out of range, appends a SimulatorError and is
    left unchanged."""
    changes: dict[str, object] = {}
    for f, _ in config.ListFields():
        v = getattr(config, f.name)
        if f.name in _ERFORCE_FIELDS or f.name in _ERFORCE_NANOSECONDS:
            value = float(v) * (1e-9 if f.name in _ERFORCE_NANOSECONDS else 1.0)
            share = f.name in ("missing_ball_detections", "robot_command_loss")
            share = share or f.name == "robot_response_loss"
            ok = math.isfinite(value) and value >= 0 and (not share or value <= 1)
            if not ok:
                errors.append(
                    simulator_error(
                        "FKMUJOCO_UNSUPPORTED_REALISM",
                        f"{f.name} = {v!r} is out of range; unchanged",
                    )
                )
                continue
            key = _ERFORCE_FIELDS.get(f.name) or _ERFORCE_NANOSECONDS[f.name]
            changes[key] = value
            if key == "delay":
                changes["delay_frames"] = None
        elif f.name in _ERFORCE_OFF and v == _ERFORCE_OFF[f.name]:
            continue
        else:
            errors.append(
                simulator_error(
                    "FKMUJOCO_UNSUPPORTED_REALISM",
                    f"{f.name} = {v!r} is not modelled by fkmujoco; unchanged",
                )
            )
    if not changes:
        return realism
    return replace(realism, name=f"{realism.name}+custom", **changes)
