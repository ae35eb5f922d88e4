"""Rerun recordings of keepout trials: what happened, and what each side believed.

A recording shows, frame by frame, the true poses beside each agent's own view -- its robot
predicted to when its next command lands, the opponent's latent estimate (seen a latency
late) and its extrapolation -- so the partial observability of §6.1.2 can be watched. Each
side's ERRT tree and path, its seven action points, chosen point, navigation target and
action probabilities are logged with it; the field and the keepout circle are static. Each
robot (and the ball, in a world that has one) draws its trail: its true path through the
trial so far (:class:`Trails`). The decision scalars -- each side's action, the chosen
action's probability and the policy's entropy -- are plotted over time in the blueprint's
time-series views.

Timelines: ``sim_time`` (a duration, s) runs on across the trials of a file, so trials never
overlap on it; ``trial`` (a sequence) numbers them. Entity paths are the module's constants.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from keepout.learning.policy import Learner as Player
from keepout.sim import World
from keepout.task.rules import Outcome
from keepout.task.trial import ATTACKER, DEFENDER, SIDES, KeepoutMatch, Trial, TrialResult

APPLICATION_ID = "keepout"
FIELD_OUTLINE = "field/outline"
KEEPOUT_CIRCLE = "field/keepout_circle"
OUTCOME = "outcome"
COLORS = {ATTACKER: (230, 80, 60), DEFENDER: (60, 120, 230)}
FIELD_COLOR = (200, 200, 200)
BALL = "ball"
BALL_COLOR = (255, 150, 30)
_TREE_COLOR = (150, 150, 150)
#: How much of its path a trail shows, s: a default trial's whole length.
TRAIL_SECONDS = 10.0
#: The decision scalars of each side's view: leaf, series name, what it plots.
DECISION_SCALARS = (
    ("action", "action", "the chosen action point (0 .. n_actions - 1)"),
    ("chosen_probability", "P(chosen)", "the policy's probability of the chosen action"),
    ("entropy", "entropy", "the policy's entropy at the decision, nats"),
)


def true_path(side: str) -> str:
    """Entity of ``side``'s true pose (body outline; ``/heading`` its facing)."""
    return f"world/{side}"


def view_path(side: str) -> str:
    """Root of ``side``'s own view: ``own_predicted``, ``opponent_latent``,
    ``opponent_extrapolated``, ``action_points``, ``chosen``, ``target``,
    ``probabilities``, ``action``."""
    return f"{side}_view"


def trail_path(name: str) -> str:
    """Entity of the trail of robot ``name`` or of :data:`BALL`."""
    return f"world/{name}/trail"


def plan_path(side: str) -> str:
    """Root of ``side``'s ERRT plan: ``path`` and ``tree``."""
    return f"{side}_plan"


def _other(side: str) -> str:
    return DEFENDER if side == ATTACKER else ATTACKER


def _disc(centre: np.ndarray, radius: float, color: tuple[int, int, int],
          label: str) -> rr.Ellipses2D:
    return rr.Ellipses2D(centers=[centre], half_sizes=[[radius, radius]], colors=[color],
                         labels=[label])


def scalar_path(side: str, leaf: str) -> str:
    """Entity of one of ``side``'s :data:`DECISION_SCALARS`."""
    return f"{view_path(side)}/{leaf}"


def blueprint() -> rrb.Blueprint:
    """The field with everything spatial on it; each side's probabilities; the decision
    scalars over time (actions in one plot; probability and entropy in another); the trial
    log."""
    actions = [f"/{scalar_path(s, 'action')}" for s in SIDES]
    policy = [f"/{scalar_path(s, leaf)}" for s in SIDES
              for leaf in ("chosen_probability", "entropy")]
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial2DView(origin="/", name="field"),
            rrb.Vertical(
                *(rrb.BarChartView(origin=f"{view_path(s)}/probabilities",
                                   name=f"{s} probabilities") for s in SIDES),
                rrb.TimeSeriesView(origin="/", contents=actions, name="actions"),
                rrb.TimeSeriesView(origin="/", contents=policy,
                                   name="P(chosen) and entropy (nats)"),
                rrb.TextLogView(origin=OUTCOME, name="trials"),
            ),
            column_shares=[3, 1],
        ),
        collapse_panels=True,
    )


