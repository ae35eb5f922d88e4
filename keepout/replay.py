"""Rebuilding an environment by replaying its episode: the compiled engine and the MuJoCo
model cannot be pickled, so a copy is built from its arguments and made to play again the
seed and actions the original played (both environments, :mod:`keepout.task.env` and
:mod:`keepout.soccer.env`, pickle this way)."""

from __future__ import annotations

from typing import Any


def replay_episode(env: Any, history: tuple[int, list] | None, playing: list[str]) -> None:
    """Reset ``env`` to the episode's seed and step it through the episode's actions
    (``history``: seed and actions, None before the first reset; nothing is replayed when no
    agent is still ``playing``), then give it its own copy of the history."""
    if history is not None and playing:
        seed, steps = history
        env.reset(seed=seed)
        for actions in steps:
            env.step(actions)
    env._history = None if history is None else (history[0], list(history[1]))  # noqa: SLF001
