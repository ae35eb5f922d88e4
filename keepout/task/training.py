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
import shutil
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import NamedTuple

from keepout.atomic import naming, write_json_atomic, write_text_atomic
from keepout.learning import GraWoLF
from keepout.learning.policy import Learner as Player
from keepout.lock import FolderLock
from keepout.settings import check_fields, from_spec, require, require_all
from keepout.sim import WorldConfig
from keepout.task.config import KeepoutConfig
from keepout.task.players import is_learner, load_policy, make_player, policy_header
from keepout.task.rules import Outcome
from keepout.task.saved_policy import TaskSettings
from keepout.task.trial import SIDES, KeepoutMatch, TrialResult
from keepout.task.trial_hash import trial_hash

STATE_FORMAT = "keepout.training"
STATE_VERSION = 1


def settings_dict(config) -> dict:  # noqa: ANN001
    """A config with ``keepout``, ``realism`` and ``sensing`` fields as JSON, the two
    sensing fields left out when they are the thesis's."""
    spec = dataclasses.asdict(config)
    spec["keepout"] = config.keepout.to_dict()
    if config.realism == "thesis" and config.sensing == WorldConfig():
        del spec["realism"], spec["sensing"]
    return spec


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
    realism, sensing: the realism preset's name and world (:class:`TaskSettings`; left out
        of :meth:`to_dict` when the thesis's, so older runs' files read the same).
    """

    attacker: str = "wolf"
    defender: str = "wolf"
    trials: int = 300
    seed: int = 0
    checkpoint_every: int = 100
    keepout: KeepoutConfig = field(default_factory=KeepoutConfig)
    latency: float = 0.1
    position_noise: float = 0.002
    realism: str = "thesis"
    sensing: WorldConfig = field(default_factory=WorldConfig)

    def __post_init__(self) -> None:
        check_fields(self)
        require_all(self, ("attacker", "defender"), bool, "a player's name or a policy's path")
        require_all(self, ("trials", "checkpoint_every"), lambda n: n >= 1, "at least 1")
        require(self, "seed", self.seed >= 0, "a non-negative integer")
        require_all(self, ("latency", "position_noise"), lambda x: x >= 0, "non-negative")

    @property
    def task(self) -> TaskSettings:
        """The task and world settings, as a saved policy records them."""
        return TaskSettings(self.keepout, self.latency, self.position_noise, self.realism,
                            self.sensing)

    def world_config(self) -> WorldConfig:
        return self.task.world_config()

    def to_dict(self) -> dict:
        return settings_dict(self)

    @classmethod
    def from_dict(cls, spec: dict) -> TrainConfig:
        return from_spec(cls, spec, "training")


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


class Restored(NamedTuple):
    """What a checked checkpoint restores: trials done, learners by side, the log's text
    up to the checkpoint (None: no checkpoint yet, the log starts over)."""

    done: int
    learners: dict[str, GraWoLF]
    log: str | None


def checkpoint_name(side: str, trials: int) -> str:
    """A checkpoint file's name: the side and the trial count it was saved at."""
    return f"{side}-{trials:07d}.npz"


def check_state(path: Path, state: object, sides: set[str]) -> tuple[int, dict[str, str]]:
    """``(trials_done, files)`` of a checkpoint's state file, or an error naming what is
    wrong: an unknown format, a count that is not a non-negative integer, or files that
    are not exactly one per learning side, each named for its side and that count (which
    also keeps every one inside the checkpoint folder)."""
    if not isinstance(state, dict):
        raise ValueError(f"{path}: corrupt checkpoint state (not a JSON object)")
    if state.get("format") != STATE_FORMAT or state.get("version") != STATE_VERSION:
        raise ValueError(f"{path}: corrupt checkpoint state (unknown format or version: "
                         f"{state.get('format')!r} {state.get('version')!r})")
    done, files = state.get("trials_done"), state.get("files")
    if not isinstance(done, int) or isinstance(done, bool) or done < 0:
        raise ValueError(f"{path}: trials_done must be a non-negative integer, got {done!r}")
    if not isinstance(files, dict):
        raise ValueError(f"{path}: files must map sides to file names, got {files!r}")
    for side in sorted(sides - set(files)):
        raise ValueError(f"{path}: no checkpoint for the {side} learner")
    for side in sorted(set(files) - sides):
        raise ValueError(f"{path}: a checkpoint for {side!r}, which has no learner in this run")
    for side, name in files.items():
        if name != checkpoint_name(side, done):
            raise ValueError(f"{path}: names {name!r} for the {side} at trial {done}; "
                             f"expected {checkpoint_name(side, done)!r}")
    return done, files


