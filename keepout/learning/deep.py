"""Deep-RL challengers: PPO (Stable-Baselines3 on torch) trained against a frozen policy
through the project's single-agent Gymnasium environments (issue 17, item 3).

A learned challenger is only as strong as its function approximator; the thesis's GraWoLF
challenger sees the game through tile codes. This one sees the environment's observation
through a two-layer network, so where the game is small its strength can be calibrated
against the exact best response, and where it is not it is a second, independent search
for the worst case. Goofspiel (:mod:`~keepout.learning.games.goofspiel_env`) and grid
soccer (:mod:`~keepout.learning.games.gridsoccer_env`) are fully observed, so the trained
policy is read greedily (its most likely action; an exact best response is deterministic);
keepout (``keepout/Attacker-v0`` / ``Defender-v0``) is read the same way, for a
reproducible evaluation.

torch and Stable-Baselines3 are the optional ``deep`` extra (``pip install -e ".[deep]"``);
nothing else in keepout imports them. Training uses one torch thread (small networks; a
shared machine) and the GPU when one is present. Same seed, same challenger.
"""

from __future__ import annotations

import contextlib
import importlib.util
from collections.abc import Callable, Iterator, Sequence
from dataclasses import asdict, dataclass, replace

import numpy as np

MISSING = ("the deep challenger needs torch and stable-baselines3 (the deep extra): "
           "pip install -e \".[deep]\"")


def available() -> bool:
    """Whether torch and Stable-Baselines3 (the deep extra) are installed."""
    return all(importlib.util.find_spec(m) is not None for m in ("torch", "stable_baselines3"))


def check_available() -> None:
    """A one-line error, before any work, if torch or Stable-Baselines3 is missing."""
    if not available():
        raise ValueError(MISSING)


@dataclass(frozen=True)
class PPOSettings:
    """PPO's hyperparameters (Stable-Baselines3's names); ``hidden`` the two layers' widths.

    ``n_envs`` copies of the environment collect ``n_steps`` steps each per update;
    ``anneal`` lowers the learning rate and the entropy bonus linearly to 0 over a run.
    """

    n_envs: int = 8
    n_steps: int = 256
    batch_size: int = 256
    n_epochs: int = 10
    gamma: float = 1.0
    gae_lambda: float = 0.95
    learning_rate: float = 1e-3
    ent_coef: float = 0.01
    hidden: tuple[int, int] = (128, 128)
    anneal: bool = False


GOOFSPIEL = PPOSettings()
"""Goofspiel: an episode is one game of n rounds, undiscounted (the value is the score)."""

GRIDSOCCER = PPOSettings(gamma=0.9999, anneal=True, ent_coef=0.05)
"""Grid soccer: an episode is one game to the first goal; the exact best response's
discount (0.9999: undiscounted, a challenger that can score for sure ties with one that
waits; a stalled game ends with the environment's step limit); an entropy bonus of 0.05
(with 0.01 PPO settled early on holding in the kick-off state, the largest single loss
against the exact best response; README); the learning rate and the entropy bonus fall
to 0 over the run, so the policy read greedily is the one trained."""

KEEPOUT = PPOSettings(n_envs=4, n_steps=512, batch_size=128, learning_rate=3e-4)
"""Keepout: a decision every 0.1 s; :func:`keepout_challenger` sets gamma to the task's
discount over one decision (0.8 per second: 0.978), the objective the value measures."""


@contextlib.contextmanager
def one_thread() -> Iterator[None]:
    """torch on one thread while training (a small network on a shared machine)."""
    import torch

    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        yield
    finally:
        torch.set_num_threads(threads)


def device() -> str:
    """``cuda`` when a GPU is present, else ``cpu``."""
    import torch

    return "cuda" if torch.cuda.is_available() else "cpu"


