"""Goofspiel's evaluations (§6.4.1; Figures 6.3-6.6) as tasks for the runner.

Task kinds:

* ``selfplay``: two GraWoLF learners of one variant play ``train_games``; every
  ``snapshot_every`` games both are saved to ``snap-NNNNNN/`` (an atomic directory), which
  are at once the frozen policies the other tasks read and the checkpoints a retried task
  resumes from. Snapshot 0 is the initial, random policy.
* ``challenge``: a challenger (GraWoLF at the fixed rate δ_l, as keepout's, on its own
  coder with ``challenger_tilings`` tilings) trained for ``challenger_games`` against player
  one's frozen snapshot, then ``eval_games`` between them; for n <= 6 also the exact best
  response (the game tree enumerated against the frozen policy).
* ``versus``: a snapshot's player one against the random policy (LL v. R) and against its
  own opponent (LL v. LL), ``eval_games`` each.
* ``curve``: self-play in which, every ``curve_every`` games, both policies are frozen and
  played for ``curve_eval_games`` (Figure 6.6); checkpointed like ``selfplay``.

Values are player one's expected winnings as a fraction of the points in the game,
n(n+1)/2 (the thesis's y-axis). Game ``g`` of a stream is seeded by ``[seed, g]``, so a
resumed run plays exactly the games an uninterrupted one would. All agents explore with
ε = 0.05 in training and evaluation (§6.4.1).
"""

from __future__ import annotations

import dataclasses
import json
import os
import shutil
import tempfile
from collections import defaultdict
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from keepout.experiments.experiment import Experiment
from keepout.experiments.plots import LABEL, Bars, Curves, bar_figure, curve_figure
from keepout.experiments.runner import Report, Task, input_folder, path_in_result, stored_path
from keepout.experiments.stats import Claim, Sample, claim, constant, group, sample
from keepout.experiments.thesis import unstated
from keepout.settings import check_fields, from_spec, require, require_all

ALGORITHMS = ("wolf", "fast", "slow")


@dataclass(frozen=True)
class GoofspielExperimentConfig:
    """Attributes (defaults: the thesis's full sizes, §6.4.1):
    sizes: cards per suit, n (4, 8, 13).
    algorithms: learners compared (wolf, fast, slow).
    runs: independent runs per size and algorithm (30).
    seed: base seed of the whole sweep.
    train_games: self-play games (40,000).
    snapshot_every: games between frozen snapshots that are challenged (5,000).
    challenger_games: games a challenger trains (40,000, where its value has converged;
        the thesis's 10,000 had not).
    challenger_tilings: tilings of the challenger's own coder (16, with its own hand and
        bid in the first tiling; 0: the learners' coder, as the thesis).
    eval_games: games of every evaluation (1,000).
    curve_size: n of the value-while-learning experiment (13).
    curve_runs: runs per algorithm of that experiment (1, as in the thesis).
    curve_every: games between its evaluations (50).
    curve_eval_games: games of each of its evaluations (1,000).
    table_size: hashed tile table length (one million).
    """

    sizes: tuple[int, ...] = (4, 8, 13)
    algorithms: tuple[str, ...] = ALGORITHMS
    runs: int = 30
    seed: int = 0
    train_games: int = 40_000
    snapshot_every: int = 5_000
    challenger_games: int = 40_000
    challenger_tilings: int = 16
    eval_games: int = 1_000
    curve_size: int = 13
    curve_runs: int = 1
    curve_every: int = 50
    curve_eval_games: int = 1_000
    table_size: int = 1_000_000

    def __post_init__(self) -> None:
        check_fields(self)
        require(self, "algorithms", bool(self.algorithms)
                and set(self.algorithms) <= set(ALGORITHMS), "a list of wolf, fast, slow")
        require(self, "sizes", bool(self.sizes) and min(self.sizes) >= 2,
                "a list of cards per suit, each at least 2")
        require(self, "curve_size", self.curve_size >= 2, "at least 2 cards per suit")
        require(self, "seed", self.seed >= 0, "a non-negative integer")
        require_all(self, ("runs", "train_games", "snapshot_every", "challenger_games",
                           "eval_games", "curve_runs", "curve_every", "curve_eval_games",
                           "table_size"), lambda n: n >= 1, "at least 1")
        require(self, "challenger_tilings", self.challenger_tilings >= 0,
                "at least 0 (0: the learners' coder)")

    def to_dict(self) -> dict:
        spec = dataclasses.asdict(self)
        spec["sizes"], spec["algorithms"] = list(self.sizes), list(self.algorithms)
        return spec

    @classmethod
    def from_dict(cls, spec: dict) -> GoofspielExperimentConfig:
        return from_spec(cls, spec, "goofspiel experiment")

    def snapshots(self) -> list[int]:
        return [*range(0, self.train_games, self.snapshot_every), self.train_games]


