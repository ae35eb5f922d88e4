"""Kill ``keepout train`` with SIGKILL, resume, and check nothing was lost.

Three kinds of kill, each of a real ``python -m keepout train`` process:

* at random moments (seeded), anywhere from start-up to the last write;
* in the middle of the k-th atomic write (its content in the temporary file, not yet
  moved into place), for every write of the run;
* half-way through writing the n-th line of the trial log.

After each kill the run is resumed (``--resume``; a fresh start where the kill came before
``config.json``), killed again or left to finish, and the finished folder is compared with
an uninterrupted run's: the log, ``config.json`` and the checkpoint state byte for byte,
every learner's header and arrays exactly, no temporary file left. Prints the counts.

    python scripts/fault_campaign.py --kills 20 --seed 1 --out /tmp/campaign
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]

#: Runs the command line with a kill planted: ``write K`` (before the fsync of the K-th
#: atomic write) or ``log N`` (after half of the N-th log line is on disk).
PLANTED = r"""
import os, pathlib, signal, sys
import keepout.atomic as atomic
kind, at = sys.argv[1], int(sys.argv[2])
count = [0]
def die():
    os.kill(os.getpid(), signal.SIGKILL)
if kind == "write":
    class KillingOS:
        def __getattr__(self, name):
            if name != "fsync":
                return getattr(os, name)
            def fsync(fd):
                count[0] += 1
                if count[0] == at:
                    die()
                return os.fsync(fd)
            return fsync
    atomic.os = KillingOS()