class Trails:
    """Each robot's and the ball's true path over the last ``seconds`` (one line strip per
    body, logged every frame), so a recording shows where the robots went, not only where
    they are. :meth:`clear` starts new trails (a new trial)."""

    def __init__(self, recording: rr.RecordingStream, world: World,
                 seconds: float = TRAIL_SECONDS) -> None:
        self.recording = recording
        frames = max(2, round(seconds / world.frame_dt) + 1)
        names = [*world.robot_names, *([BALL] if world.has_ball else [])]
        self._points: dict[str, deque] = {name: deque(maxlen=frames) for name in names}

    def clear(self) -> None:
        for name, points in self._points.items():
            points.clear()
            self.recording.log(trail_path(name), rr.Clear(recursive=False))

    def log(self, world: World) -> None:
        """Add the bodies' true positions now, and log the trails (from two points on)."""
        for name, pose in zip(world.robot_names, world.true_poses(), strict=True):
            self._add(name, pose[:2], COLORS.get(name, FIELD_COLOR))
        if world.has_ball:
            self._add(BALL, world.true_ball(), BALL_COLOR)

    def _add(self, name: str, xy: np.ndarray, color: tuple[int, int, int]) -> None:
        points = self._points[name]
        points.append(np.array(xy, dtype=float))
        if len(points) >= 2:
            self.recording.log(trail_path(name), rr.LineStrips2D(
                [np.array(points)], colors=[(*color, 160)], radii=[0.004]))


class TrialLogger:
    """Logs trials into a recording: the static field once; per trial :meth:`start`, one
    call per frame (a ``run_trial`` frame hook) and :meth:`end` with the result."""

    def __init__(self, recording: rr.RecordingStream, match: KeepoutMatch) -> None:
        self.recording = recording
        self.match = match
        self.trial_index = -1
        self._offset = 0.0  # sim_time at the start of the current trial, s
        field = match.world.field
        recording.log(FIELD_OUTLINE, rr.Boxes2D(
            centers=[[0.0, 0.0]], half_sizes=[[field.half_length, field.half_width]],
            colors=[FIELD_COLOR]), static=True)
        radius = match.config.circle_radius
        recording.log(KEEPOUT_CIRCLE, _disc(np.zeros(2), radius, FIELD_COLOR, "keepout circle"),
                      static=True)
        for side in SIDES:
            for leaf, name, _ in DECISION_SCALARS:
                recording.log(scalar_path(side, leaf), rr.SeriesLines(
                    colors=[COLORS[side]], names=[f"{side} {name}"]), static=True)
        self.trails = Trails(recording, match.world)

    def _set_time(self, trial_time: float) -> None:
        self.recording.set_time("trial", sequence=self.trial_index)
        self.recording.set_time("sim_time", duration=self._offset + trial_time)

    def start(self, seed: int | list[int]) -> None:
        """Open the next trial at its time zero: clear what the previous one left."""
        self.trial_index += 1
        self._set_time(0.0)
        for side in SIDES:
            self.recording.log(view_path(side), rr.Clear(recursive=True))
            self.recording.log(plan_path(side), rr.Clear(recursive=True))
        self.trails.clear()
        self.recording.log(OUTCOME, rr.TextLog(f"trial {self.trial_index} begins: seed {seed}",
                                               level=rr.TextLogLevel.DEBUG))

    def __call__(self, trial: Trial) -> None:
        """Log one frame (after :meth:`Trial.advance`)."""
        self._set_time(trial.time)
        poses = trial.world.true_poses()
        for side, pose in zip(SIDES, poses, strict=True):
            self._log_true(side, pose, trial.world.kind(side).radius)
            self._log_view(trial, side)
            self._log_plan(trial, side)
        self.trails.log(trial.world)

    def end(self, result: TrialResult) -> None:
        """Log the trial's outcome and move ``sim_time`` a frame past it, so the next
        trial's start does not share a time with this one's end."""
        level = rr.TextLogLevel.INFO if result.outcome is Outcome.SCORED else rr.TextLogLevel.WARN
        self.recording.log(OUTCOME, rr.TextLog(outcome_text(self.trial_index, result),
                                               level=level))
        self._offset += result.duration + self.match.world.frame_dt

    def _log_true(self, side: str, pose: np.ndarray, radius: float) -> None:
        rec, path = self.recording, true_path(side)
        xy = pose[:2]
        rec.log(path, _disc(xy, radius, COLORS[side], side))
        tip = xy + radius * np.array([np.cos(pose[2]), np.sin(pose[2])])
        rec.log(f"{path}/heading", rr.LineStrips2D([[xy, tip]], colors=[COLORS[side]]))

    def _log_view(self, trial: Trial, side: str) -> None:
        rec, root = self.recording, view_path(side)
        agent, view = trial.agents[side], trial.views[side]
        tracker, other, color = agent.tracker, _other(side), COLORS[side]
        radius = trial.world.kind(side).radius
        if agent.predicted is not None:
            rec.log(f"{root}/own_predicted", rr.Points2D(
                [agent.predicted[:2]], radii=[radius], colors=[(*color, 90)],
                labels=[f"{side}: own, predicted"]))
        if tracker.has(other):
            latent = tracker.estimate(other)
            land = trial.time + agent.command_latency
            rec.log(f"{root}/opponent_latent", rr.Points2D(
                [latent.position[:2]], radii=[trial.world.kind(other).radius],
                colors=[(*COLORS[other], 90)], labels=[f"{side}: {other}, latent"]))
            rec.log(f"{root}/opponent_extrapolated", rr.Points2D(
                [tracker.extrapolate(other, land).position[:2]], radii=[0.02],
                colors=[COLORS[other]]))
        if view.points is not None:
            rec.log(f"{root}/action_points", rr.Points2D(
                view.points, radii=[0.015], colors=[color],
                labels=[str(a) for a in range(len(view.points))]))
        if view.action is not None:
            rec.log(f"{root}/chosen", rr.Points2D([view.points[view.action]], radii=[0.035],
                                                   colors=[color], labels=[str(view.action)]))
            rec.log(f"{root}/target", rr.LineStrips2D(
                [_cross(view.target, 0.04)], colors=[color], labels=[f"{side} target"]))
            rec.log(scalar_path(side, "action"), rr.Scalars([float(view.action)]))
            rec.log(scalar_path(side, "entropy"), rr.Scalars([view.entropies[-1]]))
        if view.probabilities is not None:
            rec.log(f"{root}/probabilities", rr.BarChart(np.asarray(view.probabilities),
                                                         color=color))
            if view.action is not None:
                rec.log(scalar_path(side, "chosen_probability"),
                        rr.Scalars([float(view.probabilities[view.action])]))

    def _log_plan(self, trial: Trial, side: str) -> None:
        rec, root, plan = self.recording, plan_path(side), trial.agents[side].plan
        if plan is None:
            rec.log(root, rr.Clear(recursive=True))
            return
        rec.log(f"{root}/path", rr.LineStrips2D([plan.path], colors=[COLORS[side]]))
        rec.log(f"{root}/tree", rr.LineStrips2D(tree_segments(plan.nodes, plan.parents),
                                                colors=[_TREE_COLOR], radii=[0.002]))


