"""Keepout's three evaluations (§6.4.2; Figures 6.8, 6.9, 6.10) as tasks for the runner.

Task kinds, each an independent run in its own folder:

* ``selfplay``: an algorithm (WoLF, Fast, Slow) against itself for ``train_trials``,
  freezing copies of both policies at every ``freeze_at`` count (``frozen-NNNNN/``). It
  trains in segments on :class:`keepout.task.training.Run`, which checkpoints and resumes,
  so a retried task continues from its last checkpoint.
* ``challenger``: a GraWoLF challenger at the fixed rate δ_l trained against one frozen
  policy for ``challenger_trials``, then ``eval_trials`` of the frozen policy against it.
* ``pairing``: ``eval_trials`` of LL v. R, LL v. LL or R v. LL with frozen final policies.

The learning curve needs no task of its own: it reads the self-play runs' trial logs.
Seeds: run ``r`` of every algorithm uses the same self-play seed (common random numbers
across algorithms); every other seed is derived from (seed, purpose, run, ...) with a
``numpy.random.SeedSequence``, so no two tasks share a stream.
"""

from __future__ import annotations

import dataclasses
import json
import os
import shutil
import tempfile
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from keepout.experiments.experiment import Experiment
from keepout.experiments.files import write_json_atomic
from keepout.experiments.plots import LABEL, Bars, Curves, bar_figure, curve_figure
from keepout.experiments.runner import Report, Task, input_folder, path_in_result, stored_path
from keepout.experiments.stats import Claim, Sample, claim, group, paired_claim, sample
from keepout.experiments.thesis import (
    MOST_PROBABLE_ACTION,
    WINNING_RATE,
    Beside,
    beside,
    not_measured,
    unstated,
)
from keepout.settings import check_fields, from_spec, require, require_all
from keepout.sim.config import WorldConfig
from keepout.task.config import KeepoutConfig

SIDES = ("attacker", "defender")
PAIRINGS = {"LL v. R": ("LL", "R"), "LL v. LL": ("LL", "LL"), "R v. LL": ("R", "LL")}


@dataclass(frozen=True)
class KeepoutExperimentConfig:
    """Attributes (defaults: the thesis's full sizes, §6.4.2):
    algorithms: learners compared (wolf, fast, slow).
    runs: independent self-play runs per algorithm (10).
    seed: base seed of the whole sweep.
    train_trials: self-play trials (4,000).
    freeze_at: self-play trial counts at which policies are frozen and challenged
        (3,000, 3,500, 4,000; values averaged).
    challenger_trials: trials a challenger trains (4,000).
    eval_trials: trials of every evaluation (1,000).
    block: trials per block of the learning curve (50).
    checkpoint_every: trials between checkpoints of every training run.
    keepout: the task's rules and representation.
    latency: total latency, s.
    position_noise: camera position noise, m.
    realism, sensing: the realism preset's name and world (left out of the files when the
        thesis's).
    """

    algorithms: tuple[str, ...] = ("wolf", "fast", "slow")
    runs: int = 10
    seed: int = 0
    train_trials: int = 4000
    freeze_at: tuple[int, ...] = (3000, 3500, 4000)
    challenger_trials: int = 4000
    eval_trials: int = 1000
    block: int = 50
    checkpoint_every: int = 500
    keepout: KeepoutConfig = field(default_factory=KeepoutConfig)
    latency: float = 0.1
    position_noise: float = 0.002
    realism: str = "thesis"
    sensing: WorldConfig = field(default_factory=WorldConfig)

    def __post_init__(self) -> None:
        check_fields(self)
        require(self, "algorithms", bool(self.algorithms)
                and set(self.algorithms) <= {"wolf", "fast", "slow"},
                "a list of wolf, fast, slow")
        require_all(self, ("runs", "train_trials", "challenger_trials", "eval_trials", "block",
                           "checkpoint_every"), lambda n: n >= 1, "at least 1")
        require(self, "seed", self.seed >= 0, "a non-negative integer")
        require_all(self, ("latency", "position_noise"), lambda x: x >= 0, "non-negative")
        require(self, "freeze_at", bool(self.freeze_at)
                and all(0 < k <= self.train_trials for k in self.freeze_at),
                f"a list of trial counts in 1..train_trials ({self.train_trials})")

    def to_dict(self) -> dict:
        from keepout.task.training import settings_dict

        spec = settings_dict(self)
        spec["algorithms"], spec["freeze_at"] = list(self.algorithms), list(self.freeze_at)
        return spec

    @property
    def task(self):  # noqa: ANN201
        """The :class:`~keepout.task.saved_policy.TaskSettings` every run plays under."""
        from keepout.task.saved_policy import TaskSettings

        return TaskSettings(self.keepout, self.latency, self.position_noise, self.realism,
                            self.sensing)

    @classmethod
    def from_dict(cls, spec: dict) -> KeepoutExperimentConfig:
        return from_spec(cls, spec, "keepout experiment")

    def train_config(self, attacker: str, defender: str, trials: int, seed: int) -> dict:
        """A :class:`keepout.task.training.TrainConfig` as JSON, for a task's params."""
        from keepout.task.training import TrainConfig

        return TrainConfig(attacker=attacker, defender=defender, trials=trials, seed=seed,
                           checkpoint_every=self.checkpoint_every, keepout=self.keepout,
                           latency=self.latency, position_noise=self.position_noise,
                           realism=self.realism, sensing=self.sensing).to_dict()


