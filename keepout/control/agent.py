"""The agent: one robot's column tracker -> navigator -> motion control, once a frame.

Each frame it folds in the observations that have arrived (delayed by the observation
latency), predicts its own robot to the moment the command being computed will land (the
command latency later), plans with ERRT around the other robots as it tracks them --
extrapolated to that moment, which is all it can know of them -- and turns the first leg of
the plan into wheel speeds. The loop around it belongs to the caller::

    agents = {name: Agent(name, world.kind(name), world.config, world.field, rng) ...}
    observations = world.reset(poses=...)
    while ...:
        commands = {n: a.step(observations, world.time) for n, a in agents.items()}
        observations = world.step_frame(commands)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np

from keepout.control.errt import ERRTConfig, Navigator, Plan
from keepout.control.motion import MotionConfig, MotionController, MotionLimits, wheel_command
from keepout.control.tracker import Estimate, ObservationLike, Tracker, TrackerConfig

if TYPE_CHECKING:
    from keepout.sim.config import FieldGeometry, WorldConfig
    from keepout.sim.robots import RobotKind


class Agent:
    """One robot's control stack, with its own tracker, waypoint cache and target.

    Attributes:
        tracker: this agent's view of the field (``tracker.predict_own``,
            ``tracker.extrapolate``, ``tracker.estimate``).
        navigator: ERRT planner; ``navigator.cache`` is its waypoint memory.
        plan: the last frame's :class:`Plan` (path, tree), None before the first.
        predicted: own state ``[x, y, theta, vx, vy, omega]`` when the last command lands.
        command: the last body velocity sent ``[vx, vy, omega]`` (after wheel saturation).
    """

    def __init__(
        self,
        name: str,
        kind: RobotKind,
        config: WorldConfig,
        field: FieldGeometry,
        rng: np.random.Generator | int | None = None,
        *,
        radii: Mapping[str, float] | None = None,
        tracker_config: TrackerConfig | None = None,
        errt_config: ERRTConfig | None = None,
        motion_config: MotionConfig | None = None,
    ) -> None:
        """``radii`` gives other robots' radii (default: this robot's); ``rng`` (a Generator
        or a seed) drives the navigator's sampling."""
        self.name = name
        self.kind = kind
        self.field = field
        self.command_latency = float(config.command_latency)
        tc = tracker_config or TrackerConfig(
            position_noise=max(config.position_noise, 1e-4),
            angle_noise=max(config.angle_noise, 1e-3),
        )
        self.tracker = Tracker(name, kind, self.command_latency, tc)
        generator = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
        self.navigator = Navigator(field, kind.radius, generator, errt_config)
        mc = motion_config or MotionConfig(lookahead=1.2 * config.frame_dt)
        self.motion = MotionController(MotionLimits.of(kind), mc)
        self.radii = dict(radii or {})
        self.target: np.ndarray | None = None
        self.heading: float | None = None
        self._hold_heading: float | None = None  # omni: the heading kept while driving
        self.obstacles = np.zeros((0, 3))
        self.plan: Plan | None = None
        self.predicted: np.ndarray | None = None
        self.command = np.zeros(3)
        self._zero_wheels = np.zeros(kind.n_wheels)

    # -- what the caller sets ------------------------------------------------------------

    def set_target(
        self, xy: Sequence[float] | np.ndarray | None, heading: float | None = None
    ) -> None:
        """Drive to ``xy`` (field frame, m), optionally arriving facing ``heading`` (rad);
        None stops the robot. A target outside the field, or not finite, is a ValueError."""
        if xy is None:
            self.target, self.heading, self._hold_heading = None, None, None
            return
        target = np.asarray(xy, dtype=float)
        if target.shape != (2,) or not np.isfinite(target).all():
            raise ValueError(f"target must be two finite numbers (m), got {xy!r}")
        if not self.field.contains(target):
            raise ValueError(
                f"target {target.tolist()} lies outside the field "
                f"(|x| <= {self.field.half_length}, |y| <= {self.field.half_width})"
            )
        if heading is not None and not math.isfinite(heading):
            raise ValueError(f"heading must be finite, got {heading!r}")
        self.target, self.heading = target, heading
        self._hold_heading = None

    def set_obstacles(self, circles: np.ndarray | Sequence[Sequence[float]]) -> None:
        """Extra circular obstacles ``[x, y, radius]`` (m) to avoid besides the other robots."""
        c = np.asarray(circles, dtype=float).reshape(-1, 3)
        if not np.isfinite(c).all() or np.any(c[:, 2] < 0):
            raise ValueError(f"obstacles must be finite [x, y, radius>=0] rows, got {circles!r}")
        self.obstacles = c

    # -- the frame -----------------------------------------------------------------------

    def step(self, observations: Sequence[ObservationLike], time: float) -> np.ndarray:
        """Wheel speeds (rad/s) to send at ``time`` (s), given the frames that arrived."""
        if not math.isfinite(time):
            raise ValueError(f"time must be finite, got {time!r}")
        for observation in observations:
            self.tracker.observe(observation)
        if not self.tracker.has(self.name):
            return self._send(time, self._zero_wheels, np.zeros(3))
        land = time + self.command_latency
        own = self.tracker.predict_own(land).state
        self.predicted = own
        if self.target is None:
            self.plan = None
            body = self.motion.command(own, own[:2], heading=own[2])
            return self._send(time, wheel_command(self.kind, body), body)
        plan = self.navigator.plan(own[:2], self.target, self.obstacle_circles(land))
        self.plan = plan
        waypoint, through, final = self._leg(plan)
        if self._hold_heading is None:
            self._hold_heading = float(own[2])
        heading = self.heading if final and self.heading is not None else self._hold_heading
        if not self.motion.limits.holonomic:
            heading = self.heading if final else None
        body = self.motion.command(own, waypoint, through, heading=heading, final=final)
        return self._send(time, wheel_command(self.kind, body), body)

    def obstacle_circles(self, time: float) -> np.ndarray:
        """Other robots as tracked, extrapolated to ``time``, plus the extra circles."""
        rows = [
            (
                *self.tracker.extrapolate(other, time).state[:2],
                self.radii.get(other, self.kind.radius),
            )
            for other in self.tracker.opponents
        ]
        if not rows:
            return self.obstacles
        return np.vstack([np.array(rows), self.obstacles])

    def estimate(self, name: str) -> Estimate:
        """Latent estimate of any robot (the own one's filtered state, at its capture time)."""
        return self.tracker.estimate(name)

    # -- internals -----------------------------------------------------------------------

    def _leg(self, plan: Plan) -> tuple[np.ndarray, np.ndarray | None, bool]:
        """Next waypoint, the velocity to pass it with, and whether it ends the path.

        Passing speed: what still allows stopping at the end of the path, reduced by the
        turn the path takes at the waypoint.
        """
        path = plan.path
        if len(path) <= 2:
            return path[-1], None, plan.reached
        waypoint = path[1]
        out = path[2] - waypoint
        out_len = float(np.hypot(*out))
        incoming = waypoint - path[0]
        in_len = float(np.hypot(*incoming))
        if out_len < 1e-9:
            return waypoint, None, False
        remaining = out_len + float(np.sum(np.hypot(*np.diff(path[2:], axis=0).T)))
        limits = self.motion.limits
        speed = min(limits.speed, math.sqrt(2 * limits.acceleration * remaining))
        if in_len > 1e-9:
            cos_turn = float(np.dot(incoming, out)) / (in_len * out_len)
            speed *= max(0.0, cos_turn) * 0.5 + 0.1 if cos_turn < 0.95 else 1.0
        return waypoint, out / out_len * speed, False

    def _send(self, time: float, wheels: np.ndarray, body: np.ndarray) -> np.ndarray:
        executed = self.kind.wheels_to_body(wheels) if np.any(body) else np.zeros(3)
        self.command = executed
        self.tracker.record_command(time, executed)
        return wheels
