"""Two learners' trials run in the match's compiled decision loop
(:mod:`keepout.task.decision_loop`): every stop it makes for Python, answered, must leave
the trials, the learners and the views as the objects' path leaves them, to the bit."""

from __future__ import annotations

import warnings
from collections import Counter

import numpy as np
import pytest

import keepout.learning.grawolf as grawolf_module
import keepout.task.decision_loop as loop_module
import keepout.task.trial as trial_module
from keepout.learning import GibbsPolicy, GraWoLF
from keepout.task.config import KeepoutConfig
from keepout.task.decision_loop import STOPS, DecisionLoop
from keepout.task.players import make_player
from keepout.task.trial import ATTACKER, DEFENDER, SIDES, KeepoutMatch

TRIALS = 3


def _bits(array: np.ndarray | None) -> bytes | None:
    return None if array is None else array.tobytes()


def _player(spec: str, side: str, config: KeepoutConfig) -> object:
    """A learner (``wolf``), or a frozen policy of seeded random logits (``frozen``)."""
    if spec == "frozen":
        theta = np.random.default_rng(len(side)).normal(0.0, 0.5, config.table_size)
        return GibbsPolicy(theta, epsilon=0.2)
    return make_player(spec, side, config)


def _played(loop: bool, shrink: float, specs: tuple[str, str] = ("wolf", "wolf"),
            ) -> tuple[list, Counter]:
    """``TRIALS`` trials of the players ``specs`` (:func:`_player`), through the loop or
    the objects' methods (decisions and frames), with each navigator's reach shrunk by
    ``shrink`` m (targets clamped); returns what each trial left and the loop's stops by
    name."""
    match = KeepoutMatch(KeepoutConfig())
    if not loop:
        match._compiled_decisions, match.engine._objects_only = False, True
    for agent in match.agents.values():
        agent.navigator.bounds[:] += np.array([shrink, -shrink, shrink, -shrink])
    players = {side: _player(spec, side, match.config)
               for side, spec in zip(SIDES, specs, strict=True)}
    stops: Counter = Counter()
    answer, begin, trials = match._loop._answer, match.begin, []

    def counted(trial, i, reason, block):  # noqa: ANN001
        stops[STOPS[reason]] += 1
        return answer(trial, i, reason, block)

    def kept(seed):  # noqa: ANN001
        trials.append(begin(seed))
        return trials[-1]

    match._loop._answer, match.begin = counted, kept
    out = []
    for k in range(TRIALS):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # the clamped targets' warnings
            result = match.run_trial(players, [6, k])
        views = [(v.action, v.decisions, v.entropies, _bits(v.target), _bits(v.probabilities),
                  _bits(v.tiles), _bits(v.state), _bits(v.points), _bits(v.inputs),
                  _bits(v.attacker))
                 for v in (trials[-1].views[side] for side in SIDES)]
        learners = [(p.fingerprint(), p.updates, p.winning_updates, p.log_keep, p.pending,
                     p.last_update, p._trace_len, p.table.tobytes())
                    if isinstance(p, GraWoLF) else
                    (p.last_decision.action, p.last_decision.probabilities.tobytes(),
                     p.last_decision.entropy, p.last_decision.explored)
                    for p in (players[side] for side in SIDES)]
        agents = [(_bits(a.target), a.heading, a.plan is None, a.goal.tobytes(),
                   a.command.tobytes())  # (not the commands in flight: the objects' path
                  # keeps one more at the end than compiled frames do, loop or not)
                  for a in (match.agents[side] for side in SIDES)]
        out.append((result, match.world.true_poses().tobytes(), views, learners, agents,
                    match.engine.record.array.tobytes()))
    return out, stops


@pytest.mark.parametrize("stop, patches, shrink", [
    ("uniforms", {(trial_module, "_UNIFORM_BLOCK"): 2}, 0.0),
    ("flush", {(loop_module, "_ENTROPY_CAPACITY"): 2}, 0.0),
    ("trace", {(grawolf_module, "_TRACE_CAPACITY"): 16}, 0.0),
    ("aim", {}, 0.5),
])
def test_the_loops_stops_leave_what_the_objects_path_leaves(stop, patches, shrink,
                                                            monkeypatch):
    for (module, name), value in patches.items():
        monkeypatch.setattr(module, name, value)
    looped, stops = _played(True, shrink)
    assert stops[stop] > 0, f"the trials should stop the loop for {stop!r}: {stops}"
    reference, _ = _played(False, shrink)
    for k, (got, expected) in enumerate(zip(looped, reference, strict=True)):
        assert got == expected, f"trial {k} differs"


@pytest.mark.parametrize("specs", [("wolf", "frozen"), ("frozen", "wolf"), ("frozen", "frozen")])
def test_frozen_policies_play_in_the_loop_as_through_the_objects(specs, monkeypatch):
    monkeypatch.setattr(trial_module, "_UNIFORM_BLOCK", 4)  # blocks end within trials
    looped, stops = _played(True, 0.0, specs)
    assert stops["uniforms"] > 0
    reference, _ = _played(False, 0.0, specs)
    for k, (got, expected) in enumerate(zip(looped, reference, strict=True)):
        assert got == expected, f"trial {k} differs"


def test_the_loop_takes_only_two_distinct_learners_of_its_own_kind():
    from oracles.grawolf import NumpyGraWoLF

    match = KeepoutMatch(KeepoutConfig())
    learner = make_player("wolf", ATTACKER, match.config)
    other = make_player("wolf", DEFENDER, match.config)
    assert DecisionLoop.takes(match, {ATTACKER: learner, DEFENDER: other}, None)
    assert not DecisionLoop.takes(match, {ATTACKER: learner, DEFENDER: other}, print)
    assert not DecisionLoop.takes(match, {ATTACKER: learner, DEFENDER: learner}, None)
    numpy_learner = NumpyGraWoLF(other.config)
    assert not DecisionLoop.takes(match, {ATTACKER: learner, DEFENDER: numpy_learner}, None)
    frozen = learner.frozen()
    assert DecisionLoop.takes(match, {ATTACKER: frozen, DEFENDER: other}, None)
    assert DecisionLoop.takes(match, {ATTACKER: frozen, DEFENDER: other.frozen()}, None)
    assert not DecisionLoop.takes(match, {ATTACKER: frozen, DEFENDER: frozen}, None)
    short = GibbsPolicy(np.zeros(match.config.table_size - 1))  # indices past its end
    assert not DecisionLoop.takes(match, {ATTACKER: short, DEFENDER: other}, None)
    match._compiled_decisions = False
    assert not DecisionLoop.takes(match, {ATTACKER: learner, DEFENDER: other}, None)