def total_points(n: int) -> float:
    return n * (n + 1) / 2


# -- learning and playing (pure, no files) -------------------------------------------------
def _learner(variant: str, table_size: int, challenger: bool = False):
    from keepout.learning import GraWoLF, Variant, challenger_config, goofspiel_config

    config = goofspiel_config(table_size, Variant(variant))
    return GraWoLF(challenger_config(config) if challenger else config)


def play(n: int, one, two, coder, games: int, seed: int, start: int = 0,
         on_game: Callable[[int], None] | None = None, coder_two=None) -> np.ndarray:
    """Games ``start .. start + games - 1`` of stream ``seed`` between two agents (two
    seeing the game through ``coder_two`` if given); player one's score differences as
    fractions of the game's points."""
    from keepout.learning.games.goofspiel import play_agents

    out = np.empty(games)
    for i in range(games):
        out[i] = play_agents(n, one, two, coder, np.random.default_rng([seed, start + i]),
                             coder_two)
        if on_game is not None:
            on_game(start + i + 1)
    return out / total_points(n)


def _estimate(values: np.ndarray) -> dict:
    return {"value": float(values.mean()),
            "sd": float(values.std(ddof=1)) if values.size > 1 else 0.0, "n": int(values.size)}


# -- snapshots: atomic folders that are both frozen policies and checkpoints -------------
def _snap_dir(folder: Path, games: int) -> Path:
    return folder / f"snap-{games:06d}"


def _save_snapshot(folder: Path, games: int, one, two, extra: dict) -> None:
    tmp = Path(tempfile.mkdtemp(dir=folder, prefix=".snap."))
    one.save(tmp / "one.npz")
    two.save(tmp / "two.npz")
    (tmp / "extra.json").write_text(json.dumps(extra))
    os.replace(tmp, _snap_dir(folder, games))


def _latest_snapshot(folder: Path) -> int | None:
    done = [int(p.name.split("-")[1]) for p in folder.glob("snap-*") if p.is_dir()]
    return max(done, default=None)


def _resume(folder: Path, variant: str, table_size: int):
    """(games done, learner one, learner two, extra) from the latest snapshot, or fresh."""
    from keepout.learning import GraWoLF

    folder.mkdir(parents=True, exist_ok=True)
    latest = _latest_snapshot(folder)
    if latest is None:
        return 0, _learner(variant, table_size), _learner(variant, table_size), {}
    snap = _snap_dir(folder, latest)
    return (latest, GraWoLF.load(snap / "one.npz", table_size),
            GraWoLF.load(snap / "two.npz", table_size),
            json.loads((snap / "extra.json").read_text()))


def _snapshot(folder: Path, params: dict, inputs: dict) -> dict[str, Path]:
    """The files of the self-play snapshot a task's ``params`` name, by player."""
    key = params["selfplay"]
    stored = inputs[key]["snapshots"][str(params["games"])]
    return {player: stored_path(input_folder(folder, key), path)
            for player, path in stored.items()}


