"""Before the clock starts: compile (or load) the kernels, saying so when it takes long.

numba compiles keepout's kernels on their first call, 20-60 s on a cold cache (the first run,
or after an edit or upgrade: :mod:`keepout.kernel_cache`); a progress bar started before
that sits at 0% with an ETA of an hour. So commands warm up first, print one line when the
cache is cold, and start their bar after.
"""

from __future__ import annotations

import dataclasses
import sys
import time
from collections.abc import Callable

from keepout import kernel_cache

_first: dict[str, float | bool] = {}  # this process's first look at the cache


def announce(quiet: bool = False) -> bool:
    """Print ``compiling kernels, first run only, about N s`` if the cache is cold; returns
    whether it was. Only the first call of a process looks (and prints): call it before
    anything that may compile (building a match or a learner does)."""
    if not _first:
        _first.update(cold=kernel_cache.is_cold(), since=time.perf_counter())
        if _first["cold"] and not quiet:
            print(f"keepout: compiling kernels, first run only, about "
                  f"{kernel_cache.compile_estimate():.0f} s", file=sys.stderr, flush=True)
    return bool(_first["cold"])


def warm_up(run: Callable[[], object], quiet: bool = False) -> float:
    """Run ``run`` (something that calls every kernel) after :func:`announce`; a cold
    start's compilation time (from the announcement to the end of ``run``) is kept for the
    next announcement. Returns ``run``'s duration, s."""
    cold = announce(quiet)
    start = time.perf_counter()
    run()
    end = time.perf_counter()
    if cold and not _first.get("recorded"):
        kernel_cache.record_compile_time(end - float(_first["since"]))
        _first["recorded"] = True
    return end - start


def warm_up_keepout(task, quiet: bool = False) -> float:
    """One short throwaway trial of learners (its own match, its own seed: nothing the
    command plays is touched) under ``task`` (TaskSettings), so every keepout kernel is
    compiled or loaded before the clock starts."""
    from keepout.task.players import make_player
    from keepout.task.trial import SIDES, KeepoutMatch

    def trial() -> None:
        config = dataclasses.replace(task.keepout, time_limit=0.3)
        match = KeepoutMatch(config, task.world_config())
        players = {side: make_player("wolf", side, config) for side in SIDES}
        match.run_trial(players, [0, 0])
        frozen = {side: player.frozen() for side, player in players.items()}
        match.run_trial(frozen, [0, 1])

    return warm_up(trial, quiet)
