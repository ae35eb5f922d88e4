"""Grid soccer stepped in a batch (the deep challenger's training environment): the same
game as ``keepout/GridSoccer-v0`` and the exact model, checked by playing it."""

from __future__ import annotations

import numpy as np
import pytest

from keepout.learning.games.gridsoccer import N_ACTIONS, N_STATES, START, state_index
from keepout.learning.games.gridsoccer_batch import OBSERVATIONS, BatchGridSoccer, observations
from keepout.learning.games.gridsoccer_env import observe
from keepout.learning.games.gridsoccer_exact import best_response, induced_model, percent_won


def _share(game: BatchGridSoccer, policy: np.ndarray, steps: int) -> float:
    """A's percent of the goals while B plays ``policy`` (its move distribution in each
    state); the state is read back from the observation, as a learner sees it."""
    index = {o.tobytes(): s for s, o in enumerate(OBSERVATIONS)}
    rng = np.random.default_rng(9)
    obs, goals = game.reset(), np.zeros(2)
    for _ in range(steps):
        cumulative = np.cumsum(policy[[index[o.tobytes()] for o in obs]], axis=1)
        moves = (rng.random((len(obs), 1)) * cumulative[:, -1:] >= cumulative).sum(axis=1)
        out = game.step(np.minimum(moves, N_ACTIONS - 1))
        obs = out.obs
        goals += (out.reward < 0).sum(), (out.reward > 0).sum()
    return 100.0 * goals[0] / goals.sum()


def test_sampled_share_matches_the_exact_model():
    """A biased random A against B's exact best response and against a biased random B:
    the batch's share of goals agrees with the induced MDP's exact share (within sampling
    error: thousands of goals)."""
    rng = np.random.default_rng(3)
    table = rng.dirichlet(np.ones(N_ACTIONS), size=N_STATES)
    for policy in (best_response(table).policy, rng.dirichlet(np.ones(N_ACTIONS), N_STATES)):
        exact = percent_won(induced_model(table), policy)
        assert _share(BatchGridSoccer(table, 128, 0), policy, 1500) == pytest.approx(
            exact, abs=1.5)


def test_games_start_from_the_kickoff_end_at_goals_and_truncate():
    game = BatchGridSoccer("random", 64, 1, max_steps=5)
    starts = {state_index(START[0], START[1], ball) for ball in (0, 1)}
    index = {o.tobytes(): s for s, o in enumerate(OBSERVATIONS)}
    assert {index[o.tobytes()] for o in game.reset()} <= starts
    ended = 0
    for step in range(1, 11):
        out = game.step(np.full(64, 4))  # B holds
        assert not np.any(out.terminated & out.truncated)
        assert np.all(out.terminated == (out.reward != 0.0))
        assert np.all(out.reward[out.terminated] == -1.0)  # a holding B never scores
        if step % 5 == 0:
            assert np.all(out.terminated | out.truncated)  # nobody outlives max_steps
        done = out.terminated | out.truncated
        assert {index[o.tobytes()] for o in out.obs[done]} <= starts
        ended += done.sum()
    assert ended >= 128
    assert np.array_equal(OBSERVATIONS[7], observe(7))


def test_same_seed_same_games_and_bad_input_refused():
    moves = np.random.default_rng(0).integers(N_ACTIONS, size=(20, 8))
    runs = []
    for _ in range(2):
        game = BatchGridSoccer("random", 8, 4)
        runs.append([game.step(m).reward.tolist() for m in moves])
    assert runs[0] == runs[1]
    with pytest.raises(ValueError, match="copies must be a positive integer"):
        BatchGridSoccer("random", 0, 0)
    with pytest.raises(ValueError, match="actions must be 8 integers in 0..4"):
        BatchGridSoccer("random", 8, 0).step(np.full(8, 5))


def test_state_encoding_is_one_joint_one_hot_in_both_envs():
    from keepout.learning.games.gridsoccer_env import GridSoccerEnv

    table = observations("state")
    assert table.shape == (N_STATES, N_STATES) and np.array_equal(table, np.eye(N_STATES))
    game = BatchGridSoccer("random", 4, 0, encoding="state")
    assert np.all(game.reset().sum(axis=1) == 1.0)
    env = GridSoccerEnv(encoding="state")
    obs, _ = env.reset(seed=2)
    assert obs.shape == (N_STATES,) and obs[env.game.state] == 1.0 and obs.sum() == 1.0
    with pytest.raises(ValueError, match="grid soccer encodings are cells, state"):
        GridSoccerEnv(encoding="pixels")


def test_exploring_starts_draw_reachable_states_and_keep_the_rest_at_kickoff():
    """``spread``: that share of games starts from a uniformly drawn reachable state (the
    two players apart), the rest from kick-off; a share outside [0, 1] is refused."""
    from keepout.learning.games.gridsoccer_batch import reachable_states
    from keepout.learning.games.gridsoccer_exact import START_STATES, _decode

    reachable = reachable_states()
    assert len(reachable) == 760 and all(_decode(s)[0] != _decode(s)[1] for s in reachable)
    game = BatchGridSoccer("random", 4000, 2, encoding="state", spread=1.0)
    drawn = game.reset().argmax(axis=1)
    assert np.isin(drawn, reachable).all() and len(np.unique(drawn)) > 700
    half = BatchGridSoccer("random", 4000, 2, encoding="state", spread=0.5)
    at_kickoff = np.isin(half.reset().argmax(axis=1), START_STATES).mean()
    assert at_kickoff == pytest.approx(0.5, abs=0.05)
    assert np.isin(BatchGridSoccer("random", 64, 2).state, START_STATES).all()
    with pytest.raises(ValueError, match=r"spread must be a share in \[0, 1\], got 1.5"):
        BatchGridSoccer("random", 8, 0, spread=1.5)