def derive_seed(*parts: int) -> int:
    """An independent 31-bit seed for the stream named by ``parts``."""
    return int(np.random.SeedSequence(list(parts)).generate_state(1)[0] >> 1)


PURPOSE = {"challenger": 1, "challenger-eval": 2, "pairing": 3}


# -- task functions (run in Ray workers) ---------------------------------------------------
def _copy_policies(folder: Path, target: Path) -> None:
    """Copy the run's final policies into ``target`` as one atomic directory rename."""
    tmp = Path(tempfile.mkdtemp(dir=folder, prefix=f".{target.name}.", suffix=".tmp"))
    for side in SIDES:
        shutil.copyfile(folder / f"{side}.npz", tmp / f"{side}.npz")
    os.replace(tmp, target)


def _frozen_dir(folder: Path, trials: int) -> Path:
    return folder / f"frozen-{trials:05d}"


def selfplay_task(params: dict, folder: Path, report: Report, inputs: dict) -> dict:
    """Self-play with frozen copies at each freeze point; resumes from its checkpoint."""
    from keepout.learning import GraWoLF
    from keepout.task.training import Run, TrainConfig, read_log

    config = TrainConfig.from_dict(params["train"])
    for target in sorted(set(params["freeze_at"]) | {config.trials}):
        if all((_frozen_dir(folder, target) / f"{s}.npz").is_file() for s in SIDES):
            continue
        with Run(dataclasses.replace(config, trials=target), folder,
                 resume=(folder / "config.json").is_file()) as run:
            run.train(on_trial=lambda k, _record: report(k + 1))
            _copy_policies(folder, _frozen_dir(folder, target))
    records = read_log(folder / "trials.jsonl")
    final = _frozen_dir(folder, config.trials)
    return {
        "frozen": {str(k): {s: path_in_result(folder, _frozen_dir(folder, k) / f"{s}.npz")
                            for s in SIDES}
                   for k in params["freeze_at"]},
        "final": {s: path_in_result(folder, final / f"{s}.npz") for s in SIDES},
        "returns": [r["attacker_return"] for r in records],
        "scored": [r["outcome"] == "scored" for r in records],
        "winning_fraction": {s: GraWoLF.load(final / f"{s}.npz").stats().winning_fraction
                             for s in SIDES},
    }


class _Peaks:
    """A player that notes, at each of its decisions, its policy's largest probability
    (§6.4.2's "most probable action in any state visited"); the rest is the player's."""

    def __init__(self, player) -> None:  # noqa: ANN001 (any keepout player)
        self._player, self.peaks = player, []

    def act(self, features: np.ndarray, rng: np.random.Generator) -> int:
        action = self._player.act(features, rng)
        decision = self._player.last_decision
        if decision is not None:
            self.peaks.append(float(np.max(decision.probabilities)))
        return action

    def __getattr__(self, name: str):  # noqa: ANN204
        return getattr(self._player, name)


