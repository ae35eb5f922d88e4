"""The deep challenger (issue 17, item 3): goofspiel and grid soccer as Gymnasium
environments, PPO trained through them against a frozen policy, scored exactly where the
game is small; keepout through ``keepout/Defender-v0``. Tiny sizes; the calibration at
full size is ``scripts/deep_challenger_calibration.py``."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest

import keepout  # noqa: F401  (registers the environments)
from keepout.learning.games.goofspiel_env import GoofspielEnv, legal_bid, named_bidder
from keepout.learning.games.goofspiel_exact import best_response, exact_value
from keepout.learning.games.gridsoccer import N_ACTIONS, N_STATES, START, state_index
from keepout.learning.games.gridsoccer_env import GridSoccerEnv, observe

pytest.importorskip("torch")
pytest.importorskip("stable_baselines3")


def _game(env: GoofspielEnv, seed: int, policy) -> tuple[float, list]:
    obs, _ = env.reset(seed=seed)
    total, rounds, done = 0.0, [], False
    while not done:
        obs, reward, done, truncated, info = env.step(policy(obs))
        assert not truncated
        total += reward
        rounds.append((info["card"], *info["bids"]))
    return total, rounds


def test_goofspiel_env_plays_the_rules_and_scores_the_challenger():
    env = gymnasium.make("keepout/Goofspiel-v0", n=5, opponent="matcher").unwrapped
    total, rounds = _game(env, 3, lambda obs: 4)  # always ask for the 5: nearest held card
    assert sorted(c for c, _, _ in rounds) == [1, 2, 3, 4, 5]
    assert all(one == card for card, one, _ in rounds)  # the matcher bids the card
    assert [two for _, _, two in rounds] == [5, 4, 3, 2, 1]
    points = sum(card * np.sign(two - one) for card, one, two in rounds)
    assert total == pytest.approx(points / 15)
    assert _game(env, 3, lambda obs: 4) == (total, rounds)  # same seed, same game
    assert legal_bid((1, 3), 1) == 1 and legal_bid((1, 3), 3) == 3 and legal_bid((2,), 0) == 2


def test_goofspiel_env_refuses_bad_input():
    with pytest.raises(ValueError, match="at least 2 cards"):
        GoofspielEnv(1)
    with pytest.raises(ValueError, match="goofspiel opponent is one of"):
        GoofspielEnv(4, "nobody")
    env = GoofspielEnv(3)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action must be an integer in 0..2"):
        env.step(3)


def test_goofspiel_env_sampled_returns_match_the_exact_value():
    """Random play through the env averages to the enumerated value of random v. random
    (0) and, with the challenger bidding its hand's highest card, to that pairing's."""
    one = named_bidder("random", 3)
    env = GoofspielEnv(3, one)
    highest = [_game(env, seed, lambda obs: 2)[0] for seed in range(3000)]

    def top(hand, opp, deck, card):
        return np.array([float(c == max(hand)) for c in hand])

    assert -np.mean(highest) == pytest.approx(exact_value(3, one, top), abs=0.03)


def test_deep_goofspiel_challenger_finds_the_best_response_to_random():
    """Against R at n = 3 the exact best response wins 2/9 of the points; PPO after 4,096
    steps recovers at least 90% of it (at 2,048 steps it recovered 77%)."""
    from keepout.learning.deep import goofspiel_challenger

    one = named_bidder("random", 3)
    exact = best_response(3, one).value
    two = goofspiel_challenger(3, one, 4096, seed=0)
    assert exact_value(3, one, two) <= 0.9 * exact


def test_deep_challenger_same_seed_same_policy():
    from keepout.learning.deep import PPOSettings, gridsoccer_challenger

    tiny = PPOSettings(n_envs=2, n_steps=64, batch_size=64, n_epochs=2)
    table = np.full((N_STATES, N_ACTIONS), 1.0 / N_ACTIONS)
    first = gridsoccer_challenger(table, 128, 5, tiny)
    assert first.shape == (N_STATES, N_ACTIONS) and np.all(first.sum(axis=1) == 1.0)
    assert np.array_equal(first, gridsoccer_challenger(table, 128, 5, tiny))


def test_deep_gridsoccer_challenger_keeps_the_best_of_its_tries():
    """``tries``: PPO seeds seed, seed + 1, ... each train, and the one holding A to the
    fewest goals (exact, on the induced MDP) is kept; a count below 1 is refused."""
    from keepout.learning.deep import PPOSettings, gridsoccer_challenger
    from keepout.learning.games.gridsoccer_exact import induced_model, percent_won

    tiny = PPOSettings(n_envs=2, n_steps=64, batch_size=64, n_epochs=2)
    table = np.random.default_rng(4).dirichlet(np.ones(N_ACTIONS), size=N_STATES)
    model = induced_model(table)
    single = [percent_won(model, gridsoccer_challenger(table, 256, seed, tiny))
              for seed in (5, 6, 7)]
    best = percent_won(model, gridsoccer_challenger(table, 256, 5, tiny, tries=3))
    assert best == min(single)
    with pytest.raises(ValueError, match="deep challenger tries must be a positive integer"):
        gridsoccer_challenger(table, 256, 5, tiny, tries=0)


def test_gridsoccer_env_rewards_b_and_ends_a_game_at_a_goal():
    env = gymnasium.make("keepout/GridSoccer-v0", opponent="random", max_steps=50).unwrapped
    obs, _ = env.reset(seed=1)
    ball = env.game.ball
    assert np.array_equal(obs, observe(state_index(START[0], START[1], ball)))
    assert obs.sum() == 3.0
    rewards, ends = [], 0
    for _ in range(3000):
        east_with_ball = 2 if env.game.ball == 1 else 4
        obs, reward, terminated, truncated, _ = env.step(east_with_ball)
        rewards.append(reward)
        if terminated or truncated:
            ends += 1
            assert terminated == (reward != 0.0)
            env.reset()
    assert ends > 0 and set(rewards) <= {-1.0, 0.0, 1.0} and 1.0 in rewards
    with pytest.raises(ValueError, match="shape"):
        GridSoccerEnv(np.ones((3, 5)))


def test_keepout_deep_challenger_runs_through_the_defender_env(tmp_path, capsys):
    """``keepout challenge --challenger deep`` for a saved attacker: PPO plays the defender
    through ``keepout/Defender-v0``; the printout names the worst case."""
    from keepout.cli import main
    from keepout.task.training import Run, TrainConfig

    summary = Run(TrainConfig(trials=2, checkpoint_every=2), tmp_path / "run").train()
    policy = summary.policies["attacker"]
    assert main(["challenge", str(policy), "--side", "attacker", "--challenger", "deep",
                 "--deep-steps", "16", "--eval-trials", "2", "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "  deep " in out and "worst case found by: deep" in out
    assert not (policy.parent / "attacker-challenger").exists()  # grawolf not asked for


def test_missing_torch_is_one_line_before_any_work(tmp_path, capsys, monkeypatch):
    import importlib.util

    from keepout.cli import main

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "torch" else real(name, *a))
    assert main(["challenge", str(tmp_path / "p.npz"), "--game", "goofspiel",
                 "--challenger", "deep"]) == 2
    err = capsys.readouterr().err
    assert 'pip install -e ".[deep]"' in err and len(err.strip().splitlines()) == 1
    assert not list(tmp_path.iterdir())


def test_goofspiel_command_prints_each_kind_and_the_worst(tmp_path, capsys):
    from keepout.cli import main
    from keepout.learning.games.goofspiel import goofspiel_coder, play_agents
    from keepout.learning.grawolf import GraWoLF, Variant, goofspiel_config

    coder = goofspiel_coder(3)
    one, two = (GraWoLF(goofspiel_config(coder.table_size, Variant.FAST)) for _ in "ab")
    rng = np.random.default_rng(0)
    for _ in range(200):
        play_agents(3, one, two, coder, rng)
    path = tmp_path / "one.npz"
    one.save(path)
    assert main(["challenge", str(path), "--game", "goofspiel", "--cards", "3", "--trials",
                 "100", "--eval-trials", "100", "--challenger", "grawolf", "--challenger",
                 "exact", "--challenger", "deep", "--deep-steps", "512"]) == 0
    out = capsys.readouterr().out
    values = {kind: float(out.split(f"  {kind}")[1].split()[0])
              for kind in ("grawolf", "exact", "deep")}
    assert out.split("worst case found by: ")[1].split()[0] == min(values, key=values.get)
    assert values["exact"] <= values["deep"] + 1e-12  # nothing beats the exact answer


def test_gridsoccer_command_keeps_the_best_of_the_deep_tries(tmp_path, capsys):
    """``--deep-tries 2``: the deep row says it kept the best of 2 PPO seeds, and is no
    better for A than the single seed it started from; ``--deep-tries 0`` is refused."""
    from keepout.cli import main
    from keepout.learning.games.gridsoccer import GridSoccer, soccer_config, train
    from keepout.learning.phc import PHCVariant, PolicyHillClimber

    a, b = (PolicyHillClimber(soccer_config(PHCVariant.WOLF)) for _ in "ab")
    train(GridSoccer(np.random.default_rng(1)), a, b, 2000)
    path = tmp_path / "a.npz"
    a.save(path)
    argv = ["challenge", str(path), "--game", "gridsoccer", "--challenger", "exact",
            "--challenger", "deep", "--deep-steps", "256"]
    values = []
    for tries in ("1", "2"):
        assert main([*argv, "--deep-tries", tries]) == 0
        out = capsys.readouterr().out
        assert ("best of 2 seeds" in out) == (tries == "2")
        values.append(float(out.split("  deep")[1].split()[0]))
        assert float(out.split("  exact")[1].split()[0]) <= values[-1] + 1e-9
    assert values[1] <= values[0] + 1e-9
    with pytest.raises(SystemExit):
        main([*argv, "--deep-tries", "0"])
    assert "--deep-tries: must be a whole number, at least 1" in capsys.readouterr().err


def test_the_game_envs_and_challenge_command_never_import_torch():
    import subprocess
    import sys
    from pathlib import Path

    code = ("import sys, gymnasium, keepout, keepout.learning.challengers, keepout.cli.challenge;"
            " gymnasium.make('keepout/Goofspiel-v0'); gymnasium.make('keepout/GridSoccer-v0');"
            " print('torch' in sys.modules, 'stable_baselines3' in sys.modules)")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True, cwd=Path(__file__).parents[2])
    assert result.stdout.strip() == "False False"


def test_deep_gridsoccer_challenger_learns_against_random_a_and_reports_checkpoints():
    """PPO through the batched grid soccer, 16,384 steps against a random A: its greedy
    policy holds A well below what a random B allows (exact shares), and ``report`` sees
    one checkpoint per count passed, the last the trained model."""
    from keepout.learning.deep import PPOSettings, gridsoccer_model, gridsoccer_table
    from keepout.learning.games.gridsoccer_exact import induced_model, percent_won

    table = np.full((N_STATES, N_ACTIONS), 1.0 / N_ACTIONS)
    model_a = induced_model(table)
    seen = []
    settings = PPOSettings(n_envs=32, n_steps=64, batch_size=512, n_epochs=4, gamma=0.999,
                           anneal=True)
    model = gridsoccer_model(table, 16_384, 0, settings, (4096, 16_384),
                             lambda m: seen.append(m.num_timesteps))
    assert seen == [4096, 16_384]
    assert model.ent_coef < 0.2 * settings.ent_coef  # annealed with the learning rate
    random_b = percent_won(model_a, table)
    assert percent_won(model_a, gridsoccer_table(model)) < random_b - 20.0


def test_validation_adds_the_deep_challenger_where_torch_is_installed(monkeypatch):
    """``keepout games validate``'s goofspiel rows gain the deep kind (never below the
    exact best response), grid soccer's rows name it, and without torch the default
    leaves it out while asking for it is a one-line error."""
    import importlib.util

    from keepout.cli.learn import _validate_deep_steps
    from keepout.learning.grawolf import Variant
    from keepout.learning.validation import goofspiel_run, gridsoccer_rows, validate_goofspiel

    run = goofspiel_run(3, Variant.FAST, 200, 100, 50, 0, deep_steps=512)
    assert run.vs_exact <= run.vs_deep + 1e-12
    rows = validate_goofspiel((3,), 200, 100, 50, (0,), deep_steps=512)
    assert [r.note.split(",")[0] for r in rows if "v. deep" in r.experiment] == ["PPO 512 steps"]
    assert "deep" in rows[-1].note
    runs = {p: [{"grawolf": w, "exact": w - 5, "deep": w - 1}] for p, w in
            (("WoLF", 30.0), ("PHC(L)", 20.0), ("PHC(W)", 25.0))}
    soccer = gridsoccer_rows(runs, "tiny")
    assert [r.experiment for r in soccer][2] == "grid soccer, self-play + deep (PPO) challenger"
    assert "(exact)" in soccer[-1].ours and "deep" in soccer[-1].note

    assert _validate_deep_steps(None, False)["goofspiel"] > 0
    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "torch" else real(name, *a))
    assert _validate_deep_steps(None, True) == {"goofspiel": 0, "gridsoccer": 0}
    with pytest.raises(ValueError, match="pip install"):
        _validate_deep_steps(1000, False)


@pytest.mark.expensive
def test_deep_gridsoccer_challenger_recovers_most_of_the_exact_exploitability():
    """The default deep grid-soccer challenger (entropy 0.05, 200,000 steps) against WoLF
    after 200,000 self-play steps (seed 0) recovers at least 85% of the exact best
    response's exploitability, measured from 50% (README: 89.8%; the earlier default,
    entropy 0.01, 77% after 100,000 steps). Minutes: self-play, then PPO."""
    from keepout.learning.challengers import DEEP_STEPS
    from keepout.learning.deep import gridsoccer_challenger
    from keepout.learning.games.gridsoccer import GridSoccer, behaviour_table, soccer_config, train
    from keepout.learning.games.gridsoccer_exact import (
        best_response as soccer_best_response,
    )
    from keepout.learning.games.gridsoccer_exact import induced_model, percent_won
    from keepout.learning.phc import PHCVariant, PolicyHillClimber

    a, b = (PolicyHillClimber(soccer_config(PHCVariant.WOLF)) for _ in "ab")
    train(GridSoccer(np.random.default_rng(0)), a, b, 200_000)
    table = behaviour_table(a)
    exact = soccer_best_response(table).percent_won
    won = percent_won(induced_model(table),
                      gridsoccer_challenger(table, DEEP_STEPS["gridsoccer"], 0))
    assert won >= exact - 1e-9  # nothing beats the exact best response
    assert (50.0 - won) / (50.0 - exact) >= 0.85


def test_keepout_deep_checkpoints_are_the_models_shorter_runs_end_with(tmp_path):
    """A checkpoint at a whole number of rollouts (4 copies x 512 decisions) of one PPO run
    is evaluated as a run of that length ends: the convergence sweep trains once and reads
    every size on the way."""
    from keepout.learning.deep import keepout_challenger, keepout_challenger_checkpoints
    from keepout.task.training import Run, TrainConfig

    summary = Run(TrainConfig(trials=2, checkpoint_every=2), tmp_path / "run").train()
    policy = str(summary.policies["defender"])
    both = keepout_challenger_checkpoints(policy, "defender", [4096, 2048], 3, 5)
    assert sorted(both) == [2048, 4096]
    short = keepout_challenger(policy, "defender", 2048, 3, 5)
    np.testing.assert_array_equal(both[2048].returns, short.returns)
    np.testing.assert_array_equal(both[2048].scored, short.scored)
    with pytest.raises(ValueError, match="at least 1"):
        keepout_challenger_checkpoints(policy, "defender", [0, 64], 3, 5)
