"""Headless keepout training: two players, many trials, a per-trial log, checkpoints.

A run lives in one folder::

    config.json         the run's exact configuration (written first)
    trials.jsonl        one JSON object per trial (outcome, time, discounted reward, ...,
                        and a hash of its exact bits: keepout.task.trial_hash)
    checkpoint/         learners and a state file, replaced atomically every N trials
    attacker.npz, defender.npz   the final learners (when that side learns)

Trial ``k`` is seeded by ``[seed, k]`` alone, and checkpoints hold the learners' complete
state, so a killed run resumed from its last checkpoint ends exactly as an uninterrupted
one would.
"""

from __future__ import annotations

import dataclasses
import json
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from keepout.atomic import write_json_atomic, write_text_atomic
from keepout.learning import GraWoLF
from keepout.learning.policy import Agent as Player
from keepout.sim import WorldConfig
from keepout.task.config import KeepoutConfig
from keepout.task.players import is_learner, make_player, policy_header
from keepout.task.rules import Outcome
from keepout.task.trial import SIDES, KeepoutMatch, TrialResult
from keepout.task.trial_hash import trial_hash

STATE_FORMAT = "keepout.training"
STATE_VERSION = 1


@dataclass(frozen=True)
class TrainConfig:
    """Attributes:
    attacker, defender: player specs (wolf, fast, slow, challenger, random, a scripted
        name, or a saved policy's path, which stays frozen).
    trials: trials to play.
    seed: trial ``k`` is seeded by ``[seed, k]``.
    checkpoint_every: trials between checkpoints.
    keepout: the task's rules and representation.
    latency: total latency, s (split 2/3 observation, 1/3 command).
    position_noise: camera position noise, m.
    """

    attacker: str = "wolf"
    defender: str = "wolf"
    trials: int = 300
    seed: int = 0
    checkpoint_every: int = 100
    keepout: KeepoutConfig = field(default_factory=KeepoutConfig)
    latency: float = 0.1
    position_noise: float = 0.002

    def __post_init__(self) -> None:
        if self.trials < 1:
            raise ValueError(f"trials must be at least 1, got {self.trials}")
        if self.checkpoint_every < 1:
            raise ValueError(f"checkpoint_every must be at least 1, got {self.checkpoint_every}")

    def world_config(self) -> WorldConfig:
        return WorldConfig(position_noise=self.position_noise,
                           observation_latency=self.latency * 2 / 3,
                           command_latency=self.latency / 3)

    def to_dict(self) -> dict:
        spec = dataclasses.asdict(self)
        spec["keepout"] = self.keepout.to_dict()
        return spec

    @classmethod
    def from_dict(cls, spec: dict) -> TrainConfig:
        spec = dict(spec)
        spec["keepout"] = KeepoutConfig.from_dict(spec.get("keepout", {}))
        unknown = sorted(set(spec) - set(cls.__dataclass_fields__))
        if unknown:
            raise ValueError(f"unknown training settings: {', '.join(unknown)}")
        return cls(**spec)


@dataclass(frozen=True)
class TrainSummary:
    folder: Path
    trials: int
    success_rate: float  # over all trials
    recent_success_rate: float  # over the last min(500, trials) trials
    mean_return: float  # the attacker's mean discounted reward over all trials
    policies: dict[str, Path]


def trial_record(k: int, result: TrialResult, players: dict[str, Player],
                 before: dict[str, tuple[int, int]]) -> dict:
    """One line of ``trials.jsonl``: what happened and how each learner learnt."""
    record = {
        "trial": k,
        "outcome": result.outcome.value,
        "time": round(result.duration, 6),
        "attacker_return": result.attacker_return,
    }
    for side in SIDES:
        record[f"{side}_decisions"] = result.decisions[side]
        record[f"{side}_entropy"] = result.mean_entropy[side]
        player = players[side]
        if is_learner(player):
            updates = player.updates - before[side][0]
            winning = player.winning_updates - before[side][1]
            record[f"{side}_winning_fraction"] = winning / updates if updates else None
    return record