def _evaluate(train: dict, attacker: str, defender: str, trials: int, seed: int,
              report: Report, offset: int, peaks: bool = False) -> dict:
    """Frozen players' evaluation as a result dict (mean, sd, n of the attacker's return);
    with ``peaks``, also each side's mean largest action probability over its decisions
    (``most_probable``)."""
    from keepout.task.evaluate import evaluate
    from keepout.task.players import make_player
    from keepout.task.training import TrainConfig
    from keepout.task.trial import KeepoutMatch

    config = TrainConfig.from_dict(train)
    match = KeepoutMatch(config.keepout, config.world_config())
    players = {"attacker": make_player(attacker, "attacker", config.keepout),
               "defender": make_player(defender, "defender", config.keepout)}
    if peaks:
        players = {side: _Peaks(player) for side, player in players.items()}
    count = [offset]

    def progress(_result) -> None:
        count[0] += 1
        report(count[0])

    evaluation = evaluate(match, players, trials, seed, progress)
    returns = np.array([r.attacker_return for r in evaluation.results])
    out = {"value": float(returns.mean()), "sd": float(returns.std(ddof=1)) if trials > 1
           else 0.0, "n": trials, "success": evaluation.success.mean}
    if peaks:
        out["most_probable"] = {side: float(np.mean(p.peaks)) if p.peaks else None
                                for side, p in players.items()}
    return out


def challenger_task(params: dict, folder: Path, report: Report, inputs: dict) -> dict:
    """Train a challenger against one frozen policy, then evaluate the pair."""
    from keepout.task.training import Run, TrainConfig

    selfplay = input_folder(folder, params["selfplay"])
    side = params["side"]
    frozen = stored_path(selfplay,
                         inputs[params["selfplay"]]["frozen"][str(params["freeze"])][side])
    other = "defender" if side == "attacker" else "attacker"
    players = {side: str(frozen), other: "challenger"}
    train = {**params["train"], **players}
    run_folder = folder / "challenger"
    resume = (run_folder / "config.json").is_file()
    if resume:
        _repoint(run_folder / "config.json", side, str(frozen))
    with Run(TrainConfig.from_dict(train), run_folder, resume=resume) as run:
        summary = run.train(on_trial=lambda k, _record: report(k + 1))
    players[other] = str(summary.policies[other])
    result = _evaluate(params["train"], players["attacker"], players["defender"],
                       params["eval_trials"], params["eval_seed"], report, summary.trials)
    return {**result, "frozen": path_in_result(folder, frozen),
            "challenger": path_in_result(folder, summary.policies[other])}


def _repoint(config_path: Path, side: str, frozen: str) -> None:
    """Name the frozen policy where it lies now in a challenger run's stored settings (its
    training run names players by path). Which policy it is, the task's settings fix
    (self-play key, freeze point, side), and the runner has checked them, so a sweep that
    moved resumes rather than refusing a path that changed."""
    spec = json.loads(config_path.read_text())
    if spec.get(side) != frozen:
        write_json_atomic(config_path, {**spec, side: frozen})


def pairing_task(params: dict, folder: Path, report: Report, inputs: dict) -> dict:
    """Evaluate LL v. R, LL v. LL or R v. LL with the self-play run's final policies."""
    selfplay = input_folder(folder, params["selfplay"])
    final = {side: str(stored_path(selfplay, path))
             for side, path in inputs[params["selfplay"]]["final"].items()}
    spec = {side: final[side] if who == "LL" else "random"
            for side, who in zip(SIDES, PAIRINGS[params["pairing"]], strict=True)}
    return _evaluate(params["train"], spec["attacker"], spec["defender"], params["trials"],
                     params["seed"], report, 0, peaks=params["pairing"] == "LL v. LL")


# -- task lists ----------------------------------------------------------------------------
def selfplay_key(algorithm: str, run: int) -> str:
    return f"selfplay-{algorithm}-r{run:02d}"


