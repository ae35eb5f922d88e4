"""Keepout trials on the full stack: determinism, separate views, decisions."""

import numpy as np
import pytest

from keepout.learning import UniformPolicy
from keepout.sim import WorldConfig
from keepout.task.config import KeepoutConfig
from keepout.task.players import make_learner, make_player
from keepout.task.trial import ATTACKER, DEFENDER, KeepoutMatch, start_poses


def random_players():
    return {ATTACKER: UniformPolicy(), DEFENDER: UniformPolicy()}


def test_start_poses_put_the_defender_half_way():
    poses = start_poses(0.7, KeepoutConfig())
    attacker, defender = np.array(poses[ATTACKER][:2]), np.array(poses[DEFENDER][:2])
    assert np.hypot(*attacker) == np.float64(1.0) or abs(np.hypot(*attacker) - 1.0) < 1e-12
    assert np.allclose(defender, attacker / 2)


def test_same_seed_same_trial_other_seed_other_trial():
    match = KeepoutMatch()
    first = match.run_trial(random_players(), [5, 0])
    first_pose = match.world.true_poses().copy()
    second = match.run_trial(random_players(), [5, 0])
    assert first == second
    assert np.array_equal(first_pose, match.world.true_poses())
    other = match.run_trial(random_players(), [5, 1])
    assert other != first


def test_each_side_sees_the_world_through_its_own_tracker():
    """The attacker's view of itself is predicted to when its next command lands (one
    command latency, here one frame, ahead); the defender's view of the attacker is only
    extrapolated from a latent estimate. So the two views differ, and the attacker's own is
    nearer the truth one frame later."""
    match = KeepoutMatch()
    assert abs(match.world.config.command_latency - match.world.frame_dt) < 1e-3
    trial = match.begin([1, 2])
    gaps, own_errors, other_errors = [], [], []
    while trial.outcome is None and trial.time < 2.0:
        trial.sense()
        for side in (ATTACKER, DEFENDER):
            if trial.decision_due(side):
                trial.state(side)
                trial.decision_taken(side)
                trial.choose(side, 0 if side == ATTACKER else 3)
        measure = trial.time > 0.5
        if measure:
            by_attacker = trial.view(ATTACKER)[0][:2]
            by_defender = trial.view(DEFENDER)[0][:2]
            gaps.append(np.hypot(*(by_attacker - by_defender)))
        trial.advance()
        if measure:
            truth = trial.world.true_pose(ATTACKER)[:2]
            own_errors.append(np.hypot(*(by_attacker - truth)))
            other_errors.append(np.hypot(*(by_defender - truth)))
    assert max(gaps) > 0.01
    assert np.mean(own_errors) < np.mean(other_errors)


def test_compiled_decision_tiles_match_state_and_tile_coding():
    """The fused call gives the reference's state, points, inputs and tiles exactly, and
    says "unchanged" exactly when the tiles equal the side's last ones."""
    match = KeepoutMatch()
    trial = match.begin([3, 1])
    compared = 0
    while trial.outcome is None and trial.time < 3.0:
        trial.sense()
        for side in (ATTACKER, DEFENDER):
            if not trial.decision_due(side):
                continue
            view = trial.views[side]
            previous = view.tiles
            tiles, unchanged = trial.decision_tiles(side)
            fused = view.state.copy(), view.points.copy(), view.inputs.copy(), view.attacker
            state = trial.state(side)
            for got, expected in zip(fused, (state, view.points, view.inputs, view.attacker),
                                     strict=True):
                assert np.array_equal(got, expected)
            assert np.array_equal(tiles, match.coder.tiles(view.inputs))
            assert unchanged == (previous is not None and np.array_equal(tiles, previous))
            compared += 1
            trial.decision_taken(side)
            if not unchanged:
                view.tiles = tiles
                assert trial.decision_tiles(side)[1]  # asked again at once: unchanged
                trial.choose(side, 1 if side == ATTACKER else 5)
        trial.advance()
    assert compared > 20