# -- task functions (run in Ray workers) ---------------------------------------------------
def selfplay_task(params: dict, folder: Path, report: Report, inputs: dict) -> dict:
    """Self-play, snapshotting (and so checkpointing) every ``snapshot_every`` games."""
    from keepout.learning.games.goofspiel import goofspiel_coder

    n, every, games = params["n"], params["snapshot_every"], params["train_games"]
    coder = goofspiel_coder(n, params["table_size"])
    done, one, two, _ = _resume(folder, params["algorithm"], params["table_size"])
    if _latest_snapshot(folder) is None:
        _save_snapshot(folder, 0, one, two, {})
    while done < games:
        step = min(every, games - done)
        play(n, one, two, coder, step, params["seed"], done, report)
        done += step
        _save_snapshot(folder, done, one, two, {})
    return {"snapshots": {str(k): {p: path_in_result(folder, _snap_dir(folder, k) / f"{p}.npz")
                                   for p in ("one", "two")}
                          for k in params["snapshots"]}}


def challenge_task(params: dict, folder: Path, report: Report, inputs: dict) -> dict:
    """A challenger for player one's snapshot, then the pair's evaluation; for n <= 6 also
    the exact best response's value."""
    from keepout.learning import GraWoLF
    from keepout.learning.games.goofspiel import challenger_coder, goofspiel_coder
    from keepout.learning.games.goofspiel_exact import agent_bidder, best_response
    from keepout.learning.validation import EXACT_CARDS

    n, table_size = params["n"], params["table_size"]
    coder = goofspiel_coder(n, table_size)
    snap = _snapshot(folder, params, inputs)
    frozen = GraWoLF.load(snap["one"], table_size).frozen()
    tilings = params.get("challenger_tilings", 0)
    ch_coder = challenger_coder(n, table_size, tilings=tilings) if tilings else coder
    challenger = _learner(params["algorithm"], table_size, challenger=True)
    play(n, frozen, challenger, coder, params["challenger_games"], params["train_seed"],
         on_game=report, coder_two=ch_coder)
    values = play(n, frozen, challenger.frozen(), coder, params["eval_games"],
                  params["eval_seed"], coder_two=ch_coder)
    report(params["challenger_games"] + params["eval_games"])
    exact = (best_response(n, agent_bidder(frozen, coder)).value if n <= EXACT_CARDS
             else None)
    return {**_estimate(values), "exact": exact}


def versus_task(params: dict, folder: Path, report: Report, inputs: dict) -> dict:
    """LL v. R and LL v. LL for one snapshot of a self-play run."""
    from keepout.learning import GraWoLF, UniformPolicy
    from keepout.learning.games.goofspiel import goofspiel_coder

    n, table_size, games = params["n"], params["table_size"], params["eval_games"]
    coder = goofspiel_coder(n, table_size)
    snap = _snapshot(folder, params, inputs)
    one = GraWoLF.load(snap["one"], table_size).frozen()
    two = GraWoLF.load(snap["two"], table_size).frozen()
    vs_random = play(n, one, UniformPolicy(), coder, games, params["seed"], on_game=report)
    vs_self = play(n, one, two, coder, games, params["seed"], games, on_game=report)
    return {"LL v. R": _estimate(vs_random), "LL v. LL": _estimate(vs_self)}


def curve_task(params: dict, folder: Path, report: Report, inputs: dict) -> dict:
    """Self-play with both policies frozen and evaluated every ``curve_every`` games."""
    from keepout.learning.games.goofspiel import goofspiel_coder

    n, every, games = params["n"], params["curve_every"], params["train_games"]
    coder = goofspiel_coder(n, params["table_size"])
    done, one, two, extra = _resume(folder, params["algorithm"], params["table_size"])
    curve = extra.get("curve", [])
    per_step = every + params["curve_eval_games"]
    while done < games:
        step = min(every, games - done)
        play(n, one, two, coder, step, params["seed"], done)
        done += step
        values = play(n, one.frozen(), two.frozen(), coder, params["curve_eval_games"],
                      params["eval_seed"], done * params["curve_eval_games"])
        curve.append({"games": done, **_estimate(values)})
        report(len(curve) * per_step)
        if done % params["checkpoint_every"] == 0 or done == games:
            previous = _latest_snapshot(folder)
            _save_snapshot(folder, done, one, two, {"curve": curve})
            if previous is not None:
                shutil.rmtree(_snap_dir(folder, previous))
    return {"curve": curve}