def selfplay_tasks(cfg: KeepoutExperimentConfig) -> list[Task]:
    return [Task(selfplay_key(alg, r), selfplay_task,
                 {"kind": "selfplay", "algorithm": alg, "run": r,
                  "train": cfg.train_config(alg, alg, cfg.train_trials, cfg.seed + r),
                  "freeze_at": sorted(cfg.freeze_at)},
                 cfg.train_trials)
            for alg in cfg.algorithms for r in range(cfg.runs)]


def challenger_tasks(cfg: KeepoutExperimentConfig) -> list[Task]:
    tasks = selfplay_tasks(cfg)
    for a, alg in enumerate(cfg.algorithms):
        for r in range(cfg.runs):
            for freeze in sorted(cfg.freeze_at):
                for s, side in enumerate(SIDES):
                    parts = (cfg.seed, a, r, freeze, s)
                    tasks.append(Task(
                        f"challenger-{alg}-r{r:02d}-{freeze:05d}-{side}", challenger_task,
                        {"kind": "challenger", "algorithm": alg, "run": r,
                         "selfplay": selfplay_key(alg, r),
                         "freeze": freeze, "side": side,
                         "train": cfg.train_config("random", "random", cfg.challenger_trials,
                                                   derive_seed(PURPOSE["challenger"], *parts)),
                         "eval_trials": cfg.eval_trials,
                         "eval_seed": derive_seed(PURPOSE["challenger-eval"], *parts)},
                        cfg.challenger_trials + cfg.eval_trials, (selfplay_key(alg, r),)))
    return tasks


def improvement_tasks(cfg: KeepoutExperimentConfig) -> list[Task]:
    tasks = selfplay_tasks(cfg)
    for a, alg in enumerate(cfg.algorithms):
        for r in range(cfg.runs):
            for p, pairing in enumerate(PAIRINGS):
                tasks.append(Task(
                    f"pairing-{alg}-r{r:02d}-{pairing.replace(' v. ', 'v')}", pairing_task,
                    {"kind": "pairing", "algorithm": alg, "run": r,
                     "selfplay": selfplay_key(alg, r), "pairing": pairing,
                     "train": cfg.train_config("random", "random", cfg.eval_trials, cfg.seed),
                     "trials": cfg.eval_trials,
                     "seed": derive_seed(PURPOSE["pairing"], cfg.seed, a, r, p)},
                    cfg.eval_trials, (selfplay_key(alg, r),)))
    return tasks


# -- rows, figures, claims -----------------------------------------------------------------
def _evaluation(rows: list[dict]) -> list[tuple[float, float, int]]:
    return [(float(r["value"]), float(r["sd"]), int(r["n"])) for r in rows]


def challenger_rows(cfg: KeepoutExperimentConfig, results: dict[str, dict]) -> list[dict]:
    rows = []
    for task in challenger_tasks(cfg):
        if task.params["kind"] != "challenger":
            continue
        p, res = task.params, results[task.key]
        selfplay = results[p["selfplay"]]
        rows.append({"algorithm": p["algorithm"], "run": p["run"], "side": p["side"],
                     "freeze": p["freeze"], "value": res["value"],
                     "sd": res["sd"], "n": res["n"], "success": res["success"],
                     # the self-play run's final policy of this side (§6.4.2's 92% v. 85%)
                     "winning_fraction": selfplay["winning_fraction"][p["side"]]})
    return rows


def _winning(rows: list[dict], algorithm: str, side: str) -> Sample:
    """The fraction of updates at the winning rate, one value per self-play run."""
    by_run = {int(r["run"]): float(r["winning_fraction"]) for r in rows
              if r["algorithm"] == algorithm and r["side"] == side}
    return sample(list(by_run.values()))


def _per_run(rows: list[dict], **match) -> list[tuple[float, float, int]]:
    """Each run's value averaged over its freeze points (the thesis averages them), with
    the sd and count of its pooled trials."""
    runs: dict[int, list[dict]] = defaultdict(list)
    for row in rows:
        if all(row[k] == v for k, v in match.items()):
            runs[int(row["run"])].append(row)
    out = []
    for group_rows in runs.values():
        values = _evaluation(group_rows)
        n = sum(v[2] for v in values)
        mean = sum(v[0] * v[2] for v in values) / n
        second = sum(v[2] * (v[1] ** 2 + v[0] ** 2) for v in values) / n
        out.append((mean, float(np.sqrt(max(second - mean**2, 0.0) * n / max(n - 1, 1))), n))
    return out