def _cross(centre: np.ndarray, size: float) -> np.ndarray:
    """An X mark as one strip through ``centre``, m."""
    d = size / 2
    return centre + np.array([[-d, -d], [d, d], [0, 0], [-d, d], [d, -d]])


def tree_segments(nodes: np.ndarray, parents: np.ndarray) -> np.ndarray:
    """(k, 2, 2) edges child -> parent of an ERRT tree (the root's parent is negative)."""
    children = np.flatnonzero(np.asarray(parents) >= 0)
    if children.size == 0:
        return np.zeros((0, 2, 2))
    return np.stack([nodes[children], nodes[parents[children]]], axis=1)


def outcome_text(index: int, result: TrialResult) -> str:
    """The line logged at the end of a trial (tests and tools parse its start)."""
    return (f"trial {index}: {result.outcome.value} after {result.duration:.2f} s, "
            f"attacker discounted reward {result.attacker_return:.3f}")


def check_output_path(path: str | Path) -> Path:
    """An ``.rrd`` path whose folder exists, else a ValueError saying what is wrong."""
    out = Path(path)
    if out.suffix != ".rrd":
        raise ValueError(f"recording path must end in .rrd, got {str(path)!r}")
    if out.is_dir():
        raise ValueError(f"recording path {str(path)!r} is a folder")
    if not out.parent.is_dir():
        raise ValueError(f"folder {str(out.parent)!r} for the recording does not exist")
    return out


def record(
    match: KeepoutMatch,
    players: dict[str, Player],
    trials: int,
    seed: int,
    path: str | Path,
    on_trial: Callable[[int, TrialResult], None] | None = None,
) -> list[TrialResult]:
    """Play ``trials`` trials (trial ``k`` seeded by ``[seed, k]``, as in ``evaluate``) and
    write them to the ``.rrd`` file ``path``; returns their results. ``on_trial(k, result)``
    follows each trial (progress)."""
    if trials < 1:
        raise ValueError(f"trials must be at least 1, got {trials}")
    if set(players) != set(SIDES):
        raise ValueError(f"need players for {', '.join(SIDES)}, got {', '.join(players)}")
    out = check_output_path(path)
    recording = rr.RecordingStream(APPLICATION_ID)
    recording.save(out, default_blueprint=blueprint())
    logger = TrialLogger(recording, match)
    results = []
    try:
        for k in range(trials):
            logger.start([seed, k])
            results.append(match.run_trial(players, [seed, k], on_frame=logger))
            logger.end(results[-1])
            if on_trial is not None:
                on_trial(k, results[-1])
    finally:
        recording.flush()
        recording.disconnect()
    return results
