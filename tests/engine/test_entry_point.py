"""The engine's and the keepout decisions' compiled calls go through entry points
(:func:`keepout.compiled.entry_point`), skipping numba's per-call typing; the engine's bundle
is checked in full only when an array in it may have been replaced."""

from __future__ import annotations

import numba
import numpy as np

from keepout.compiled import entry_point, numba_type
from keepout.task.players import make_player
from keepout.task.trial import SIDES, KeepoutMatch


@numba.njit(cache=True)
def _scaled_sum(values: np.ndarray, factor: float) -> float:
    return float(values.sum()) * factor


def test_an_entry_point_computes_what_the_dispatcher_does():
    values = np.arange(5.0)
    entry = entry_point(_scaled_sum, values, 2.0)
    assert entry(values, 2.0) == _scaled_sum(values, 2.0) == 20.0
    assert entry(np.ones(3), 0.5) == 1.5  # other values of the same types


def _match_after(trials: int) -> tuple[KeepoutMatch, dict]:
    match = KeepoutMatch()
    players = {side: make_player("wolf", side, match.config) for side in SIDES}
    for k in range(trials):
        match.run_trial(players, [3, k])
    return match, players


def test_the_engine_resolves_its_entry_points_once_for_many_trials(monkeypatch):
    from keepout.task.decision_loop import DecisionLoop

    monkeypatch.setattr(DecisionLoop, "takes", staticmethod(lambda *_: False))  # decide apart
    match, players = _match_after(2)
    engine = match.engine
    run, decisions = engine._run, dict(match._decisions)
    assert run is not None and set(decisions) == set(SIDES)
    match.run_trial(players, [3, 2])
    assert engine._run[1] is run[1], "a new episode's bundle has the same type"
    assert all(match._decisions[s][1] is decisions[s][1] for s in SIDES)
    assert engine._run[0] is numba_type(engine._bundle[0])


def test_the_trial_loop_resolves_its_entry_point_once_for_many_trials():
    match, players = _match_after(2)
    loop = match._loop
    run, sides = loop._run, [side.bundle for side in loop._sides]
    assert run is not None and all(side is not None for side in sides)
    assert match.engine._run is None, "two learners' trials run in the loop's calls"
    match.run_trial(players, [3, 2])
    assert loop._run[1] is run[1], "a new trial's bundles have the same types"
    assert all(side.bundle is held for side, held in zip(loop._sides, sides, strict=True)), (
        "and are kept")


def test_obstacles_set_between_compiled_calls_reach_the_compiled_frames():
    match, players = _match_after(1)
    engine = match.engine
    trial = match.begin([3, 9])
    for player in players.values():
        player.begin_episode()
    while not engine._compiled:  # the first frames run through the objects
        trial.sense()
        trial.run_frames(1)
    trial.run_frames(1)
    held = engine._bundle[0]
    trial.run_frames(1)
    assert engine._bundle[0] is held, "nothing was replaced: the bundle is kept"
    attacker = engine.controllers[0]
    before = attacker.frame_arrays()
    assert engine._held[0][1] is before  # the robot's entry was built from its bundle
    attacker.set_obstacles([[0.0, 0.0, 0.1]])
    trial.run_frames(1)
    after = attacker.frame_arrays()
    assert after is not before and engine._held[0][1] is after, (
        "obstacles set between two compiled calls must reach the compiled frames")