def challenger_figures(cfg: KeepoutExperimentConfig, rows: list[dict], folder: Path
                       ) -> list[Path]:
    panels = []
    for side, note in (("defender", "lower is better"), ("attacker", "higher is better")):
        values = {}
        for alg in cfg.algorithms:
            s = group(_per_run(rows, side=side, algorithm=alg))
            values[LABEL[alg]] = [(s.mean, s.half_width)]
        panels.append(Bars(f"{side} policies ({note})", ["v. challenger"], values,
                           "attacker's expected discounted reward", VALUE_RANGE))
    figures = [bar_figure(folder / "challengers.png", panels,
                          "Keepout: results against challengers (cf. Figure 6.8)")]
    if "wolf" in cfg.algorithms:
        summaries = [_winning(rows, "wolf", side) for side in SIDES]
        panel = Bars(f"WoLF in self-play ({cfg.train_trials:,} trials)", list(SIDES),
                     {"WoLF": [(s.mean, s.half_width) for s in summaries]},
                     "fraction of updates at the winning rate δ_w", (0.0, 1.0),
                     thesis={"WoLF": [WINNING_RATE[side].value for side in SIDES]})
        figures.append(bar_figure(folder / "winning_rate.png", [panel],
                                  "Keepout: use of the winning rate (§6.4.2)"))
    return figures


def challenger_claims(cfg: KeepoutExperimentConfig, rows: list[dict]) -> list[Claim]:
    claims = []
    if "wolf" not in cfg.algorithms:
        return claims

    def of(side: str, alg: str):
        return group(_per_run(rows, side=side, algorithm=alg))

    for other in ("fast", "slow"):
        if other in cfg.algorithms:
            claims.append(claim(
                "6.4.2 Fig. 6.8", f"WoLF's defender is more robust than {LABEL[other]}'s "
                "(lower value v. its challenger)", "holds, significant",
                "WoLF", of("defender", "wolf"), "<", LABEL[other],
                of("defender", other)))
    if "fast" in cfg.algorithms:
        claims.append(claim(
            "6.4.2 Fig. 6.8", "WoLF's attacker is more robust than Fast's (higher value v. "
            "its challenger)", "holds, significant", "WoLF", of("attacker", "wolf"), ">",
            "Fast", of("attacker", "fast")))
    if "slow" in cfg.algorithms:
        claims.append(claim(
            "6.4.2 Fig. 6.8", "WoLF's and Slow's attackers are indistinguishable v. their "
            "challengers", "no significant difference", "WoLF", of("attacker", "wolf"), "~",
            "Slow", of("attacker", "slow")))
    return claims


def challenger_thesis(cfg: KeepoutExperimentConfig, rows: list[dict]) -> list[Beside]:
    """Figure 6.8 (no values stated) and the 92% / 85% use of the winning rate."""
    out = [unstated("6.8", "challengers.png; results.csv")]
    if "wolf" in cfg.algorithms:
        out += [beside(WINNING_RATE[side], _winning(rows, "wolf", side)) for side in SIDES]
    return out


def winning_claims(results: dict[str, dict], cfg: KeepoutExperimentConfig) -> list[Claim]:
    """The thesis's 92% (attacker) v. 85% (defender) of updates at the winning rate."""
    if "wolf" not in cfg.algorithms:
        return []
    fractions = {side: [results[selfplay_key("wolf", r)]["winning_fraction"][side]
                        for r in range(cfg.runs)] for side in SIDES}
    return [claim("6.4.2", "WoLF's attacker uses the winning rate δ_w more often than its "
                  "defender", "92% v. 85% of updates", "attacker",
                  sample(fractions["attacker"]), ">", "defender",
                  sample(fractions["defender"]))]


def improvement_rows(cfg: KeepoutExperimentConfig, results: dict[str, dict]) -> list[dict]:
    rows = []
    for task in improvement_tasks(cfg):
        if task.params["kind"] != "pairing":
            continue
        p, res = task.params, results[task.key]
        peaks = res.get("most_probable") or {}  # (LL v. LL; absent from older sweeps)
        rows.append({"algorithm": p["algorithm"], "run": p["run"], "pairing": p["pairing"],
                     "value": res["value"], "sd": res["sd"], "n": res["n"],
                     "success": res["success"],
                     **{f"most_probable_{side}": peaks.get(side) for side in SIDES}})
    return rows