def train_ppo(make_env: Callable[[], object] | None, steps: int, seed: int,
              settings: PPOSettings = GOOFSPIEL, progress: bool = False,
              make_vec: Callable[[int, int], object] | None = None,
              at_steps: Sequence[int] = (), report: Callable[[object], None] | None = None):
    """A PPO model trained ``steps`` environment steps on ``settings.n_envs`` copies of
    ``make_env()`` (seeded from ``seed``), or on ``make_vec(n_envs, seed)``, an SB3 VecEnv
    that steps them together; ``report(model)`` is called after the first update past each
    count in ``at_steps`` (checkpoints of one run). Returns the Stable-Baselines3 model."""
    check_available()
    if steps < 1:
        raise ValueError(f"deep challenger steps must be at least 1, got {steps}")
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env

    spec = asdict(settings)
    hidden, n_envs, anneal = spec.pop("hidden"), spec.pop("n_envs"), spec.pop("anneal")
    if anneal:
        rate = spec["learning_rate"]
        spec["learning_rate"] = lambda remaining: rate * remaining
    # a run shorter than one rollout trains on what it asked for, not a whole rollout
    spec["n_steps"] = min(spec["n_steps"], max(-(-int(steps) // n_envs), 2))
    spec["batch_size"] = min(spec["batch_size"], spec["n_steps"] * n_envs)
    with one_thread():
        env = (make_vec_env(make_env, n_envs=n_envs, seed=int(seed)) if make_vec is None
               else make_vec(n_envs, int(seed)))
        model = PPO("MlpPolicy", env, seed=int(seed), device=device(), verbose=0,
                    policy_kwargs={"net_arch": list(hidden)}, **spec)
        pending = sorted(at_steps)
        model.learn(int(steps), progress_bar=False, callback=_callback(settings, pending,
                                                                       report))
        if pending and report is not None:  # the last checkpoint: the trained model
            report(model)
    return model


def _callback(settings: PPOSettings, at_steps: list[int],
              report: Callable[[object], None] | None):
    """Lowers the entropy bonus with the learning rate (``anneal``) and reports checkpoints
    once training steps pass each of ``at_steps``."""
    from stable_baselines3.common.callbacks import BaseCallback

    class Checkpoints(BaseCallback):
        def _on_rollout_end(self) -> None:
            if settings.anneal:
                self.model.ent_coef = (settings.ent_coef
                                       * self.model._current_progress_remaining)

        def _on_rollout_start(self) -> None:  # after the update that followed a rollout
            passed = [k for k in at_steps if self.model.num_timesteps >= k]
            for k in passed:
                at_steps.remove(k)
            if passed and report is not None:
                report(self.model)

        def _on_step(self) -> bool:
            return True

    return Checkpoints()


def greedy_actions(model, observations: np.ndarray) -> np.ndarray:
    """The model's most likely action for each row of ``observations``."""
    with one_thread():
        actions, _ = model.predict(np.asarray(observations, dtype=np.float32),
                                   deterministic=True)
    return np.asarray(actions, dtype=np.int64).reshape(-1)


def goofspiel_challenger(n: int, one, steps: int, seed: int,
                         settings: PPOSettings = GOOFSPIEL):
    """A PPO challenger in goofspiel's seat two against the frozen bidder ``one``, read
    greedily as a deterministic :data:`~keepout.learning.games.goofspiel_exact.Bidder`."""
    return goofspiel_bidder(goofspiel_model(n, one, steps, seed, settings), n)


def goofspiel_model(n: int, one, steps: int, seed: int, settings: PPOSettings = GOOFSPIEL):
    """The trained PPO model behind :func:`goofspiel_challenger` (to train on with
    :func:`train_more`)."""
    from keepout.learning.games.goofspiel_env import GoofspielEnv

    return train_ppo(lambda: GoofspielEnv(n, one), steps, seed, settings)


def goofspiel_bidder(model, n: int):
    """A goofspiel model's greedy bid in every state, as a deterministic bidder (a snapshot:
    each state is read once)."""
    from functools import cache

    from keepout.learning.games.goofspiel_env import legal_bid, observe

    @cache
    def card(hand, opp, deck, upturned) -> int:
        action = greedy_actions(model, observe(n, hand, opp, deck, upturned)[None])[0]
        return legal_bid(hand, int(action))

    def bid(hand, opp, deck, upturned) -> np.ndarray:
        chosen = card(tuple(hand), tuple(opp), tuple(deck), int(upturned))
        return np.array([float(c == chosen) for c in hand])

    return bid


GRIDSOCCER_ENCODING = "state"
"""The deep grid-soccer challenger's observation: the joint state one-hot (README: with
the cells one-hot, PPO recovered far less of the exploitability)."""

GRIDSOCCER_SPREAD = 0.0
"""The share of the deep grid-soccer challenger's training games started from a uniformly
drawn state rather than kick-off (exploring starts; evaluation always starts at kick-off)."""


def gridsoccer_challenger(pi_a: np.ndarray, steps: int, seed: int,
                          settings: PPOSettings = GRIDSOCCER,
                          encoding: str = GRIDSOCCER_ENCODING, tries: int = 1) -> np.ndarray:
    """A PPO challenger in grid soccer's B seat against A's behaviour table ``pi_a``; its
    greedy policy as a deterministic table ``(N_STATES, N_ACTIONS)``.

    A challenger is a search for the worst case, and one PPO run can settle early on a poor
    move (README): with ``tries`` > 1, PPO seeds ``seed .. seed + tries - 1`` each train
    ``steps`` and the one that holds A to the fewest goals (scored exactly on the induced
    MDP) is kept, at ``tries`` times the cost."""
    if int(tries) != tries or tries < 1:
        raise ValueError(f"deep challenger tries must be a positive integer, got {tries!r}")
    from keepout.learning.games.gridsoccer_exact import induced_model, percent_won

    model_a = induced_model(pi_a)
    tables = [gridsoccer_table(gridsoccer_model(pi_a, steps, seed + k, settings,
                                                encoding=encoding), encoding)
              for k in range(int(tries))]
    return min(tables, key=lambda table: percent_won(model_a, table))


def gridsoccer_model(pi_a: np.ndarray, steps: int, seed: int,
                     settings: PPOSettings = GRIDSOCCER, at_steps: Sequence[int] = (),
                     report: Callable[[object], None] | None = None,
                     encoding: str = GRIDSOCCER_ENCODING, spread: float = GRIDSOCCER_SPREAD):
    """The PPO model behind :func:`gridsoccer_challenger`, trained on ``settings.n_envs``
    games of ``keepout/GridSoccer-v0`` stepped together
    (:class:`~keepout.learning.games.gridsoccer_batch.BatchGridSoccer`, observations in
    ``encoding``, a share ``spread`` of games from a random state); ``at_steps`` and
    ``report`` as :func:`train_ppo`'s."""
    return train_ppo(None, steps, seed, settings,
                     make_vec=gridsoccer_vec(pi_a, encoding, spread),
                     at_steps=at_steps, report=report)


def gridsoccer_table(model, encoding: str = GRIDSOCCER_ENCODING) -> np.ndarray:
    """A grid-soccer model's greedy move in every state, one-hot ``(N_STATES, N_ACTIONS)``."""
    from keepout.learning.games.gridsoccer import N_ACTIONS
    from keepout.learning.games.gridsoccer_batch import observations

    return np.eye(N_ACTIONS)[greedy_actions(model, observations(encoding))]


def train_more(model, steps: int):
    """Go on training ``model`` for ``steps`` more environment steps (for checkpoints)."""
    with one_thread():
        model.learn(int(steps), reset_num_timesteps=False, progress_bar=False)
    return model


@dataclass(frozen=True)
class KeepoutChallenge:
    """A deep keepout challenger's verdict: the attacker's discounted return and success
    in each evaluation trial (the frozen policy against the greedy PPO policy)."""

    returns: np.ndarray
    scored: np.ndarray


def keepout_challenger(policy: str, side: str, steps: int, eval_trials: int, seed: int,
                       config=None, world_config=None,
                       settings: PPOSettings = KEEPOUT) -> KeepoutChallenge:
    """PPO in the other side's seat of ``keepout/Attacker-v0`` / ``Defender-v0`` against
    the saved ``policy`` (frozen, playing ``side``), trained ``steps`` decisions, then
    ``eval_trials`` trials of its greedy policy (trial ``k`` seeded from ``[seed, k]``)."""
    return keepout_challenger_checkpoints(policy, side, [steps], eval_trials, seed, config,
                                          world_config, settings)[steps]


def keepout_challenger_checkpoints(policy: str, side: str, steps: Sequence[int],
                                   eval_trials: int, seed: int, config=None,
                                   world_config=None, settings: PPOSettings = KEEPOUT
                                   ) -> dict[int, KeepoutChallenge]:
    """:func:`keepout_challenger` evaluated after each count in ``steps`` of one run
    trained to the largest (for convergence: a checkpoint at a multiple of the rollout,
    ``n_envs * n_steps`` decisions, is the model a run of that length ends with)."""
    from keepout.task.gym_env import KeepoutGymEnv
    from keepout.task.trial import ATTACKER, DEFENDER

    if eval_trials < 1:
        raise ValueError(f"evaluation trials must be at least 1, got {eval_trials}")
    if not steps or min(steps) < 1:
        raise ValueError(f"deep challenger steps must be at least 1, got {list(steps)}")
    other = DEFENDER if side == ATTACKER else ATTACKER

    def make() -> KeepoutGymEnv:
        return KeepoutGymEnv(other, str(policy), config, world_config)

    probe = make()
    gamma = probe.config.discount ** probe.parallel.decision_dt
    probe.close()
    sizes = sorted(set(int(n) for n in steps))
    verdicts: dict[int, KeepoutChallenge] = {}

    def report(model) -> None:
        due = [n for n in sizes if n not in verdicts and n <= model.num_timesteps]
        if due:
            verdict = _evaluate_keepout(model, make, eval_trials, seed)
            verdicts.update(dict.fromkeys(due, verdict))

    model = train_ppo(make, sizes[-1], seed, replace(settings, gamma=gamma),
                      at_steps=sizes[:-1], report=report)
    verdicts[sizes[-1]] = _evaluate_keepout(model, make, eval_trials, seed)
    return {n: verdicts[n] for n in sizes}


def _evaluate_keepout(model, make: Callable[[], object], eval_trials: int,
                      seed: int) -> KeepoutChallenge:
    """``eval_trials`` trials of ``model``'s greedy policy in a fresh ``make()``."""
    from keepout.task.rules import PAYOFFS, Outcome

    env = make()
    returns, scored = [], []
    seeds = np.random.SeedSequence([seed, 1]).generate_state(eval_trials, np.uint64)
    for k in range(eval_trials):
        obs, _ = env.reset(seed=int(seeds[k] >> np.uint64(1)))
        while True:
            action = greedy_actions(model, obs[None])[0]
            obs, _reward, terminated, truncated, info = env.step(int(action))
            if terminated or truncated:
                break
        outcome = Outcome(info["outcome"])
        returns.append(PAYOFFS[outcome].attacker * env.config.discount ** info["time"])
        scored.append(outcome is Outcome.SCORED)
    env.close()
    return KeepoutChallenge(np.array(returns), np.array(scored, dtype=float))


def gridsoccer_vec(opponent, encoding: str = GRIDSOCCER_ENCODING, spread: float = 0.0
                   ) -> Callable[[int, int], object]:
    """A maker of :class:`~keepout.learning.games.gridsoccer_batch.BatchGridSoccer` as a
    Stable-Baselines3 VecEnv (``make_vec`` of :func:`train_ppo`)."""
    from gymnasium import spaces
    from stable_baselines3.common.vec_env import VecEnv

    from keepout.learning.games.gridsoccer import N_ACTIONS
    from keepout.learning.games.gridsoccer_batch import BatchGridSoccer

    class GridSoccerVec(VecEnv):
        def __init__(self, copies: int, seed: int) -> None:
            self.game = BatchGridSoccer(opponent, copies, seed, encoding=encoding,
                                        spread=spread)
            self.render_mode = None
            super().__init__(copies, spaces.Box(0.0, 1.0, self.game.table.shape[1:],
                                                np.float32), spaces.Discrete(N_ACTIONS))
            self.actions = np.zeros(copies, dtype=np.int64)

        def seed(self, seed: int | None = None):
            if seed is not None:
                self.game.rng = np.random.default_rng(seed)
            return [seed] * self.num_envs

        def reset(self):
            return self.game.reset()

        def step_async(self, actions: np.ndarray) -> None:
            self.actions = np.asarray(actions)

        def step_wait(self):
            out = self.game.step(self.actions)
            done = out.terminated | out.truncated
            infos = [{} for _ in range(self.num_envs)]
            for k in np.flatnonzero(done):
                infos[k] = {"terminal_observation": out.final_obs[k],
                            "TimeLimit.truncated": bool(out.truncated[k])}
            return out.obs, out.reward.astype(np.float32), done, infos

        def close(self) -> None:
            pass

        def get_attr(self, attr_name, indices=None):
            return [getattr(self, attr_name)] * len(self._get_indices(indices))

        def set_attr(self, attr_name, value, indices=None) -> None:
            setattr(self, attr_name, value)

        def env_method(self, method_name, *args, indices=None, **kwargs):
            return [getattr(self, method_name)(*args, **kwargs)
                    for _ in self._get_indices(indices)]

        def env_is_wrapped(self, wrapper_class, indices=None):
            return [False] * len(self._get_indices(indices))

    return GridSoccerVec
