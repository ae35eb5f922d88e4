"""Exact best responses: goofspiel's enumerated tree and grid soccer's induced MDP, held to
known values, to sampled play, and to the learned challengers they calibrate."""

from __future__ import annotations

import numpy as np
import pytest

from keepout.learning.games.goofspiel import (
    TiledPlayer,
    goofspiel_coder,
    play_agents,
    play_game,
)
from keepout.learning.games.goofspiel_exact import agent_bidder, best_response, exact_value
from keepout.learning.games.gridsoccer import (
    N_ACTIONS,
    N_STATES,
    GridSoccer,
    PolicyHillClimber,
    behaviour_table,
    soccer_config,
    train,
    train_challenger,
)
from keepout.learning.games.gridsoccer_exact import best_response as soccer_best_response
from keepout.learning.games.gridsoccer_exact import induced_model, percent_won
from keepout.learning.grawolf import GraWoLF, Variant, goofspiel_config
from keepout.learning.phc import PHCVariant
from keepout.learning.policy import UniformPolicy
from keepout.learning.validation import train_goofspiel_challenger


def card_matcher(hand, opp, deck, card):
    return np.array([1.0 if c == card else 0.0 for c in hand])


def uniform(hand, opp, deck, card):
    return np.full(len(hand), 1.0 / len(hand))


def test_random_policy_exactly_loses_table_2_2_points_and_the_matcher_is_its_best_reply():
    assert exact_value(4, uniform, uniform) == pytest.approx(0.0, abs=1e-12)
    assert exact_value(4, uniform, card_matcher) == pytest.approx(-2.5 / 10)
    assert best_response(4, uniform).value == pytest.approx(-2.5 / 10)  # Ross (1971)
    assert best_response(5, card_matcher).value < best_response(5, uniform).value  # §6.3
    with pytest.raises(ValueError, match="cards"):
        best_response(9, uniform)


@pytest.fixture(scope="module")
def trained_goofspiel():
    n = 4
    coder = goofspiel_coder(n)
    one, two = (GraWoLF(goofspiel_config(coder.table_size, Variant.FAST)) for _ in "ab")
    rng = np.random.default_rng(3)
    for _ in range(1000):
        play_agents(n, one, two, coder, rng)
    return n, coder, one.frozen(), two.frozen()


def test_exact_goofspiel_values_agree_with_sampled_play(trained_goofspiel):
    n, coder, frozen, other = trained_goofspiel
    rng = np.random.default_rng(4)
    games = 3000
    sampled = np.array([play_agents(n, frozen, other, coder, rng) for _ in range(games)]) / 10
    exact = exact_value(n, agent_bidder(frozen, coder), agent_bidder(other, coder))
    assert abs(sampled.mean() - exact) < 4 * sampled.std() / np.sqrt(games)
    br = best_response(n, agent_bidder(frozen, coder))
    player = TiledPlayer(frozen, coder, 0)

    def reply(hand, opp, deck, card, _rng):
        return br.policy[(tuple(sorted(hand)), tuple(sorted(opp)), tuple(sorted(deck)), card)]

    scores = []
    for _ in range(games):
        frozen.begin_episode()
        scores.append(play_game(n, player.choose, reply, rng) / 10)
    scores = np.array(scores)
    assert abs(scores.mean() - br.value) < 4 * scores.std() / np.sqrt(games)


def test_no_learned_challenger_beats_the_exact_best_response(trained_goofspiel):
    n, coder, frozen, _ = trained_goofspiel
    worst = best_response(n, agent_bidder(frozen, coder)).value
    challenger = train_goofspiel_challenger(n, frozen, coder, 1000, np.random.default_rng(5),
                                            coder)
    learned = exact_value(n, agent_bidder(frozen, coder),
                          agent_bidder(challenger.frozen(), coder))
    assert worst <= learned
    assert worst < exact_value(n, agent_bidder(frozen, coder), agent_bidder(UniformPolicy(),
                                                                             coder))


def test_soccer_model_is_a_distribution_and_symmetric_play_is_even():
    uniform_a = np.full((N_STATES, N_ACTIONS), 1.0 / N_ACTIONS)
    model = induced_model(uniform_a)
    total = (np.asarray(model.move.sum(axis=1)).reshape(N_STATES, N_ACTIONS) + model.goal_a
             + model.goal_b)
    assert np.allclose(total, 1.0)
    assert percent_won(model, uniform_a) == pytest.approx(50.0, abs=1e-6)  # mirror symmetry
    with pytest.raises(ValueError, match="shape"):
        induced_model(uniform_a[:10])