@pytest.mark.parametrize("attacker, defender, noise, seeds", [
    ("random", "random", 0.002, ([0, 3], [4, 1])),  # the Python path
    ("wolf", "wolf", 0.002, ([0, 3],)),  # the compiled decision
    ("straight", "midpoint", 0.0, ([0, 0], [0, 1])),  # a stand-off: unchanged tiles occur
])
def test_a_side_decides_every_third_frame_unless_its_tiles_are_unchanged(
    attacker, defender, noise, seeds
):
    """From the frame its tracker first sees both robots, each side gets a decision every
    third frame (0.1 s), and acts at it exactly when the active tiles of its state then
    differ from those it last acted on. The tiles are worked out here after each frame
    (the state its next decision will see) and the side's decision count read back."""
    match = KeepoutMatch(world_config=WorldConfig(position_noise=noise,
                                                  angle_noise=np.deg2rad(1.0) if noise else 0.0))
    config = match.config

    def player(spec, side):
        return (make_learner(spec, config, side) if spec == "wolf"
                else make_player(spec, side, config))

    players = {ATTACKER: player(attacker, ATTACKER), DEFENDER: player(defender, DEFENDER)}
    log = {side: [] for side in (ATTACKER, DEFENDER)}  # per frame: (tiles due next, decisions)
    first = {}

    def on_frame(trial):
        trial.sense()  # what the driver does next, before it decides (a no-op once fused)
        for side in (ATTACKER, DEFENDER):
            view = trial.views[side]
            tiles = None
            if trial.ready(side):
                first.setdefault(side, len(log[side]))
                trial.state(side)
                tiles = match.coder.tiles(view.inputs)
            log[side].append((tiles, view.decisions, view.tiles))

    period = match.frames_per_decision
    assert period == 3
    unchanged = 0
    for seed in seeds:
        for side in log:
            log[side].clear()
        first.clear()
        result = match.run_trial(players, seed, on_frame=on_frame)
        for side in (ATTACKER, DEFENDER):
            acted_on, expected = None, 0
            frames = log[side]
            for n, (tiles, _, _) in enumerate(frames[:-1]):
                # the decision after frame n: due when (n - first) is a multiple of 3
                due = n >= first[side] and (n - first[side]) % period == 0
                changed = due and (acted_on is None or not np.array_equal(tiles, acted_on))
                if changed:
                    expected += 1
                    acted_on = tiles
                unchanged += due and not changed
                decisions_after, tiles_after = frames[n + 1][1], frames[n + 1][2]
                assert decisions_after == expected, (side, seed, n, decisions_after, expected)
                if changed:
                    assert np.array_equal(tiles_after, tiles), (side, seed, n)
            assert result.decisions[side] == expected
            assert expected >= (len(frames) - first[side] - 1) // period // 2  # most act
    assert unchanged > 0 or noise > 0  # without noise the stand-off leaves tiles unchanged


@pytest.mark.parametrize("attacker_kind, defender_kind", [("diff", "omni"), ("omni", "diff")])
def test_every_robot_kind_plays_a_finite_repeatable_trial(attacker_kind, defender_kind):
    match = KeepoutMatch(KeepoutConfig(attacker_kind=attacker_kind, defender_kind=defender_kind))
    first = match.run_trial(random_players(), [9, 0])
    poses = match.world.true_poses().copy()
    assert np.all(np.isfinite(poses))
    assert first == match.run_trial(random_players(), [9, 0])
    assert np.array_equal(poses, match.world.true_poses())
    assert first.decisions[ATTACKER] > 0 and first.decisions[DEFENDER] > 0


def _fused_or_not(match: KeepoutMatch, fused: bool) -> KeepoutMatch:
    """``match``, or with ``fused`` False, the same match deciding and running every frame
    through the objects' methods (the test hooks of the match and its engine)."""
    match._compiled_decisions, match.engine._objects_only = fused, not fused
    return match


