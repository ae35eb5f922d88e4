"""A playbook that adapts over one match and persists with it (§7.2.4, §7.3).

The match asks :meth:`MatchPlaybook.select` for a play whenever the previous one ended,
and reports the result with :meth:`MatchPlaybook.finish`. After every finished play the
state -- the weights, every play run so far with its selection probability and result, and
the selection generator's state -- is written atomically to ``playbook.json`` in the match's
folder. Opening a folder that holds one resumes it: a match stopped and started again makes
the same selections, and ends with the same weights, as one that ran through (a play that
was selected but not finished when the match stopped is selected again, from the same
generator state).
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType

import numpy as np

from keepout.atomic import write_json_atomic
from keepout.soccer.play import Result
from keepout.soccer.playbook import (
    DEFAULT_MIN_WEIGHT,
    AdaptationRule,
    CompetitionRule,
    NormalizedRule,
    Playbook,
    load_playbook,
)
from keepout.soccer.view import TeamView

STATE_FILE = "playbook.json"
STATE_FORMAT = "keepout.playbook-match"
#: The adaptation rules by the name a match folder records.
RULES: Mapping[str, AdaptationRule] = MappingProxyType({
    "normalized": NormalizedRule(), "competition": CompetitionRule()})


@dataclass(frozen=True)
class PlayRun:
    """One play of the match: its name, the probability it was selected with, its result."""

    play: str
    probability: float
    result: Result


class MatchPlaybook:
    """The playbook of one match; build it with :meth:`open`."""

    def __init__(self, playbook: Playbook, rule: str, folder: Path, seed: int,
                 rng: np.random.Generator, history: tuple[PlayRun, ...] = ()) -> None:
        if rule not in RULES:
            raise ValueError(f"unknown adaptation rule {rule!r} (one of {', '.join(RULES)})")
        self.playbook = playbook
        self.rule = rule
        self.folder = Path(folder)
        self.seed = seed
        self.rng = rng
        self.history = history
        self.pending: tuple[int, float] | None = None

    @classmethod
    def open(cls, plays: str | os.PathLike, folder: str | os.PathLike, *,
             rule: str = "normalized", seed: int = 0,
             min_weight: float = DEFAULT_MIN_WEIGHT) -> MatchPlaybook:
        """The playbook in the folder ``plays`` for a match kept in ``folder``: resumed from
        ``folder/playbook.json`` when it exists (its plays and rule must match), else fresh
        from the playbook's own weights and a generator seeded with ``seed``."""
        if rule not in RULES:
            raise ValueError(f"unknown adaptation rule {rule!r} (one of {', '.join(RULES)})")
        book = load_playbook(plays, min_weight)
        folder = Path(folder)
        path = folder / STATE_FILE
        if not path.exists():
            return cls(book, rule, folder, seed, np.random.default_rng(seed))
        state = _read_state(path)
        if tuple(state["plays"]) != book.names:
            raise ValueError(f"{path}: a match of plays {state['plays']}, not this playbook's "
                             f"{list(book.names)}; use another match folder")
        if state["rule"] != rule:
            raise ValueError(f"{path}: a match adapting by the {state['rule']} rule, not "
                             f"{rule}; use another match folder")
        rng = np.random.default_rng()
        try:
            rng.bit_generator.state = state["rng"]
            history = tuple(PlayRun(str(r["play"]), float(r["probability"]),
                                    Result(r["result"])) for r in state["history"])
            weights = np.array(state["weights"], dtype=float)
            resumed = Playbook(book.plays, weights, float(state["min_weight"]))
        except (TypeError, ValueError, KeyError) as error:
            raise ValueError(f"{path}: damaged match playbook ({error})") from None
        return cls(resumed, rule, folder, int(state["seed"]), rng, history)

    def select(self, view: TeamView) -> int:
        """The index of the next play among those applicable on ``view``."""
        if self.pending is not None:
            raise RuntimeError("a play is already running: finish it before selecting")
        self.pending = self.playbook.select(view, self.rng)
        return self.pending[0]

    def finish(self, result: Result) -> Path:
        """Adapt to the running play's ``result`` and save the match's state atomically."""
        if self.pending is None:
            raise RuntimeError("no play is running: select one first")
        index, probability = self.pending
        self.playbook = self.playbook.adapted(index, probability, Result(result),
                                              RULES[self.rule])
        self.history += (PlayRun(self.playbook.names[index], probability, Result(result)),)
        self.pending = None
        return self.save()

    def save(self) -> Path:
        """Write the state (not a pending selection) to ``folder/playbook.json``."""
        return write_json_atomic(self.folder / STATE_FILE, {
            "format": STATE_FORMAT, "plays": list(self.playbook.names), "rule": self.rule,
            "seed": self.seed, "min_weight": self.playbook.min_weight,
            "weights": [float(w) for w in self.playbook.weights],
            "history": [{"play": r.play, "probability": r.probability,
                         "result": r.result.value} for r in self.history],
            "rng": self.rng.bit_generator.state})


def _read_state(path: Path) -> dict:
    try:
        state = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as error:
        raise ValueError(f"{path}: cannot read the match playbook ({error})") from None
    keys = {"plays", "rule", "seed", "min_weight", "weights", "history", "rng"}
    if not isinstance(state, dict) or state.get("format") != STATE_FORMAT \
            or not keys <= set(state):
        raise ValueError(f"{path}: not a {STATE_FORMAT} file")
    return state