@pytest.fixture(scope="module")
def trained_soccer():
    rng = np.random.default_rng(6)
    a, b = (PolicyHillClimber(soccer_config(PHCVariant.WOLF)) for _ in "ab")
    train(GridSoccer(rng), a, b, 10_000)
    return a


def test_exact_soccer_best_response_agrees_with_sampled_play_and_beats_q_learning(
        trained_soccer):
    pi_a = behaviour_table(trained_soccer)
    br = soccer_best_response(pi_a)
    rng = np.random.default_rng(7)
    game, goals = GridSoccer(rng), [0, 0]
    for _ in range(30_000):
        s = game.state
        reward = game.step(int(rng.choice(N_ACTIONS, p=pi_a[s])), int(br.policy[s].argmax()))
        if reward:
            goals[0 if reward > 0 else 1] += 1
    games = sum(goals)
    share = goals[0] / games
    p = br.percent_won / 100
    assert abs(share - p) < 4 * np.sqrt(p * (1 - p) / games) + 1e-3
    challenger = train_challenger(trained_soccer, np.random.default_rng(8), 10_000)
    learned = percent_won(induced_model(pi_a), behaviour_table(challenger))
    assert br.percent_won <= learned < 50.0


def test_validation_sets_each_kind_and_r_under_the_same_challenger_side_by_side():
    from keepout.learning.validation import validate_goofspiel

    rows = validate_goofspiel((3,), 200, 100, 50, (0,))
    names = [r.experiment for r in rows]
    assert names == ["goofspiel n=3, GraWoLF self-play", "goofspiel n=3, v. grawolf challenger",
                     "goofspiel n=3, v. exact challenger", "goofspiel n=3, worst case"]
    exact_row, worst_row = rows[2], rows[3]
    r_exact = float(exact_row.ours.split("(")[1].rstrip(")"))
    assert r_exact == pytest.approx(best_response(3, uniform).value, abs=5e-4)
    assert worst_row.ours.count("(exact)") + worst_row.ours.count("(grawolf)") == 4


def test_exact_goofspiel_is_offered_up_to_max_cards_everywhere():
    """One bound (MAX_CARDS = 6) for the enumeration, validation and the challenge kinds:
    at 6 cards R's exact best response is found (and is no better for R than the card
    matcher), at 7 every entry point refuses it with the bound named."""
    from keepout.learning.challengers import goofspiel_challenges
    from keepout.learning.games.goofspiel_env import named_bidder
    from keepout.learning.games.goofspiel_exact import MAX_CARDS
    from keepout.learning.validation import EXACT_CARDS

    assert EXACT_CARDS == MAX_CARDS == 6
    random = named_bidder("random", 6)
    assert best_response(6, random).value <= exact_value(6, random, named_bidder("matcher", 6))
    with pytest.raises(ValueError, match="1 to 6 cards"):
        best_response(7, named_bidder("random", 7))
    with pytest.raises(ValueError, match="goofspiel up to 6 cards"):
        goofspiel_challenges(7, UniformPolicy(), goofspiel_coder(7), ["exact"], 1, 1, 0)


def test_a_discounted_return_costs_the_challenger_part_of_the_exploitability():
    """B's optimum of the discounted +1/-1 return is never better than the exact best
    response (the share's optimum), comes within 0.01 points of it at the exact answer's
    own discount (the share, a ratio, is not quite the return), and a short horizon (0.5)
    leaves A more of the goals."""
    from keepout.learning.games.gridsoccer_exact import GAMMA, discounted_best_response

    table = np.random.default_rng(5).dirichlet(np.ones(N_ACTIONS), size=N_STATES)
    model, exact = induced_model(table), soccer_best_response(table).percent_won
    shares = {g: percent_won(model, discounted_best_response(table, g)) for g in (0.5, GAMMA)}
    assert min(shares.values()) >= exact - 1e-9
    assert shares[GAMMA] == pytest.approx(exact, abs=0.01)
    assert shares[0.5] > exact + 0.1
    with pytest.raises(ValueError, match="discount must lie in"):
        discounted_best_response(table, 1.0)
