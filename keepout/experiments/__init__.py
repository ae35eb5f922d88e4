"""Experiments of §6.3-§6.4 (challengers, improvement over the initial policy, value while
learning) for keepout and goofspiel, as sweeps of independent Ray tasks with plots and a
Markdown report.

Layout of a sweep folder (``--out``)::

    runs/<key>/            one independent run per folder (task.json, result.json, ...)
    <experiment>/          config.json, results.csv, *.png, report.md

Experiments of one game share ``runs/``: the learning curve reuses the self-play runs the
challengers were frozen from.
"""