# -- task lists ----------------------------------------------------------------------------
def derive_seed(*parts: int) -> int:
    """An independent 31-bit seed for the stream named by ``parts``."""
    return int(np.random.SeedSequence(list(parts)).generate_state(1)[0] >> 1)


PURPOSE = {"selfplay": 11, "challenger": 12, "challenger-eval": 13, "versus": 14,
           "curve": 15, "curve-eval": 16}


def selfplay_key(n: int, algorithm: str, run: int) -> str:
    return f"goofspiel-n{n:02d}-selfplay-{algorithm}-r{run:02d}"


def _common(cfg: GoofspielExperimentConfig, n: int, alg: str, r: int) -> dict:
    return {"n": n, "algorithm": alg, "run": r, "table_size": cfg.table_size}


def selfplay_tasks(cfg: GoofspielExperimentConfig) -> list[Task]:
    """Run ``r`` of every algorithm shares its self-play seed (common random numbers)."""
    return [Task(selfplay_key(n, alg, r), selfplay_task,
                 {"kind": f"selfplay-n{n}", **_common(cfg, n, alg, r),
                  "train_games": cfg.train_games, "snapshot_every": cfg.snapshot_every,
                  "snapshots": cfg.snapshots(),
                  "seed": derive_seed(PURPOSE["selfplay"], cfg.seed, n, r)},
                 cfg.train_games)
            for n in cfg.sizes for alg in cfg.algorithms for r in range(cfg.runs)]


def _snapshot_tasks(cfg: GoofspielExperimentConfig, kind: str, fn, cost: int,
                    seeds: Callable[[tuple[int, ...]], dict]) -> list[Task]:
    tasks = []
    for n in cfg.sizes:
        for a, alg in enumerate(cfg.algorithms):
            for r in range(cfg.runs):
                for games in cfg.snapshots():
                    tasks.append(Task(
                        f"goofspiel-n{n:02d}-{kind}-{alg}-r{r:02d}-g{games:06d}", fn,
                        {"kind": f"{kind}-n{n}", **_common(cfg, n, alg, r), "games": games,
                         "selfplay": selfplay_key(n, alg, r),
                         **seeds((cfg.seed, n, a, r, games))},
                        cost, (selfplay_key(n, alg, r),)))
    return tasks


def challenge_tasks(cfg: GoofspielExperimentConfig) -> list[Task]:
    return selfplay_tasks(cfg) + _snapshot_tasks(
        cfg, "challenge", challenge_task, cfg.challenger_games + cfg.eval_games,
        lambda parts: {"challenger_games": cfg.challenger_games, "eval_games": cfg.eval_games,
                       "challenger_tilings": cfg.challenger_tilings,
                       "train_seed": derive_seed(PURPOSE["challenger"], *parts),
                       "eval_seed": derive_seed(PURPOSE["challenger-eval"], *parts)})


def versus_tasks(cfg: GoofspielExperimentConfig) -> list[Task]:
    return selfplay_tasks(cfg) + _snapshot_tasks(
        cfg, "versus", versus_task, 2 * cfg.eval_games,
        lambda parts: {"eval_games": cfg.eval_games,
                       "seed": derive_seed(PURPOSE["versus"], *parts)})