def _pairing(rows: list[dict], alg: str, pairing: str):
    return group(_evaluation([r for r in rows
                              if r["algorithm"] == alg and r["pairing"] == pairing]))


def improvement_figures(cfg: KeepoutExperimentConfig, rows: list[dict], folder: Path
                        ) -> list[Path]:
    values = {pairing: [(s.mean, s.half_width) for s in
                        (_pairing(rows, alg, pairing) for alg in cfg.algorithms)]
              for pairing in PAIRINGS}
    panel = Bars("learned (LL) v. random (R)", [LABEL[a] for a in cfg.algorithms],
                 values, "attacker's expected discounted reward", VALUE_RANGE)
    return [bar_figure(folder / "improvement.png", [panel],
                       "Keepout: learned policies versus the random policy (cf. Figure 6.9)")]


def improvement_claims(cfg: KeepoutExperimentConfig, rows: list[dict]) -> list[Claim]:
    claims = []
    for alg in cfg.algorithms:
        name = LABEL[alg]
        ll_r, ll_ll, r_ll = (_pairing(rows, alg, p) for p in PAIRINGS)
        claims += [
            claim("6.4.2 Fig. 6.9", f"{name}: the defender prefers its learnt policy "
                  "(LL v. R > LL v. LL)", "holds", "LL v. R", ll_r, ">", "LL v. LL", ll_ll),
            claim("6.4.2 Fig. 6.9", f"{name}: the attacker prefers its learnt policy "
                  "(LL v. LL > R v. LL)", "does not hold; difference not significant",
                  "LL v. LL", ll_ll, ">", "R v. LL", r_ll),
            claim("6.4.2 Fig. 6.9", f"{name}: Swiss-team comparison, the learnt pair beats "
                  "the random pair (LL v. R > R v. LL)", "holds, significant (dramatic)",
                  "LL v. R", ll_r, ">", "R v. LL", r_ll),
        ]
    return claims


def improvement_thesis(cfg: KeepoutExperimentConfig, rows: list[dict]) -> list[Beside]:
    """Figure 6.9 (no values stated), and WoLF's learned policies' most probable action,
    averaged over the decisions of LL v. LL (one value per run)."""
    out = [unstated("6.9", "improvement.png; results.csv")]
    for side in SIDES:
        values = [float(r[f"most_probable_{side}"]) for r in rows
                  if r["algorithm"] == "wolf" and r["pairing"] == "LL v. LL"
                  and r.get(f"most_probable_{side}") is not None]
        out.append(beside(MOST_PROBABLE_ACTION[side], sample(values)) if values else
                   not_measured(MOST_PROBABLE_ACTION[side], "no WoLF LL v. LL evaluation "
                                "recorded its action probabilities"))
    return out


def curve_rows(cfg: KeepoutExperimentConfig, results: dict[str, dict]) -> list[dict]:
    rows = []
    for alg in cfg.algorithms:
        for r in range(cfg.runs):
            res = results[selfplay_key(alg, r)]
            returns, scored = np.array(res["returns"]), np.array(res["scored"], dtype=float)
            for b, start in enumerate(range(0, len(returns) - cfg.block + 1, cfg.block)):
                rows.append({"algorithm": alg, "run": r, "block": b, "first_trial": start,
                             "value": float(returns[start:start + cfg.block].mean()),
                             "success": float(scored[start:start + cfg.block].mean())})
    return rows


def curve_figures(cfg: KeepoutExperimentConfig, rows: list[dict], folder: Path
                  ) -> list[Path]:
    lines = {}
    for alg in cfg.algorithms:
        by_block: dict[int, list[float]] = defaultdict(list)
        for row in rows:
            if row["algorithm"] == alg:
                by_block[int(row["first_trial"])].append(float(row["value"]))
        x = sorted(by_block)
        summaries = [sample(by_block[k]) for k in x]
        lines[LABEL[alg]] = ([k + cfg.block for k in x], [s.mean for s in summaries],
                                   [s.half_width for s in summaries])
    panel = Curves(f"self-play, {cfg.block}-trial blocks, {cfg.runs} runs", lines,
                   "training trials", "attacker's discounted reward", bounds=VALUE_RANGE)
    return [curve_figure(folder / "learning_curve.png", [panel],
                         "Keepout: expected value while learning (cf. Figure 6.10)")]


