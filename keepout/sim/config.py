"""World configuration: field geometry and the sensing/latency settings (SI units)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from keepout.settings import check_fields, from_spec

#: Default physics step: 1/600 s, so one 30 Hz camera frame is exactly 20 steps.
DEFAULT_PHYSICS_DT = 1.0 / 600.0
#: Total latency from an observed change to the robot's response (Bowling §6.1.2), s.
DEFAULT_TOTAL_LATENCY = 0.1


@dataclass(frozen=True)
class FieldGeometry:
    """Playable interior of the small-size field, centred at the origin (m)."""

    length: float = 2.8  # along x
    width: float = 2.3  # along y
    centre_circle_radius: float = 0.25

    @property
    def half_length(self) -> float:
        return self.length / 2

    @property
    def half_width(self) -> float:
        return self.width / 2

    def contains(self, xy: np.ndarray, margin: float = 0.0) -> bool:
        """True when the point lies at least ``margin`` metres inside the walls."""
        x, y = float(xy[0]), float(xy[1])
        return abs(x) <= self.half_length - margin and abs(y) <= self.half_width - margin


@dataclass(frozen=True)
class WorldConfig:
    """How the world is stepped and sensed.

    Attributes:
        physics_dt: MuJoCo step, s. Must divide the camera period exactly.
        camera_rate: overhead camera frames per second (also the control rate), Hz.
        position_noise: standard deviation of the camera's position error, m.
        angle_noise: standard deviation of the camera's orientation error, rad.
        drop_probability: chance that a camera frame is lost, in [0, 1).
        observation_latency: delay from capture to the observation's arrival, s.
        command_latency: delay from a command being sent to the wheels executing it, s.
            The two latencies add up to the thesis's 100 ms by default (2/3 and 1/3).
        cameras: cameras tiling the field along x (small-size vision uses several, each
            covering a strip; keepout's thesis camera is one).
        camera_overlap: width of the band about each boundary between neighbouring
            cameras' strips that both see, m.
        disagreement: distance between two overlapping cameras' views of one object (their
            systematic calibration offsets, +-disagreement/2 along one random direction), m;
            an object in an overlap is reported by one of the cameras seeing it, chosen
            afresh each frame.
        outage_rate: outages of each robot and of the ball (missing from the frames while
            the others are seen), per second.
        camera_outage_rate: outages of each camera (every object only it sees is missing),
            per second.
        outage_duration: how long an outage lasts, s (a whole number of frames, at least
            one). Every camera effect is off by default: the thesis's single camera.
    """

    physics_dt: float = DEFAULT_PHYSICS_DT
    camera_rate: float = 30.0
    position_noise: float = 0.002
    angle_noise: float = float(np.deg2rad(1.0))
    drop_probability: float = 0.0
    observation_latency: float = DEFAULT_TOTAL_LATENCY * 2 / 3
    command_latency: float = DEFAULT_TOTAL_LATENCY / 3
    cameras: int = 1
    camera_overlap: float = 0.0
    disagreement: float = 0.0
    outage_rate: float = 0.0
    camera_outage_rate: float = 0.0
    outage_duration: float = 0.0

    def __post_init__(self) -> None:
        check_fields(self)
        if self.cameras < 1:
            raise ValueError(f"cameras must be at least 1, got {self.cameras!r}")
        for name in ("physics_dt", "camera_rate"):
            value = getattr(self, name)
            if not np.isfinite(value) or value <= 0:
                raise ValueError(f"{name} must be a positive number, got {value!r}")
        for name in ("position_noise", "angle_noise", "observation_latency", "command_latency",
                     "camera_overlap", "disagreement", "outage_rate", "camera_outage_rate",
                     "outage_duration"):
            value = getattr(self, name)
            if not np.isfinite(value) or value < 0:
                raise ValueError(f"{name} must be finite and non-negative, got {value!r}")
        if not 0.0 <= self.drop_probability < 1.0:
            raise ValueError(f"drop_probability must be in [0, 1), got {self.drop_probability!r}")
        steps = 1.0 / (self.camera_rate * self.physics_dt)
        if abs(steps - round(steps)) > 1e-6 or round(steps) < 1:
            raise ValueError(
                f"camera_rate {self.camera_rate} Hz does not divide into physics steps of "
                f"{self.physics_dt} s ({steps:.4f} steps per frame); choose physics_dt = "
                f"1/(camera_rate * k) for a whole number k"
            )

    @property
    def camera_effects(self) -> bool:
        """Whether any multi-camera effect (disagreement, outages) is on."""
        return bool(self.disagreement or self.outage_rate or self.camera_outage_rate)

    @property
    def tracking_noise(self) -> float:
        """The position noise a tracker should expect, m: the camera's, widened by half the
        cameras' disagreement (a robot in an overlap jumps between two offsets)."""
        if not self.disagreement:
            return self.position_noise
        return float(np.hypot(self.position_noise, self.disagreement / 2))

    @property
    def outage_frames(self) -> int:
        """Frames an outage lasts (at least one)."""
        return max(1, round(self.outage_duration * self.camera_rate))

    @classmethod
    def from_dict(cls, spec: dict) -> WorldConfig:
        return from_spec(cls, spec, "world")

    @property
    def frame_dt(self) -> float:
        """Camera (and control) period, s."""
        return 1.0 / self.camera_rate

    @property
    def steps_per_frame(self) -> int:
        return round(1.0 / (self.camera_rate * self.physics_dt))

    @property
    def total_latency(self) -> float:
        return self.observation_latency + self.command_latency

    def steps(self, seconds: float) -> int:
        """A duration rounded to whole physics steps (delay lines run on the step clock)."""
        return round(seconds / self.physics_dt)
