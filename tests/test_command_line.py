"""One command line: every command takes --quiet, shows its defaults in --help and says
what it does; learner names need no shell quoting; experiment asks before a long sweep;
a cold kernel cache is announced before the clock starts."""

import argparse
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from keepout import kernel_cache
from keepout.cli import all_parsers, build_parser, main

#: Commands left out of these checks (none: soccer follows them too).
OTHERS: set[str] = set()


def commands():
    """(words, parser) of every command that runs something (no further subcommands)."""
    def walk(parser, words):
        subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
        if not subs and words:
            yield words, parser
        for action in subs:
            for name, sub in action.choices.items():
                yield from walk(sub, (*words, name))
    return [(w, p) for w, p in walk(build_parser(), ()) if w[0] not in OTHERS]


def test_every_command_takes_quiet_and_has_a_description():
    found = commands()
    assert len(found) >= 12
    for words, parser in found:
        options = {s for a in parser._actions for s in a.option_strings}
        assert "--quiet" in options, words
        assert parser.description, f"keepout {' '.join(words)} has no description"


def test_help_shows_every_default():
    for parser in all_parsers(build_parser()):
        if parser.prog.split()[1:2] and parser.prog.split()[1] in OTHERS:
            continue
        formatter = parser._get_formatter()
        for action in parser._actions:
            if (not action.option_strings or action.default is None
                    or action.default is False or action.default in (argparse.SUPPRESS, [])):
                continue  # nothing to show (a flag; an option off unless given)
            text = formatter._expand_help(action) if action.help else ""
            assert "default" in text, (parser.prog, action.option_strings, text)
    text = build_parser()._subparsers._group_actions[0].choices["eval"].format_help()
    assert "(default: 200)" in " ".join(text.split())  # --trials, which had no help text


def test_learner_names_need_no_quoting_and_old_ones_still_work():
    plain = re.compile(r"^[a-z0-9][a-z0-9-]*$")
    for words, parser in commands():
        for action in parser._actions:
            if action.dest in ("learner", "algorithms", "attacker", "defender", "variant"):
                names = action.choices or []
                if action.metavar and action.metavar.startswith("{"):
                    names = action.metavar.strip("{}").split(",")
                for name in names:
                    assert plain.match(str(name)), (words, action.dest, name)
    parse = build_parser().parse_args
    assert parse(["games", "gridsoccer", "--learner", "PHC(L)"]).learner == "phc-l"
    assert parse(["games", "gridsoccer"]).learner == "wolf-phc"
    assert parse(["games", "goofspiel", "--variant", "fast"]).learner == "fast"
    with pytest.raises(SystemExit):
        parse(["games", "gridsoccer", "--learner", "PHC(X)"])


def test_experiment_prints_its_estimate_and_asks_before_a_long_sweep(tmp_path, capsys):
    out = tmp_path / "sweep"
    code = main(["experiment", "challengers", "--out", str(out), "--num-cpus", "2"])
    captured = capsys.readouterr()
    assert code == 2 and "--yes" in captured.err and "over an hour" in captured.err
    hours = float(re.search(r"([\d.]+) h on 2 core", captured.out).group(1))
    assert hours > 1 and not out.exists()  # nothing written before the answer


def test_train_prints_json(tmp_path, capsys):
    assert main(["train", "--trials", "2", "--out", str(tmp_path / "r"), "--record", "0",
                 "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["command"] == "train" and result["success"]["trials"] == 2
    assert Path(result["policies"]["attacker"]).is_file()


def test_a_cold_cache_is_announced_with_the_last_timing(tmp_path, capsys):
    folder = tmp_path / "kernels" / "key"
    folder.mkdir(parents=True)
    assert kernel_cache.is_cold(folder)
    assert kernel_cache.compile_estimate(folder) == kernel_cache.DEFAULT_COMPILE_S
    kernel_cache.record_compile_time(12.3, folder)
    assert kernel_cache.compile_estimate(folder) == 12.3
    (folder / "x.nbi").write_bytes(b"")
    assert not kernel_cache.is_cold(folder)


def test_ray_prints_no_start_up_lines_with_quiet(tmp_path):
    config = tmp_path / "sizes.toml"
    config.write_text('sizes = [3]\nruns = 1\ntrain_games = 20\nsnapshot_every = 10\n'
                      'challenger_games = 10\neval_games = 5\ncurve_size = 3\n'
                      'curve_every = 10\ncurve_eval_games = 5\nalgorithms = ["wolf"]\n')
    done = subprocess.run([sys.executable, "-m", "keepout", "experiment", "improvement",
                           "--game", "goofspiel", "--config", str(config), "--out",
                           str(tmp_path / "out"), "--num-cpus", "1", "--quiet"],
                          capture_output=True, text=True, timeout=600,
                          cwd=Path(__file__).parents[1])
    assert done.returncode == 0, done.stderr[-2000:]
    assert (tmp_path / "out" / "improvement" / "report.md").is_file()
    assert "Ray" not in done.stderr, done.stderr  # "Started a local Ray instance", ...
    assert "%|" not in done.stderr  # no progress bar


@pytest.mark.expensive
def test_a_first_run_says_it_compiles_before_its_progress_bar(tmp_path):
    """A fresh kernel cache (about a minute of compiling): one line, before the bar; the
    next run, warm, says nothing."""
    env = {k: v for k, v in os.environ.items()
           if k not in ("NUMBA_CACHE_DIR", "KEEPOUT_KERNEL_DIR", "KEEPOUT_KERNEL_BASE")}
    env["KEEPOUT_KERNEL_CACHE"] = str(tmp_path / "cache")
    runs = [subprocess.run([sys.executable, "-m", "keepout", "eval", "--trials", "2"],
                           capture_output=True, text=True, env=env, timeout=900,
                           cwd=Path(__file__).parents[1]) for _ in range(2)]
    for done in runs:
        assert done.returncode == 0, done.stderr[-2000:]
    cold, warm = (done.stderr for done in runs)
    assert cold.startswith("keepout: compiling kernels, first run only, about "), cold
    assert cold.count("compiling kernels") == 1 and "eval:" in cold.split("\n", 1)[1]
    assert "compiling" not in warm
    assert float((tmp_path / "cache" / "compile_seconds").read_text()) > 1