else:
    real_open = pathlib.Path.open
    class Log:
        def __init__(self, handle):
            self.handle = handle
        def write(self, text):
            count[0] += 1
            if count[0] == at:
                self.handle.write(text[: len(text) // 2])
                self.handle.flush()
                die()
            return self.handle.write(text)
        def __getattr__(self, name):
            return getattr(self.handle, name)
        def __enter__(self):
            return self
        def __exit__(self, *exc):
            self.handle.close()
    def open_(path, mode="r", *args, **kwargs):
        handle = real_open(path, mode, *args, **kwargs)
        return Log(handle) if path.name == "trials.jsonl" and "a" in mode else handle
    pathlib.Path.open = open_
from keepout.cli import main
sys.exit(main(sys.argv[3:]))
"""


@dataclass
class Tally:
    """Faults tried and survived (the run then ended exactly as the uninterrupted one)."""

    tried: int = 0
    mid_write: int = 0  # killed with a temporary file or a cut log line on disk
    survived: int = 0
    failures: list[str] = field(default_factory=list)

    def line(self) -> str:
        return (f"{self.tried} kills ({self.mid_write} in the middle of a write), "
                f"{self.survived} survived with nothing lost")


def train_args(out: Path, trials: int, every: int, seed: int) -> list[str]:
    return ["train", "--trials", str(trials), "--checkpoint-every", str(every), "--seed",
            str(seed), "--record", "0", "--quiet", "--out", str(out)]


def _env() -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": str(REPO)}


def cli(args: list[str], planted: tuple[str, int] | None = None) -> subprocess.Popen:
    command = ([sys.executable, "-c", PLANTED, planted[0], str(planted[1])] if planted
               else [sys.executable, "-m", "keepout"])
    return subprocess.Popen([*command, *args], cwd=REPO, env=_env(),
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)


def resume_args(args: list[str], out: Path) -> list[str]:
    """``--resume`` once the run wrote its configuration (before that, start afresh)."""
    return [*args, "--resume"] if (out / "config.json").is_file() else args


def damaged_mid_write(out: Path) -> bool:
    """True when the kill left a write half done: a temporary file, or a log line cut."""
    if any(out.rglob(".*.tmp")):
        return True
    log = out / "trials.jsonl"
    return log.is_file() and log.stat().st_size > 0 and not log.read_bytes().endswith(b"\n")


def finish(args: list[str], out: Path) -> None:
    child = cli(resume_args(args, out))
    _, err = child.communicate()
    if child.returncode != 0:
        raise RuntimeError(f"resume failed ({child.returncode}): {err.strip()}")


def _learner(path: Path) -> tuple[str, dict[str, bytes]]:
    with np.load(path, allow_pickle=False) as data:
        return str(data["__header__"]), {k: data[k].tobytes() for k in data.files}


def differences(folder: Path, reference: Path) -> list[str]:
    """How a finished run folder differs from the reference run's (empty: not at all).

    Learners are compared by header and arrays: the zip inside an ``.npz`` stamps the time
    it was written, so their bytes differ between any two runs."""
    found = [f"temporary file {p}" for p in folder.rglob(".*.tmp")]
    for name in ("trials.jsonl", "config.json", "checkpoint/state.json"):
        if not (folder / name).is_file():
            found.append(f"{name} missing")
        elif (folder / name).read_bytes() != (reference / name).read_bytes():
            found.append(f"{name} differs")
    names = sorted(p.name for p in (reference / "checkpoint").iterdir())
    if sorted(p.name for p in (folder / "checkpoint").iterdir()) != names:
        found.append("checkpoint files differ")
    learners = [p.relative_to(reference) for p in reference.rglob("*.npz")]
    for name in learners:
        if not (folder / name).is_file() or _learner(folder / name) != _learner(reference / name):
            found.append(f"{name} differs")
    return found


def _check(tally: Tally, label: str, out: Path, reference: Path) -> None:
    problems = differences(out, reference)
    if problems:
        tally.failures.append(f"{label}: {'; '.join(problems)}")
    else:
        tally.survived += 1


def planted_kills(root: Path, args_for, reference: Path, writes: list[int],
                  log_lines: list[int]) -> Tally:
    """One run per planted kill (mid-write, mid-log-line), each resumed and compared."""
    tally = Tally()
    for kind, at in [("write", k) for k in writes] + [("log", n) for n in log_lines]:
        out = root / f"{kind}-{at}"
        child = cli(args_for(out), (kind, at))
        child.communicate()
        tally.tried += 1
        if child.returncode != -signal.SIGKILL:
            tally.failures.append(f"{kind} {at}: not killed (exit {child.returncode})")
            continue
        tally.mid_write += damaged_mid_write(out)
        finish(args_for(out), out)
        _check(tally, f"{kind} {at}", out, reference)
    return tally


def random_kills(out: Path, args: list[str], reference: Path, kills: int, span: float,
                 rng: np.random.Generator) -> Tally:
    """``kills`` kills of one run at random moments in [0, span) s after each start."""
    tally = Tally()
    for _ in range(kills):
        child = cli(resume_args(args, out))
        try:
            child.wait(timeout=float(rng.uniform(0.0, span)))
        except subprocess.TimeoutExpired:
            child.send_signal(signal.SIGKILL)
            child.wait()
            tally.tried += 1
            tally.mid_write += damaged_mid_write(out)
        else:
            if child.returncode != 0:
                tally.failures.append(f"a restart failed: {child.stderr.read().strip()}")
                return tally
            break  # finished before the kill: the next restarts find nothing to do
    finish(args, out)
    problems = differences(out, reference)
    if problems:
        tally.failures.append("random kills: " + "; ".join(problems))
    else:
        tally.survived = tally.tried
    return tally


def campaign(root: Path, kills: int, seed: int, trials: int = 12, every: int = 3,
             writes: list[int] | None = None, log_lines: list[int] | None = None) -> Tally:
    """The whole campaign under ``root``; returns the combined tally."""
    if root.exists():
        shutil.rmtree(root)
    root.mkdir(parents=True)
    args_for = lambda out: train_args(out, trials, every, seed)  # noqa: E731
    reference = root / "reference"
    start = time.monotonic()
    finish(args_for(reference), reference)
    span = time.monotonic() - start  # an uninterrupted run's wall time, start-up included
    n_writes = 1 + 3 * (-(-trials // every)) + 2  # config, checkpoints, final learners
    planted = planted_kills(root, args_for, reference,
                            list(range(1, n_writes + 1)) if writes is None else writes,
                            [1, trials // 2, trials] if log_lines is None else log_lines)
    rand = random_kills(root / "random", args_for(root / "random"), reference, kills, span,
                        np.random.default_rng(seed))
    return Tally(planted.tried + rand.tried, planted.mid_write + rand.mid_write,
                 planted.survived + rand.survived, planted.failures + rand.failures)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=Path("runs/fault-campaign"))
    parser.add_argument("--kills", type=int, default=20, help="kills at random moments")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--trials", type=int, default=12)
    parser.add_argument("--checkpoint-every", type=int, default=3)
    parser.add_argument("--writes", help="comma-separated atomic writes to kill in the "
                                         "middle of (default: every one of the run)")
    parser.add_argument("--log-lines", help="comma-separated log lines to kill half-way "
                                            "through (default: the first, middle and last)")
    args = parser.parse_args()
    numbers = lambda text: None if text is None else [int(v) for v in text.split(",")]  # noqa: E731
    tally = campaign(args.out, args.kills, args.seed, args.trials, args.checkpoint_every,
                     numbers(args.writes), numbers(args.log_lines))
    print(tally.line())
    for failure in tally.failures:
        print("  lost:", failure)
    print(json.dumps(tally.__dict__))
    return 0 if not tally.failures and tally.survived == tally.tried else 1


if __name__ == "__main__":
    sys.exit(main())