def log_line_problem(line: bytes, k: int) -> str | None:
    """What is wrong with line ``k`` (from 0) of a log, or None."""
    if not line.endswith(b"\n"):
        return "cut off (no newline at its end)"
    try:
        record = json.loads(line)
    except ValueError:
        return "not valid JSON"
    if not isinstance(record, dict):
        return "not a JSON object"
    if record.get("trial") != k or isinstance(record.get("trial"), bool):
        return f"trial {record.get('trial')!r} where trial {k} belongs"
    return None


def remove(path: Path) -> None:
    """Delete a file or a whole folder (a stale temporary one)."""
    if path.is_dir() and not path.is_symlink():
        shutil.rmtree(path)
    else:
        path.unlink(missing_ok=True)


class Run:
    """A training run in ``folder``: fresh, or resumed from its last checkpoint.

    The folder is locked (:mod:`keepout.lock`) from construction to :meth:`close` (or the end
    of a ``with`` block, or the process), so a second run there is refused. Everything given
    and everything found on disk (settings, checkpoint state, learners, the log) is checked
    before anything in the folder is changed: a refusal leaves it exactly as it was.
    """

    def __init__(self, config: TrainConfig, folder: str | Path, resume: bool = False) -> None:
        self.folder = Path(folder)
        self.log_path = self.folder / "trials.jsonl"
        self.checkpoint_dir = self.folder / "checkpoint"
        self.config_path = self.folder / "config.json"
        self._lock: FolderLock | None = None
        if self.folder.exists() and not self.folder.is_dir():
            raise ValueError(f"{self.folder} is a file, not a folder")
        if resume and not self.config_path.is_file():
            raise ValueError(f"nothing to resume in {self.folder} (no config.json)")
        if not resume:
            self._refuse_existing()
        self.config = config
        self.match = KeepoutMatch(config.keepout, config.world_config())
        self.players = {side: make_player(getattr(config, side), side, config.keepout)
                        for side in SIDES}
        self.done = 0
        self._lock = FolderLock(self.folder)
        try:
            if resume:
                self.config = self._stored_config(config)
                restored = self._read_checkpoint()
            else:
                self._refuse_existing()  # again, now that no one else can start one
                restored = None
            self._commit(restored)
        except BaseException:
            self.close()
            raise

    def close(self) -> None:
        """Release the folder's lock (the process's exit releases it too)."""
        if self._lock is not None:
            self._lock.release()

    def __enter__(self) -> Run:
        return self

    def __exit__(self, *_exc) -> None:
        self.close()

    def _refuse_existing(self) -> None:
        if self.log_path.exists() or self.checkpoint_dir.exists():
            raise ValueError(f"{self.folder} already holds a run; use --resume or a new folder")

    def _stored_config(self, given: TrainConfig) -> TrainConfig:
        """The run's own settings, checked, with only ``trials`` taken from ``given``."""
        try:
            stored = TrainConfig.from_dict(json.loads(self.config_path.read_text()))
        except ValueError as error:  # JSONDecodeError and SettingError included
            raise ValueError(f"{self.config_path}: {error}") from None
        if dataclasses.replace(stored, trials=given.trials) != given:
            raise ValueError(f"{self.config_path} differs from the settings given; resume "
                             f"with the same settings (only --trials may change)")
        return dataclasses.replace(stored, trials=given.trials)

    # -- checkpoints ----------------------------------------------------------------------
    def _learners(self) -> dict[str, GraWoLF]:
        return {side: p for side, p in self.players.items() if is_learner(p)}

    def checkpoint(self) -> None:
        """Save learners under names stamped with the trial count, then point the state
        file at them (the atomic step), then drop older files and any temporary file a
        killed write left."""
        files = {}
        for side, learner in self._learners().items():
            name = checkpoint_name(side, self.done)
            learner.save(self.checkpoint_dir / name,
                         {**policy_header(side, self.config.task), "trials": self.done})
            files[side] = name
        write_json_atomic(self.checkpoint_dir / "state.json", {
            "format": STATE_FORMAT, "version": STATE_VERSION,
            "trials_done": self.done, "files": files,
        })
        keep = set(files.values()) | {"state.json"}
        for path in self.checkpoint_dir.iterdir():
            if path.name not in keep:
                remove(path)

    def _read_checkpoint(self) -> Restored:
        """The checkpoint's trial count, learners and the log lines it vouches for, each
        checked; nothing is changed."""
        state_path = self.checkpoint_dir / "state.json"
        if not state_path.is_file():
            return Restored(0, {}, None)  # killed before the first checkpoint: start over
        try:
            state = json.loads(state_path.read_text())
        except ValueError as error:
            raise ValueError(f"{state_path}: corrupt checkpoint state ({error})") from None
        done, files = check_state(state_path, state, set(self._learners()))
        if done > self.config.trials:
            raise ValueError(f"{state_path}: {done} trials are done, more than the "
                             f"{self.config.trials} asked for; give --trials {done} or more")
        learners = {}
        for side, name in files.items():
            path = self.checkpoint_dir / name
            if path.resolve().parent != self.checkpoint_dir.resolve():
                raise ValueError(f"{state_path}: {name} lies outside {self.checkpoint_dir}")
            learner = load_policy(path, side, self.config.keepout)
            if learner.config != self.players[side].config:
                raise ValueError(f"{path}: a learner of other settings than this run's "
                                 f"{getattr(self.config, side)} {side}")
            if learner.extra.get("trials", done) != done:
                raise ValueError(f"{path}: saved at trial {learner.extra.get('trials')!r}, "
                                 f"but {state_path} says {done}")
            learners[side] = learner
        return Restored(done, learners, self._checked_log(done))

    def _checked_log(self, lines: int) -> str:
        """The first ``lines`` records of the log, checked: each parses as one JSON object
        ending in a newline, and their trial indices run 0..lines-1. Later lines (trials
        after the checkpoint, a line cut off by a kill) are replayed, so they go."""
        if not self.log_path.exists():
            if lines:
                raise ValueError(f"{self.log_path} is missing but the checkpoint is at "
                                 f"trial {lines}")
            return ""
        kept = self.log_path.read_bytes().splitlines(keepends=True)[:lines]
        if len(kept) < lines:
            raise ValueError(f"{self.log_path} has {len(kept)} trials, checkpoint has {lines}")
        for k, line in enumerate(kept):
            problem = log_line_problem(line, k)
            if problem:
                raise ValueError(f"{self.log_path}, line {k + 1}: {problem}; the checkpoint "
                                 f"is at trial {lines}, so this line should be intact "
                                 f"(nothing was changed)")
        return b"".join(kept).decode()

    def _commit(self, restored: Restored | None) -> None:
        """Every check has passed: bring the folder to the restored state."""
        if restored is not None:
            self.players.update(restored.learners)
            self.done = restored.done
            if restored.log is None:
                self.log_path.unlink(missing_ok=True)
            elif (not self.log_path.exists()
                  or restored.log.encode() != self.log_path.read_bytes()):
                write_text_atomic(self.log_path, restored.log)
        write_json_atomic(self.config_path, self.config.to_dict())
        for path in self.folder.glob(".*.tmp"):
            remove(path)  # left by a write that was killed
        if self.checkpoint_dir.is_dir():  # files a killed or failed checkpoint left
            keep = {checkpoint_name(side, self.done) for side in self._learners()}
            keep |= {"state.json"} if (self.checkpoint_dir / "state.json").is_file() else set()
            for path in self.checkpoint_dir.iterdir():
                if path.name not in keep:
                    remove(path)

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
                with naming(self.log_path):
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
            learner.save(path, policy_header(side, config.task))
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
