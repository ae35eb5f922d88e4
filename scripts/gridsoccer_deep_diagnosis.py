"""Where does the deep grid-soccer challenger lose against the exact best response?

WoLF-PHC trains ``--train-steps`` in self-play (seed ``--policy``) and A is frozen; PPO
(``deep.GRIDSOCCER``, ``--steps``, seed ``--ppo-seed``) trains as B. Every number is exact
on the induced MDP: A's share against PPO's greedy and its stochastic policy, and, for each
state, the loss of PPO's greedy move against the exact best response's action values (the
Dinkelbach reward at the exact share, discount ``gridsoccer_exact.GAMMA``) weighted by how
often PPO's greedy policy visits the state; the states with the largest weighted loss are
listed (README: at policy 0, one decision at kick-off).

    python scripts/gridsoccer_deep_diagnosis.py --policy 0 --steps 100000
"""

from __future__ import annotations

import argparse

import numpy as np
from scipy import sparse
from scipy.sparse.linalg import spsolve

from keepout.learning import deep
from keepout.learning.games.gridsoccer import (
    N_ACTIONS,
    N_STATES,
    GridSoccer,
    behaviour_table,
    soccer_config,
    train,
)
from keepout.learning.games.gridsoccer_exact import (
    GAMMA,
    START_STATES,
    _chain,
    best_response,
    induced_model,
    percent_won,
)
from keepout.learning.phc import PHCVariant, PolicyHillClimber


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--policy", type=int, default=0, help="WoLF self-play seed")
    parser.add_argument("--train-steps", type=int, default=200_000)
    parser.add_argument("--steps", type=int, default=100_000, help="PPO steps")
    parser.add_argument("--ppo-seed", type=int, default=0)
    parser.add_argument("--top", type=int, default=10, help="states listed")
    args = parser.parse_args()
    deep.check_available()
    import torch

    a, b = (PolicyHillClimber(soccer_config(PHCVariant.WOLF)) for _ in "ab")
    train(GridSoccer(np.random.default_rng(args.policy)), a, b, args.train_steps)
    table = behaviour_table(a)
    model_a, exact = induced_model(table), best_response(table)
    ppo = deep.gridsoccer_model(table, args.steps, args.ppo_seed)
    greedy = deep.gridsoccer_table(ppo)
    from keepout.learning.games.gridsoccer_batch import observations

    obs = torch.as_tensor(np.array(observations(deep.GRIDSOCCER_ENCODING)), device=ppo.device)
    with deep.one_thread(), torch.no_grad():
        stochastic = ppo.policy.get_distribution(obs).distribution.probs.cpu().numpy()
    print(f"A's share: exact best response {exact.percent_won:.2f}%, PPO greedy "
          f"{percent_won(model_a, greedy):.2f}%, PPO stochastic "
          f"{percent_won(model_a, stochastic):.2f}%")
    rho = 1.0 - exact.percent_won / 100.0
    reward = (1.0 - rho) * model_a.goal_b - rho * model_a.goal_a
    identity = sparse.identity(N_STATES, format="csc")

    def values(pi_b: np.ndarray) -> np.ndarray:
        chain = _chain(model_a, pi_b)
        return spsolve((identity - GAMMA * chain).tocsc(), (pi_b * reward).sum(1))

    def visits(pi_b: np.ndarray) -> np.ndarray:
        start = np.zeros(N_STATES)
        start[list(START_STATES)] = 0.5
        return spsolve((identity - GAMMA * _chain(model_a, pi_b).T).tocsc(), start)

    q = reward + GAMMA * (model_a.move @ values(exact.policy)).reshape(N_STATES, N_ACTIONS)
    move = greedy.argmax(axis=1)
    loss = q.max(axis=1) - q[np.arange(N_STATES), move]
    seen = visits(greedy)
    weighted = seen * loss
    print(f"weighted loss {weighted.sum():.4f}; mean game length: PPO greedy "
          f"{seen.sum():.1f} steps, exact best response {visits(exact.policy).sum():.1f}")
    for s in np.argsort(-weighted)[:args.top]:
        print(f"state {s}: visits {seen[s]:.3f}, loss {loss[s]:.4f} ({weighted[s]:.4f}, "
              f"{100 * weighted[s] / max(weighted.sum(), 1e-300):.0f}%), PPO {move[s]} "
              f"(p {np.round(stochastic[s], 2)}), exact {exact.policy[s].argmax()}, "
              f"q - max {np.round(q[s] - q[s].max(), 3)}", flush=True)


if __name__ == "__main__":
    main()