class Run:
    """A training run in ``folder``: fresh, or resumed from its last checkpoint."""

    def __init__(self, config: TrainConfig, folder: str | Path, resume: bool = False) -> None:
        self.folder = Path(folder)
        self.log_path = self.folder / "trials.jsonl"
        self.checkpoint_dir = self.folder / "checkpoint"
        config_path = self.folder / "config.json"
        if resume:
            if not config_path.is_file():
                raise ValueError(f"nothing to resume in {self.folder} (no config.json)")
            stored = TrainConfig.from_dict(json.loads(config_path.read_text()))
            if dataclasses.replace(stored, trials=config.trials) != config:
                raise ValueError(f"{config_path} differs from the settings given; resume "
                                 f"with the same settings (only --trials may change)")
            config = dataclasses.replace(stored, trials=config.trials)
        elif self.log_path.exists() or self.checkpoint_dir.exists():
            raise ValueError(f"{self.folder} already holds a run; use --resume or a new folder")
        self.config = config
        self.match = KeepoutMatch(config.keepout, config.world_config())
        self.players = {side: make_player(getattr(config, side), side, config.keepout)
                        for side in SIDES}
        self.done = 0
        if resume:
            self._restore()
        write_json_atomic(config_path, config.to_dict())

    # -- checkpoints ----------------------------------------------------------------------
    def _learners(self) -> dict[str, GraWoLF]:
        return {side: p for side, p in self.players.items() if is_learner(p)}

    def checkpoint(self) -> None:
        """Save learners under names stamped with the trial count, then point the state
        file at them (the atomic step), then drop older files."""
        files = {}
        for side, learner in self._learners().items():
            name = f"{side}-{self.done:07d}.npz"
            learner.save(self.checkpoint_dir / name, policy_header(side, self.config.keepout))
            files[side] = name
        write_json_atomic(self.checkpoint_dir / "state.json", {
            "format": STATE_FORMAT, "version": STATE_VERSION,
            "trials_done": self.done, "files": files,
        })
        keep = set(files.values()) | {"state.json"}
        for path in self.checkpoint_dir.iterdir():
            if path.name not in keep and not path.name.startswith("."):
                path.unlink()

    def _restore(self) -> None:
        state_path = self.checkpoint_dir / "state.json"
        if not state_path.is_file():
            self.log_path.unlink(missing_ok=True)  # killed before the first checkpoint
            return
        try:
            state = json.loads(state_path.read_text())
            if state.get("format") != STATE_FORMAT or state.get("version") != STATE_VERSION:
                raise ValueError("unknown format or version")
            done, files = int(state["trials_done"]), dict(state["files"])
        except (ValueError, KeyError, TypeError) as error:
            raise ValueError(f"{state_path}: corrupt checkpoint state ({error})") from error
        for side in self._learners():
            if side not in files:
                raise ValueError(f"{state_path}: no checkpoint for the {side} learner")
            self.players[side] = GraWoLF.load(self.checkpoint_dir / files[side])
        self.done = done
        self._truncate_log(done)

    def _truncate_log(self, lines: int) -> None:
        """Keep the first ``lines`` records: trials after the checkpoint are replayed."""
        if not self.log_path.exists():
            if lines:
                raise ValueError(f"{self.log_path} is missing but the checkpoint is at "
                                 f"trial {lines}")
            return
        kept = self.log_path.read_text().splitlines(keepends=True)[:lines]
        if len(kept) < lines:
            raise ValueError(f"{self.log_path} has {len(kept)} trials, checkpoint has {lines}")
        write_text_atomic(self.log_path, "".join(kept))

    # -- training -------------------------------------------------------------------------
    def train(self, on_trial: Callable[[int, dict], None] | None = None) -> TrainSummary:
        """Play the remaining trials; ``on_trial(k, record)`` after each (progress bars)."""
        config = self.config
        self.folder.mkdir(parents=True, exist_ok=True)
        with self.log_path.open("a") as log:
            while self.done < config.trials:
                k = self.done
                before = {side: (getattr(p, "updates", 0), getattr(p, "winning_updates", 0))
                          for side, p in self.players.items()}
                result = self.match.run_trial(self.players, [config.seed, k])
                record = trial_record(k, result, self.players, before)
                record["hash"] = trial_hash(result, self.match.world.true_poses(), self.players)
                log.write(json.dumps(record) + "\n")
                log.flush()
                self.done += 1
                if self.done % config.checkpoint_every == 0 or self.done == config.trials:
                    self.checkpoint()
                if on_trial is not None:
                    on_trial(k, record)
        policies = {}
        for side, learner in self._learners().items():
            path = self.folder / f"{side}.npz"
            learner.save(path, policy_header(side, config.keepout))
            policies[side] = path
        return self.summary(policies)

    def summary(self, policies: dict[str, Path]) -> TrainSummary:
        records = read_log(self.log_path)
        scored = [r["outcome"] == Outcome.SCORED.value for r in records]
        recent = scored[-500:]
        return TrainSummary(
            folder=self.folder,
            trials=len(records),
            success_rate=sum(scored) / len(scored),
            recent_success_rate=sum(recent) / len(recent),
            mean_return=sum(r["attacker_return"] for r in records) / len(records),
            policies=policies,
        )


def read_log(path: str | Path) -> list[dict]:
    """The records of a ``trials.jsonl`` file."""
    with Path(path).open() as handle:
        return [json.loads(line) for line in handle if line.strip()]


class RunningRate:
    """Success rate over the last ``window`` trials, for progress displays."""

    def __init__(self, window: int = 100) -> None:
        self._recent: deque[bool] = deque(maxlen=window)

    def add(self, scored: bool) -> float:
        self._recent.append(scored)
        return sum(self._recent) / len(self._recent)
