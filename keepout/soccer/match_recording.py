"""A rerun recording of a soccer match: the field and goals once; per frame every robot's true
pose with its tactic as text, the ball's true position, and the ball as each team's first
robot tracks it; both ball paths as trails.

A match of plays (:class:`~keepout.soccer.match_plays.PlayMatch`, :class:`PlayLogger`) adds,
per frame, each robot's role and tactic (``roles/<robot>``: "role 1: shoot [running]",
"opportunistic shot", "no role"), each team's play and its step (``plays/<team>``), every
play's result as it ends (``plays/<team>/results``, a text log) and, at the end of a trial
(:func:`record_play_trial`), the trial's outcome (``trial/result``)."""

from __future__ import annotations

from collections import deque
from pathlib import Path

import numpy as np
import rerun as rr

from keepout.soccer.match import Match
from keepout.soccer.match_plays import PlayMatch, run_trial, trial_match
from keepout.soccer.play import Play
from keepout.task.recording import check_output_path

HOME_COLOR, AWAY_COLOR = (60, 120, 230), (230, 200, 40)
BALL_COLOR, TRACKED_COLOR = (255, 150, 30), (255, 60, 200)
TRAIL_FRAMES = 90


class MatchLogger:
    """Logs a :class:`Match` into a recording stream, one call per frame."""

    def __init__(self, recording: rr.RecordingStream, match: Match) -> None:
        self.recording, self.match = recording, match
        preset = match.world.preset
        hl, hw = preset.half_length, preset.half_width
        recording.log("field/outline", rr.Boxes2D(centers=[[0, 0]], half_sizes=[[hl, hw]],
                                                  colors=[(200, 200, 200)]), static=True)
        for name, side in (("west", -1), ("east", 1)):
            recording.log(f"field/goal_{name}", rr.Boxes2D(
                centers=[[side * (hl + preset.goal_depth / 2), 0]],
                half_sizes=[[preset.goal_depth / 2, preset.goal_width / 2]],
                colors=[HOME_COLOR if side < 0 else AWAY_COLOR]), static=True)
        self.true_trail: deque = deque(maxlen=TRAIL_FRAMES)
        self.tracked_trail: deque = deque(maxlen=TRAIL_FRAMES)

    def __call__(self, match: Match) -> None:
        rec, world = self.recording, match.world
        rec.set_time("sim_time", duration=world.time)
        poses = world.true_poses()
        for i, name in enumerate(world.robot_names):
            color = HOME_COLOR if i < world.n_home else AWAY_COLOR
            pose = poses[i]
            label = f"{name}: {self.label(i)}"
            rec.log(f"robots/{name}", rr.Ellipses2D(
                centers=[pose[:2]], half_sizes=[[world.radii[i]] * 2], colors=[color],
                labels=[label]))
            rec.log(f"robots/{name}/heading", rr.Arrows2D(
                origins=[pose[:2]], vectors=[[0.12 * np.cos(pose[2]), 0.12 * np.sin(pose[2])]],
                colors=[color]))
        ball = world.true_ball()
        rec.log("ball/true", rr.Points2D([ball], radii=[0.0215], colors=[BALL_COLOR]))
        self.true_trail.append(ball)
        rec.log("ball/true_path", rr.LineStrips2D([np.array(self.true_trail)],
                                                  colors=[BALL_COLOR]))
        tracked = match.engine.ball(0, world.time)  # the first robot's filter of the ball
        if tracked is not None:
            xy = tracked[:2]
            rec.log("ball/tracked", rr.Points2D([xy], radii=[0.015], colors=[TRACKED_COLOR]))
            self.tracked_trail.append(xy.copy())
            rec.log("ball/tracked_path", rr.LineStrips2D([np.array(self.tracked_trail)],
                                                         colors=[TRACKED_COLOR]))
        rec.log("score", rr.TextDocument(f"{match.result.home} - {match.result.away}"))

    def label(self, i: int) -> str:
        """Robot ``i``'s tactic and its status, as its label shows them."""
        return f"{self.match.tactics[i].text()} [{self.match.statuses[i].value}]"


class PlayLogger(MatchLogger):
    """Logs a :class:`~keepout.soccer.match_plays.PlayMatch`: what :class:`MatchLogger`
    does, with each robot's role and tactic from its team's last decision, the teams'
    plays and the plays' results (entities in the module docstring)."""

    def __init__(self, recording: rr.RecordingStream, match: PlayMatch) -> None:
        super().__init__(recording, match)
        self.logged_results = 0

    def label(self, i: int) -> str:
        match = self.match
        k, robot = (0, i) if i < match.world.n_home else (1, i - match.world.n_home)
        decision = match.decisions[k]
        if decision is None:
            return "waiting to see"
        roles = {r: n for n, r in decision.roles.items()}
        status = decision.statuses.get(robot)
        state = f" [{status.value}]" if status is not None else ""
        if robot == decision.opportunist:
            return "opportunistic shot" + state
        if robot not in roles:
            return "no role"
        return f"role {roles[robot]}: {decision.tactics.get(robot, '?')}" + state

    def __call__(self, match: PlayMatch) -> None:
        super().__call__(match)
        rec, world = self.recording, match.world
        for i, name in enumerate(world.robot_names):
            rec.log(f"roles/{name}", rr.TextDocument(self.label(i)))
        for k, team in enumerate(("home", "away")):
            decision = match.decisions[k]
            if decision is not None:
                rec.log(f"plays/{team}", rr.TextDocument(
                    f"{decision.play}: step {decision.step + 1}"))
        for time, team, play, result, reason in match.results[self.logged_results:]:
            rec.log(f"plays/{team}/results", rr.TextLog(
                f"{play}: {result.value} ({reason}) at {time:.2f} s"))
        self.logged_results = len(match.results)


def record_match(match: Match, path: str | Path):
    """Play ``match`` to the end, writing the ``.rrd`` file ``path``; its result."""
    out = check_output_path(path)
    recording = rr.RecordingStream("keepout-soccer")
    recording.save(out)
    logger = MatchLogger(recording, match)
    try:
        return match.play(on_frame=logger)
    finally:
        recording.flush()
        recording.disconnect()


def record_play_trial(offence: Play, defence: Play, path: str | Path, *, seed: int = 0,
                      time_limit: float = 20.0) -> bool:
    """One evaluation trial (:func:`~keepout.soccer.match_plays.trial_match`, its generator
    seeded with ``seed``) written to the ``.rrd`` file ``path``; True when the offense
    scored."""
    out = check_output_path(path)
    match = trial_match(offence, defence, np.random.default_rng(seed), time_limit)
    recording = rr.RecordingStream("keepout-soccer")
    recording.save(out)
    logger = PlayLogger(recording, match)
    try:
        scored = run_trial(match, on_frame=logger)
        outcome = (f"{offence.name} v {defence.name}: "
                   + (f"goal at {match.world.time:.2f} s: success" if scored else
                      f"no goal for the offense in {time_limit:g} s: failure"))
        recording.log("trial/result", rr.TextDocument(outcome))
        return scored
    finally:
        recording.flush()
        recording.disconnect()


__all__ = ["MatchLogger", "PlayLogger", "record_match", "record_play_trial"]