@pytest.mark.parametrize(
    "attacker_kind, defender_kind, command_latency",
    [("omni", "omni", None), ("diff", "omni", None), ("omni", "diff", 0.05), ("omni", "omni", 0.0)],
)
def test_fused_frames_play_the_reference_trials_bit_for_bit(
    attacker_kind, defender_kind, command_latency, monkeypatch
):
    """The trainer's fused frames (compiled calls) and the frame through the objects'
    methods give the same motions, outcomes and learnt tables, to the last bit; also with a
    command latency that falls inside a frame (0.05 s) or none at all. With a hook the fused
    frames run one a call; without, up to the next decision a call, stopping for Python to
    refill the camera's noise (every 16 frames here, not 128, so that trials cross it)."""
    from keepout.sim import WorldConfig
    from keepout.sim.camera import Camera
    from keepout.task.players import make_player

    monkeypatch.setattr(Camera, "BLOCK", 16)
    config = KeepoutConfig(attacker_kind=attacker_kind, defender_kind=defender_kind)
    world_config = None if command_latency is None else WorldConfig(
        command_latency=command_latency, observation_latency=0.1 - command_latency)
    runs = []
    for fused, hooked in ((True, True), (False, True), (True, False)):
        match = _fused_or_not(KeepoutMatch(config, world_config), fused)
        players = {side: make_player("wolf", side, config) for side in (ATTACKER, DEFENDER)}
        frames = []

        def record(trial, out=frames):
            out.append((trial.time, trial.world.true_poses().tobytes(),
                        trial.world.data.ctrl.tobytes(), trial.agents[ATTACKER].command.tobytes(),
                        trial.agents[DEFENDER].predicted.tobytes()
                        if trial.agents[DEFENDER].predicted is not None else None))

        results = [match.run_trial(players, [4, k], on_frame=record if hooked else None)
                   for k in range(5)]
        tables = [players[side].table.tobytes() for side in (ATTACKER, DEFENDER)]
        runs.append((results, frames, tables, match.world.true_poses().tobytes()))
    assert runs[0][0] == runs[1][0] == runs[2][0]
    assert len(runs[0][1]) > 100 and runs[0][1] == runs[1][1]
    assert runs[0][2] == runs[1][2] == runs[2][2]
    assert runs[0][3] == runs[1][3] == runs[2][3]


def test_a_compiled_decision_takes_its_generators_uniforms_in_order(monkeypatch):
    """The fused decision draws a learner's uniforms a block at a time; across a block's end
    and a decision whose tiles are unchanged (no act, no draw) it must still act on the
    numbers the reference's own draws take. Exploring always (epsilon 1), each action is
    ``int(u_pick * 7)``: a skipped or repeated uniform shows."""
    from dataclasses import replace

    import keepout.task.trial as trial_module
    from keepout.learning.grawolf import GraWoLF
    from keepout.task.players import make_learner

    monkeypatch.setattr(trial_module, "_UNIFORM_BLOCK", 2)  # a block ends at every act
    config = KeepoutConfig()
    actions = []
    for fused in (True, False):
        match = _fused_or_not(KeepoutMatch(config), fused)
        player = make_learner("wolf", config, ATTACKER)
        player = GraWoLF(replace(player.config, epsilon=1.0))
        trial = match.begin([3, 1])
        while not trial.ready(ATTACKER):
            trial.sense()
            trial.advance()
        taken = []
        for _ in range(6):
            trial.sense()
            trial.decide(ATTACKER, player)
            taken.append(trial.views[ATTACKER].action)
            player.observe(0.0, trial.frame_dt)
            trial.decide(ATTACKER, player)  # the same state: its tiles are unchanged
            trial.advance()
            player.observe(0.0, trial.frame_dt)
        actions.append(taken)
    assert actions[0] == actions[1]
    assert len(set(actions[0])) > 2  # the test sees the uniforms
