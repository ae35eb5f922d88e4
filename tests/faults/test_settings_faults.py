"""Hand-edited and mistyped settings: every field of every configuration class is checked for
type and range, whichever way it arrives (constructor, TOML, JSON, ``--set``, a flag), with
one message naming the key, the value and what is expected; every numeric option of every
command refuses NaN and infinity, naming the option."""

import argparse
import dataclasses
import math

import pytest

from keepout.cli import build_parser, main
from keepout.experiments.goofspiel_experiments import GoofspielExperimentConfig
from keepout.experiments.keepout_experiments import KeepoutExperimentConfig
from keepout.experiments.runner import RayOptions
from keepout.sim.config import WorldConfig
from keepout.task.config import KeepoutConfig
from keepout.task.training import TrainConfig

CLASSES = [KeepoutConfig, TrainConfig, WorldConfig, RayOptions, KeepoutExperimentConfig,
           GoofspielExperimentConfig]


class Alien:
    """A value of no type any setting has."""

    def __repr__(self) -> str:
        return "<alien>"


@pytest.mark.parametrize("cls", CLASSES, ids=lambda c: c.__name__)
def test_every_field_of_every_config_class_checks_its_type(cls):
    for field in dataclasses.fields(cls):
        with pytest.raises(ValueError, match=rf"^{field.name} must be .*, got <alien>$"):
            cls(**{field.name: Alien()})


@pytest.mark.parametrize("cls", CLASSES, ids=lambda c: c.__name__)
def test_no_number_field_takes_nan_infinity_or_a_bool(cls):
    for field in dataclasses.fields(cls):
        default = getattr(cls(), field.name)
        if isinstance(default, bool) or not isinstance(default, int | float):
            continue
        for bad in (math.nan, math.inf, True):
            with pytest.raises(ValueError, match=f"^{field.name} must be"):
                cls(**{field.name: bad})


CASES = [
    (lambda: KeepoutConfig(collision_rule="no"), "collision_rule must be true or false, got 'no'"),
    (lambda: KeepoutConfig(n_actions=7.5), "n_actions must be an integer, got 7.5"),
    (lambda: KeepoutConfig(attacker_kind="legged"), "attacker_kind must be one of omni, diff"),
    (lambda: KeepoutConfig(discount=1.5), r"discount must be in \(0, 1\], got 1.5"),
    (lambda: TrainConfig(seed=-1), "seed must be a non-negative integer, got -1"),
    (lambda: TrainConfig(attacker=""), "attacker must be a player's name"),
    (lambda: RayOptions(max_retries=-1), "max_retries must be a non-negative integer"),
    (lambda: RayOptions(num_cpus=0), "num_cpus must be at least 1, got 0"),
    (lambda: KeepoutExperimentConfig(freeze_at=(0,)), "freeze_at must be a list of trial"),
    (lambda: GoofspielExperimentConfig(sizes=(1,)), "sizes must be a list of cards per suit"),
    (lambda: TrainConfig.from_dict({"keepout": {"n_actions": 7.5}}),
     "keepout.n_actions must be an integer, got 7.5"),
    (lambda: TrainConfig.from_dict({"trials": "forty"}), "trials must be an integer"),
    (lambda: TrainConfig.from_dict({"keepout": []}), "keepout must be a KeepoutConfig"),
    (lambda: TrainConfig.from_dict([]), "training settings must be a table"),
    (lambda: GoofspielExperimentConfig.from_dict({"sizes": "abc"}),
     "sizes must be a list of integers, got 'abc'"),
    (lambda: KeepoutExperimentConfig.from_dict({"runs": "two"}), "runs must be an integer"),
    (lambda: KeepoutExperimentConfig.from_dict({"eval_trials": 1e400}),
     "eval_trials must be an integer, got inf"),
]


@pytest.mark.parametrize("case", range(len(CASES)))
def test_a_bad_setting_is_one_message_naming_key_value_and_expectation(case):
    build, message = CASES[case]
    with pytest.raises(ValueError, match=f"^{message}"):
        build()


# -- settings through the command line -------------------------------------------------------
def experiment(tmp_path, capsys, *args, game="goofspiel"):
    code = main(["experiment", "improvement", "--game", game, "--out", str(tmp_path / "out"),
                 "--quiet", *args])
    err = capsys.readouterr().err.strip()
    return code, err


FILES = {
    "runs.toml": ('runs = "two"\n', "runs must be an integer, got 'two'"),
    "huge.toml": ("eval_games = 1e400\n", "eval_games must be an integer, got inf"),
    "broken.toml": ("runs = = 2\n", "broken.toml: not valid TOML"),
    "list.json": ("[1, 2]\n", "list.json: must hold a table of settings, got list"),
    "broken.json": ('{"runs": 2,}\n', "broken.json: not valid JSON"),
}


@pytest.mark.parametrize("name", list(FILES))
def test_a_bad_config_file_is_one_line_and_nothing_runs(tmp_path, capsys, name):
    text, message = FILES[name]
    (tmp_path / name).write_text(text)
    code, err = experiment(tmp_path, capsys, "--config", str(tmp_path / name))
    assert code == 2 and message in err and "\n" not in err
    assert not (tmp_path / "out").exists()


SETS = {
    "sizes=abc": ("goofspiel", (), "sizes must be a list of integers, got 'abc'"),
    "keepout.collision_rule=False": (
        "keepout", (), "keepout.collision_rule must be true or false, got 'False'"),
    "keepout.n_actions=7.5": ("keepout", (), "keepout.n_actions must be an integer, got 7.5"),
    "runs.deep=1": ("goofspiel", (), "runs must be an integer, got {'deep': 1}"),
    "train_games.deep=1": ("goofspiel", ("--preset", "smoke"),
                           "train_games is not a table of settings"),
    "runs": ("goofspiel", (), "--set wants KEY=VALUE"),
}


@pytest.mark.parametrize("item", list(SETS))
def test_a_bad_set_is_one_line_and_nothing_runs(tmp_path, capsys, item):
    game, extra, message = SETS[item]
    code, err = experiment(tmp_path, capsys, "--set", item, *extra, game=game)
    assert code == 2 and message in err and "\n" not in err
    assert not (tmp_path / "out").exists()


def _subcommands(parser, prefix=()):
    """(command words, parser) for every command and nested command."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield from _subcommands(sub, (*prefix, name))
    if prefix:
        yield prefix, parser


NUMERIC = [(words, action.option_strings[-1])
           for words, parser in _subcommands(build_parser())
           for action in parser._actions
           if action.option_strings and action.type is not None]


def test_every_numeric_option_has_a_checked_type():
    from keepout.cli import numbers

    assert len(NUMERIC) > 40
    for words, parser in _subcommands(build_parser()):
        for action in parser._actions:
            assert action.type not in (int, float), (words, action.option_strings)
            if action.type is not None:
                assert action.type.__module__ == numbers.__name__, (words, action.dest)


@pytest.mark.parametrize(("words", "option"), NUMERIC, ids=lambda v: " ".join(v)
                         if isinstance(v, tuple) else v)
def test_every_numeric_option_refuses_nan_and_infinity_by_name(capsys, words, option):
    for bad in ("nan", "inf", "-inf", "forty"):
        with pytest.raises(SystemExit) as caught:
            main([*words, f"{option}={bad}"])
        assert caught.value.code == 2
        last = capsys.readouterr().err.strip().splitlines()[-1]
        assert f"argument {option}: must be" in last and repr(bad) in last, last