#: The attacker's expected discounted reward lies in [0, 1]: intervals are clipped to it.
VALUE_RANGE = (0.0, 1.0)
#: Equivalence margin of the learning-curve claim: a change in the attacker's expected
#: discounted reward under 0.05 (a twentieth of its range) counts as no change.
CURVE_MARGIN = 0.05


def curve_claims(cfg: KeepoutExperimentConfig, rows: list[dict]) -> list[Claim]:
    """The thesis draws no conclusion from Figure 6.10; stated here: the last block's value
    against the first's, per algorithm, so a reader sees whether the value moved."""
    claims = []
    for alg in cfg.algorithms:
        mine = [r for r in rows if r["algorithm"] == alg]
        if not mine:
            continue
        first, last = min(int(r["block"]) for r in mine), max(int(r["block"]) for r in mine)
        runs = sorted({int(r["run"]) for r in mine})
        values = {b: [next(float(r["value"]) for r in mine
                           if int(r["block"]) == b and int(r["run"]) == run) for run in runs]
                  for b in (first, last)}
        # the two blocks come from the same runs: a paired test on each run's change
        claims.append(paired_claim(
            "6.4.2 Fig. 6.10", f"{LABEL[alg]}: the value in the last block equals the first "
            f"(equivalence margin ±{CURVE_MARGIN})",
            "no conclusion drawn (shown for completeness)", "last", values[last], "~",
            "first", values[first], margin=CURVE_MARGIN))
    return claims


# -- experiments ---------------------------------------------------------------------------
NOTES = (
    "All values are the attacker's expected discounted reward (discount 0.8 per second). "
    "Protocol: §6.3 and §6.4.2 of the thesis and the Evaluation section of docs/design.md.",
    "Differences from the thesis: our simulator has a collision model (the collision rule "
    "is switchable: see `keepout.collision_rule` in the configuration); the keepout "
    "circle's radius is our measured default.",
)


def experiments(cfg: KeepoutExperimentConfig) -> dict[str, Experiment]:
    """The three keepout experiments at ``cfg``'s sizes."""
    full = KeepoutExperimentConfig(keepout=cfg.keepout, latency=cfg.latency,
                                   position_noise=cfg.position_noise, realism=cfg.realism,
                                   sensing=cfg.sensing)
    spec = cfg.to_dict()
    return {
        "challengers": Experiment(
            "keepout", "challengers", "Keepout: results against challengers (Figure 6.8)",
            spec, challenger_tasks(cfg), lambda results: challenger_rows(cfg, results),
            lambda rows, folder: challenger_figures(cfg, rows, folder),
            lambda rows, results: challenger_claims(cfg, rows) + winning_claims(results, cfg),
            challenger_tasks(full), NOTES,
            thesis=lambda rows, _: challenger_thesis(cfg, rows)),
        "improvement": Experiment(
            "keepout", "improvement",
            "Keepout: improvement over the initial policy (Figure 6.9)", spec,
            improvement_tasks(cfg), lambda results: improvement_rows(cfg, results),
            lambda rows, folder: improvement_figures(cfg, rows, folder),
            lambda rows, _: improvement_claims(cfg, rows), improvement_tasks(full), NOTES,
            thesis=lambda rows, _: improvement_thesis(cfg, rows)),
        "learning-curve": Experiment(
            "keepout", "learning-curve",
            "Keepout: expected value while learning (Figure 6.10)", spec,
            selfplay_tasks(cfg), lambda results: curve_rows(cfg, results),
            lambda rows, folder: curve_figures(cfg, rows, folder),
            lambda rows, _: curve_claims(cfg, rows), selfplay_tasks(full), NOTES,
            thesis=lambda rows, _: [unstated("6.10", "learning_curve.png; results.csv")]),
    }
