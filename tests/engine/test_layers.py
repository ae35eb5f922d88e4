"""The engine sits below the tasks: importing it loads neither a task nor a learner."""

from __future__ import annotations

import subprocess
import sys


def test_the_engine_imports_no_task_and_no_learning():
    loaded = subprocess.run(
        [sys.executable, "-c", "import sys, keepout.engine; print(' '.join(sys.modules))"],
        capture_output=True, text=True, check=True).stdout.split()
    above = sorted(m for m in loaded if m.startswith(("keepout.task", "keepout.learning",
                                                      "keepout.soccer")))
    assert not above, f"keepout.engine loads {above}"
    assert "keepout.engine.frame" in loaded and "keepout.control.agent" in loaded
