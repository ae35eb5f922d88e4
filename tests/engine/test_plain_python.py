"""``NUMBA_DISABLE_JIT=1`` runs the same code as plain Python (issue 14, item 4): every
kernel as its Python function, a bundle as a plain object, MuJoCo's ``mj_step1`` /
``mj_step2``, ruckig's C++ bridge and the task's referee through the same functions
(:mod:`keepout.compiled`, :mod:`keepout.sim.native`, :mod:`keepout.control.ruckig_bridge`,
:mod:`keepout.engine.referee`). Three learning keepout trials and two seconds of a 1 v 1
match with the ball, run so in a subprocess, give the compiled run's bits: the same
outcomes, poses, velocities, tracker means, ball views and learnt weights."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
from oracles import plain_python

ROOT = Path(__file__).resolve().parents[2]
TRIALS, DECISIONS = 3, 60  # about 10 s as Python


def test_plain_python_runs_give_the_compiled_runs_bits(tmp_path):
    out = tmp_path / "plain.npz"
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1", "PYTHONPATH": str(ROOT)}
    done = subprocess.run([sys.executable, str(Path(plain_python.__file__)), str(out),
                           str(TRIALS), str(DECISIONS)], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    plain = np.load(out)
    assert plain["plain"], "the subprocess ran compiled: NUMBA_DISABLE_JIT was not seen"
    compiled = plain_python.runs(TRIALS, DECISIONS)
    assert set(compiled) == set(plain.files) - {"plain"}
    assert len(set(compiled["keepout_outcomes"])) > 1, "the trials should end differently"
    assert np.ptp(compiled["soccer_qpos"][:, -7], axis=0) > 0.05, "the ball should move"
    for name, expected in compiled.items():
        got = plain[name]
        assert got.shape == expected.shape, name
        if expected.dtype.kind == "f":
            assert np.array_equal(got, expected, equal_nan=True), (
                f"{name} differs by {np.nanmax(np.abs(got - expected)):.3g}")
        else:
            assert np.array_equal(got, expected), f"{name}: {got} != {expected}"
