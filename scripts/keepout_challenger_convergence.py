"""Whether keepout's two challengers have converged at the sizes Figure 6.8's sweep used:
one self-play policy (``--variant``, seed ``--seed``), each side challenged by the GraWoLF
challenger at each of ``--grawolf-trials`` and by PPO at each of ``--deep-steps``, every
challenger evaluated over ``--eval-trials`` trials. A challenger has converged when a
longer training no longer moves the value it holds the policy to (an attacker's is the
lowest, a defender's the highest). Each kind trains once, to its largest size, and is
evaluated at every size on the way (a GraWoLF run resumed from its checkpoint, a PPO
checkpoint at a whole number of rollouts: both what a run of that length ends with). Same
seeds as ``scripts/keepout_robustness.py``'s run ``--seed``, so its sizes there reproduce
that run's values; an empty ``--grawolf-trials`` or ``--deep-steps`` skips that kind.

With ``--work-dir DIR`` the self-play run, each GraWoLF challenger and every value measured
are kept there (``values.json``, written atomically after each value), so the same command
started again resumes a killed run to the same values, and a later call with larger sizes
trains the GraWoLF challengers on from where they stopped (PPO, which keeps no checkpoint,
trains again from the start: the same seed gives the same model). A folder of other
settings, or a size below what a kept challenger has trained and not measured, is refused
in one line before anything is written.

    PYTHONPATH=. python scripts/keepout_challenger_convergence.py --side attacker \\
        --grawolf-trials 2000 6000 --deep-steps 32768 98304
    PYTHONPATH=. python scripts/keepout_challenger_convergence.py --side defender \\
        --grawolf-trials 48000 96000 --deep-steps --work-dir wolf0   # then 192000 later
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from keepout_robustness import SIDES, VARIANTS, grawolf_values  # noqa: E402

from keepout.atomic import write_json_atomic  # noqa: E402

KINDS = {"grawolf": "GraWoLF challenger {} trials", "deep": "PPO challenger {} decisions"}


def positive_sizes(values: list[int], name: str) -> list[int]:
    if any(v < 1 for v in values):
        raise _refuse(f"{name} must be at least 1, got {values}")
    return sorted(set(values))


def _refuse(message: str) -> SystemExit:
    return SystemExit(f"keepout_challenger_convergence: {message}")


def _read_values(path: Path) -> dict:
    """``values.json``: side -> kind -> {size: value}, checked (a file of another shape is
    refused rather than half-used)."""
    if not path.is_file():
        return {}
    values = json.loads(path.read_text())
    ok = isinstance(values, dict) and all(
        side in SIDES and isinstance(by, dict) and all(
            kind in KINDS and isinstance(at, dict) and all(
                n.isdigit() and isinstance(v, float) for n, v in at.items())
            for kind, at in by.items())
        for side, by in values.items())
    if not ok:
        raise ValueError(f"{path.name} is not side -> kind -> {{size: value}}")
    return values


class WorkDir:
    """The runs and values of one ``--work-dir``, locked while in use and checked before
    anything in it is written."""

    def __init__(self, folder: Path, settings: dict, sides: tuple[str, ...],
                 grawolf_sizes: list[int]) -> None:
        from keepout.lock import LOCK_NAME, FolderLock
        from keepout.task.training import TrainConfig

        self.folder, self.settings = folder, settings
        self.settings_path, self.values_path = folder / "settings.json", folder / "values.json"
        if folder.exists() and not folder.is_dir():
            raise _refuse(f"{folder} is a file, not a folder")
        try:
            self.lock = FolderLock(folder)  # one command at a time: values.json is whole
        except ValueError as error:
            raise _refuse(str(error)) from None
        try:
            stored = (json.loads(self.settings_path.read_text())
                      if self.settings_path.is_file() else None)
            self.values = _read_values(self.values_path)
            done, frozen = {}, {}
            for side in sides:
                run = folder / f"grawolf-{side}"
                state = run / "checkpoint" / "state.json"
                done[side] = (int(json.loads(state.read_text())["trials_done"])
                              if state.is_file() else 0)
                if (run / "config.json").is_file():
                    config = TrainConfig.from_dict(json.loads((run / "config.json").read_text()))
                    frozen[side] = getattr(config, side)
        except (ValueError, KeyError, TypeError) as error:
            self.lock.release()
            raise _refuse(f"{folder}: unreadable ({type(error).__name__}: {error})") from None
        problem = None
        if stored is None and any(p.name != LOCK_NAME for p in folder.iterdir()):
            problem = (f"{folder} holds other files and no settings.json; give an empty or "
                       f"new --work-dir")
        elif stored is not None and stored != settings:
            problem = (f"{folder} was made with {stored}, not {settings}; give those or a "
                       f"new --work-dir")
        for side in sides:
            policy = str((folder / "selfplay" / f"{side}.npz").resolve())
            lost = [n for n in self.missing(side, "grawolf", grawolf_sizes) if n < done[side]]
            if problem is None and side in frozen and frozen[side] != policy:
                problem = (f"the {side}'s GraWoLF challenger in {folder} was trained against "
                           f"{frozen[side]}, not {policy} (was the folder moved?); give a new "
                           f"--work-dir")
            if problem is None and lost:
                problem = (f"the {side}'s GraWoLF challenger in {folder} has trained "
                           f"{done[side]} trials and was not measured at {lost}; ask for "
                           f"{done[side]} trials or more")
        if problem is not None:
            self.lock.release()
            raise _refuse(problem)

    def missing(self, side: str, kind: str, sizes: list[int]) -> list[int]:
        have = self.values.get(side, {}).get(kind, {})
        return [n for n in sizes if str(n) not in have]

    def value(self, side: str, kind: str, size: int) -> float:
        return self.values[side][kind][str(size)]

    def begin(self) -> None:
        """Claim the folder for these settings (after every check has passed)."""
        write_json_atomic(self.settings_path, self.settings)

    def close(self) -> None:
        self.lock.release()

    def record(self, side: str, kind: str, size: int, value: float) -> None:
        self.values.setdefault(side, {}).setdefault(kind, {})[str(size)] = float(value)
        write_json_atomic(self.values_path, self.values)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--variant", choices=VARIANTS, default="wolf")
    parser.add_argument("--seed", type=int, default=0, help="the sweep's run number")
    parser.add_argument("--side", choices=(*SIDES, "both"), default="both")
    parser.add_argument("--train-trials", type=int, default=2000)
    parser.add_argument("--grawolf-trials", type=int, nargs="*", default=[2000, 6000])
    parser.add_argument("--deep-steps", type=int, nargs="*", default=[32768, 98304])
    parser.add_argument("--eval-trials", type=int, default=200)
    parser.add_argument("--work-dir", type=Path, default=None,
                        help="keep the runs and values here, to resume or extend them "
                             "(default: a temporary folder, removed at the end)")
    args = parser.parse_args(argv)
    grawolf_sizes = positive_sizes(args.grawolf_trials, "--grawolf-trials")
    deep_sizes = positive_sizes(args.deep_steps, "--deep-steps")
    positive_sizes([args.train_trials, args.eval_trials], "--train-trials/--eval-trials")
    sides = SIDES if args.side == "both" else (args.side,)
    settings = {"variant": args.variant, "seed": args.seed, "train_trials": args.train_trials,
                "eval_trials": args.eval_trials}
    with tempfile.TemporaryDirectory() as tmp:
        work = WorkDir(Path(tmp) if args.work_dir is None else args.work_dir.resolve(),
                       settings, sides, grawolf_sizes)
        try:
            measure(work, sides, grawolf_sizes, deep_sizes)
        finally:
            work.close()


def measure(work: WorkDir, sides: tuple[str, ...], grawolf_sizes: list[int],
            deep_sizes: list[int]) -> None:
    """Self-play, then each side's challengers at each size, each value printed in
    ascending size (a value already in the work folder printed as kept)."""
    from keepout.learning import deep
    from keepout.task.training import Run, TrainConfig

    start = time.time()
    work.begin()
    variant, seed = work.settings["variant"], work.settings["seed"]
    train_trials, eval_trials = work.settings["train_trials"], work.settings["eval_trials"]
    selfplay = work.folder / "selfplay"
    kept = (selfplay / "checkpoint" / "state.json").is_file()
    summary = Run(TrainConfig(attacker=variant, defender=variant, trials=train_trials,
                              seed=seed, checkpoint_every=train_trials),
                  selfplay, resume=(selfplay / "config.json").is_file()).train()
    print(f"{variant} self-play {train_trials} trials, seed {seed}, evaluation {eval_trials} "
          f"trials ({'kept' if kept else f'{time.time() - start:.0f} s'})", flush=True)

    def show(side: str, kind: str, size: int, fresh: bool) -> None:
        when = f"{time.time() - start:.0f} s" if fresh else "kept"
        print(f"{side}: {KINDS[kind].format(size)}: {work.value(side, kind, size):+.4f} "
              f"({when})", flush=True)

    for side in sides:
        policy = summary.policies[side].resolve()
        missing = work.missing(side, "grawolf", grawolf_sizes)
        for trials in grawolf_sizes:
            if trials in missing:  # one challenger, resumed at each size
                value = grawolf_values(policy, side, [trials], eval_trials, 1000 + seed,
                                       work.folder / f"grawolf-{side}")[trials]
                work.record(side, "grawolf", trials, value)
            show(side, "grawolf", trials, trials in missing)
        missing = work.missing(side, "deep", deep_sizes)
        if missing:
            verdicts = deep.keepout_challenger_checkpoints(
                str(policy), side, missing, eval_trials, 1000 + seed)
            for steps, verdict in verdicts.items():
                work.record(side, "deep", steps, float(verdict.returns.mean()))
        for steps in deep_sizes:
            show(side, "deep", steps, steps in missing)


if __name__ == "__main__":
    main()