def curve_tasks(cfg: GoofspielExperimentConfig) -> list[Task]:
    n = cfg.curve_size
    evaluations = -(-cfg.train_games // cfg.curve_every)
    return [Task(f"goofspiel-n{n:02d}-curve-{alg}-r{r:02d}", curve_task,
                 {"kind": f"curve-n{n}", **_common(cfg, n, alg, r),
                  "train_games": cfg.train_games, "curve_every": cfg.curve_every,
                  "curve_eval_games": cfg.curve_eval_games,
                  "checkpoint_every": cfg.snapshot_every,
                  "seed": derive_seed(PURPOSE["curve"], cfg.seed, n, r),
                  "eval_seed": derive_seed(PURPOSE["curve-eval"], cfg.seed, n, r)},
                 cfg.train_games + evaluations * cfg.curve_eval_games)
            for alg in cfg.algorithms for r in range(cfg.curve_runs)]


# -- rows, figures, claims -----------------------------------------------------------------
def snapshot_rows(tasks: list[Task], results: dict[str, dict], kind: str) -> list[dict]:
    rows = []
    for task in tasks:
        p = task.params
        if not p["kind"].startswith(kind):
            continue
        base = {"n": p["n"], "algorithm": p["algorithm"], "run": p["run"], "games": p["games"]}
        res = results[task.key]
        if kind == "challenge":
            rows.append({**base, "pairing": "LL v. challenger", **_pick(res)})
            if res.get("exact") is not None:
                rows.append({**base, "pairing": "LL v. exact", "value": res["exact"],
                             "sd": 0.0, "n_games": 1})
        else:
            rows += [{**base, "pairing": pairing, **_pick(res[pairing])}
                     for pairing in ("LL v. R", "LL v. LL")]
    return rows


def _pick(result: dict) -> dict:
    return {"value": result["value"], "sd": result["sd"], "n_games": result["n"]}


def _group(rows: list[dict], **match) -> Sample:
    chosen = [r for r in rows if all(str(r[k]) == str(v) for k, v in match.items())]
    return group([(float(r["value"]), float(r["sd"]), int(r["n_games"])) for r in chosen])


def _over_training(cfg: GoofspielExperimentConfig, rows: list[dict], n: int, pairing: str
                   ) -> dict:
    lines = {}
    for alg in cfg.algorithms:
        summaries = [_group(rows, n=n, algorithm=alg, games=g, pairing=pairing)
                     for g in cfg.snapshots()]
        lines[LABEL[alg]] = (cfg.snapshots(), [s.mean for s in summaries],
                                   [s.half_width for s in summaries])
    return lines


def challenge_figures(cfg: GoofspielExperimentConfig, rows: list[dict], folder: Path
                      ) -> list[Path]:
    panels = []
    for n in cfg.sizes:
        for pairing in _pairings(rows, n):
            random = _group(rows, n=n, games=0, pairing=pairing)
            panels.append(Curves(f"n = {n}, {pairing}", _over_training(cfg, rows, n, pairing),
                                 "training games", "worst-case value (fraction of points)",
                                 ("random", random.mean), POINTS_RANGE))
    return [curve_figure(folder / "challengers.png", panels,
                         "Goofspiel: results against challengers (cf. Figure 6.3)")]


def _pairings(rows: list[dict], n: int) -> list[str]:
    """The challenger kinds measured at ``n``: the learned one, and the exact one if any."""
    return [p for p in ("LL v. challenger", "LL v. exact")
            if any(r["pairing"] == p and int(r["n"]) == n for r in rows)]


def challenge_claims(cfg: GoofspielExperimentConfig, rows: list[dict]) -> list[Claim]:
    """Fig 6.3's claims under each challenger kind (R under the same kind, like with like),
    and, where both kinds ran, which found each policy's worst case."""
    claims = []
    final = cfg.train_games
    for n in cfg.sizes:
        pairings = _pairings(rows, n)
        for pairing in pairings:
            kind = "challengers" if pairing == "LL v. challenger" else "the exact best response"
            random = _group(rows, n=n, games=0, pairing=pairing)
            for alg in cfg.algorithms:
                claims.append(claim(
                    "6.4.1 Fig. 6.3", f"n={n}: {LABEL[alg]} improves on the random policy "
                    f"against {kind}", "holds", LABEL[alg],
                    _group(rows, n=n, algorithm=alg, games=final, pairing=pairing), ">",
                    "random", random))
            if "wolf" in cfg.algorithms:
                wolf = _group(rows, n=n, algorithm="wolf", games=final, pairing=pairing)
                for other in cfg.algorithms:
                    if other != "wolf":
                        claims.append(claim(
                            "6.4.1 Fig. 6.3", f"n={n}: WoLF beats {LABEL[other]} against "
                            f"{kind}", "holds, significant", "WoLF", wolf, ">", LABEL[other],
                            _group(rows, n=n, algorithm=other, games=final,
                                   pairing=pairing)))
        if len(pairings) == 2:
            for alg in cfg.algorithms:
                claims.append(claim(
                    "issue 17", f"n={n}: {LABEL[alg]}'s worst case is found by the exact best "
                    "response, below the learned challenger", "(not in the thesis)", "exact",
                    _group(rows, n=n, algorithm=alg, games=final, pairing="LL v. exact"), "<",
                    "challenger", _group(rows, n=n, algorithm=alg, games=final,
                                         pairing="LL v. challenger")))
    return claims


def versus_figures(cfg: GoofspielExperimentConfig, rows: list[dict], folder: Path
                   ) -> list[Path]:
    final = cfg.train_games
    values = {}
    for alg in cfg.algorithms:
        summaries = [_group(rows, n=n, algorithm=alg, games=final, pairing="LL v. R")
                     for n in cfg.sizes]
        values[LABEL[alg]] = [(s.mean, s.half_width) for s in summaries]
    bars = Bars(f"after {final:,} games", [f"n = {n}" for n in cfg.sizes], values,
                "LL v. R (fraction of points)", POINTS_RANGE)
    curves = [Curves(f"n = {n}", _over_training(cfg, rows, n, "LL v. R"), "training games",
                     "LL v. R (fraction of points)", bounds=POINTS_RANGE) for n in cfg.sizes]
    return [bar_figure(folder / "improvement.png", [bars],
                       "Goofspiel: learned policies versus the random policy (cf. Figure 6.4)"),
            curve_figure(folder / "improvement_over_training.png", curves,
                         "Goofspiel: LL v. R throughout learning (cf. Figure 6.5)")]


def versus_claims(cfg: GoofspielExperimentConfig, rows: list[dict]) -> list[Claim]:
    claims = []
    first = cfg.snapshot_every if cfg.snapshot_every < cfg.train_games else cfg.train_games
    zero = constant(0.0)
    for n in cfg.sizes:
        for alg in cfg.algorithms:
            name = LABEL[alg]
            claims += [
                claim("6.4.1 Fig. 6.4", f"n={n}: {name}'s policy beats the random policy "
                      "(LL v. R > 0)", "holds, significant", "LL v. R",
                      _group(rows, n=n, algorithm=alg, games=cfg.train_games,
                             pairing="LL v. R"), ">", "0", zero),
                claim("6.4.1 Fig. 6.5", f"n={n}: {name} improves early (LL v. R > 0 after "
                      f"{first:,} games)", "holds", "LL v. R",
                      _group(rows, n=n, algorithm=alg, games=first, pairing="LL v. R"), ">",
                      "0", zero),
                claim("6.4.1", f"n={n}: {name} in self-play is worth zero (LL v. LL = 0, a "
                      "symmetric zero-sum game)", "necessarily zero", "LL v. LL",
                      _group(rows, n=n, algorithm=alg, games=cfg.train_games,
                             pairing="LL v. LL"), "~", "0", zero),
            ]
    return claims


def curve_rows(cfg: GoofspielExperimentConfig, results: dict[str, dict]) -> list[dict]:
    return [{"n": task.params["n"], "algorithm": task.params["algorithm"],
             "run": task.params["run"], "games": point["games"], "value": point["value"],
             "sd": point["sd"], "n_games": point["n"]}
            for task in curve_tasks(cfg) for point in results[task.key]["curve"]]


def curve_figures(cfg: GoofspielExperimentConfig, rows: list[dict], folder: Path
                  ) -> list[Path]:
    lines = {}
    for alg in cfg.algorithms:
        by_games: dict[int, list[tuple[float, float, int]]] = defaultdict(list)
        for row in rows:
            if row["algorithm"] == alg:
                by_games[int(row["games"])].append((float(row["value"]), float(row["sd"]),
                                                    int(row["n_games"])))
        x = sorted(by_games)
        summaries = [group(by_games[g]) for g in x]
        lines[LABEL[alg]] = (x, [s.mean for s in summaries],
                                   [s.half_width for s in summaries])
    return [curve_figure(folder / "learning_curve.png", [Curves(
        f"n = {cfg.curve_size}, both policies frozen every {cfg.curve_every} games", lines,
        "training games", "expected value (fraction of points)", ("zero", 0.0),
        POINTS_RANGE)],
        "Goofspiel: expected value while learning (cf. Figure 6.6)")]


#: A player's winnings as a fraction of the points lie in [-1, 1]: intervals are clipped.
POINTS_RANGE = (-1.0, 1.0)


def curve_claims(cfg: GoofspielExperimentConfig, rows: list[dict]) -> list[Claim]:
    """Lower-amplitude oscillations: WoLF's |value| below Fast's and Slow's. Successive
    points of one run are correlated, so each run gives one value (its curve's mean absolute
    value) and the test is over runs, not over points."""
    if "wolf" not in cfg.algorithms:
        return []

    def amplitude(alg: str):
        by_run: dict[int, list[float]] = defaultdict(list)
        for r in rows:
            if r["algorithm"] == alg:
                by_run[int(r["run"])].append(abs(float(r["value"])))
        return sample([float(np.mean(values)) for values in by_run.values()], "runs")

    return [claim("6.4.1 Fig. 6.6", f"WoLF's value oscillates with lower amplitude than "
                  f"{LABEL[other]}'s (mean absolute value over the curve)", "holds",
                  "WoLF", amplitude("wolf"), "<", LABEL[other], amplitude(other))
            for other in cfg.algorithms if other != "wolf"]


NOTES = (
    "Values are player one's expected winnings as a fraction of the points in the game, "
    "n(n+1)/2. Protocol: §6.3 and §6.4.1 of the thesis. Snapshot 0 is the initial policy, "
    "i.e. the random policy: its challenger value is the baseline of Figure 6.3.",
    "Difference from the thesis: the challenger learns with GraWoLF at the fixed rate δ_l "
    "(as keepout's challengers do); the thesis says only 'identical learning rate "
    "parameters'. It trains 40,000 games (not 10,000) on its own coder with 16 tilings (the "
    "learners have 4 or 8) and its own hand tiled with its bid (Table 6.2's groups leave "
    "its own hand out of its bid features); for "
    "n <= 6 the exact best response is measured too (pairing 'LL v. exact'), and each "
    "claim compares R under the same kind of challenger.",
)


def experiments(cfg: GoofspielExperimentConfig) -> dict[str, Experiment]:
    """The three goofspiel experiments at ``cfg``'s sizes."""
    full = GoofspielExperimentConfig(table_size=cfg.table_size)
    spec = cfg.to_dict()
    challenges, versus = challenge_tasks(cfg), versus_tasks(cfg)
    return {
        "challengers": Experiment(
            "goofspiel", "challengers", "Goofspiel: results against challengers (Figure 6.3)",
            spec, challenges, lambda results: snapshot_rows(challenges, results, "challenge"),
            lambda rows, folder: challenge_figures(cfg, rows, folder),
            lambda rows, _: challenge_claims(cfg, rows), challenge_tasks(full), NOTES, "game",
            lambda *_: [unstated("6.3", "challengers.png; results.csv")]),
        "improvement": Experiment(
            "goofspiel", "improvement",
            "Goofspiel: improvement over the initial policy (Figures 6.4, 6.5)", spec, versus,
            lambda results: snapshot_rows(versus, results, "versus"),
            lambda rows, folder: versus_figures(cfg, rows, folder),
            lambda rows, _: versus_claims(cfg, rows), versus_tasks(full), NOTES, "game",
            lambda *_: [unstated("6.4", "improvement.png; results.csv"),
                        unstated("6.5", "improvement_over_training.png; results.csv")]),
        "learning-curve": Experiment(
            "goofspiel", "learning-curve",
            "Goofspiel: expected value while learning (Figure 6.6)", spec, curve_tasks(cfg),
            lambda results: curve_rows(cfg, results),
            lambda rows, folder: curve_figures(cfg, rows, folder),
            lambda rows, _: curve_claims(cfg, rows), curve_tasks(full), NOTES, "game",
            lambda *_: [unstated("6.6", "learning_curve.png; results.csv")]),
    }
