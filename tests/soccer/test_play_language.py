"""The play language: the thesis's three plays field by field, errors, and fuzzing."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from keepout.soccer.play import Circle, Coordinate, Rectangle, Result, YAxis
from keepout.soccer.play_language import (
    ParseError,
    load_play,
    parse_bytes,
    parse_play,
    parse_tactic,
)
from keepout.soccer.tactic_specs import TACTICS

PLAYS = Path(__file__).parents[2] / "keepout" / "soccer" / "plays"
FILES = sorted(PLAYS.glob("*.play"))


def test_the_three_plays_ship():
    assert [f.name for f in FILES] == ["naive_offense.play", "two_attackers_corner_dribble_1.play",
                                       "two_attackers_pass.play"]


def _args(call):
    return {a.name: a.value for a in call.args}


def test_table_7_2_naive_offense():
    play = load_play(PLAYS / "naive_offense.play")
    assert play.name == "Naive Offense"
    assert len(play.applicable) == 1
    (offense,) = play.applicable[0]
    assert (offense.predicate, offense.args, offense.negated, offense.line) == ("offense", (),
                                                                                 False, 3)
    (done,) = play.done
    assert done.result is Result.ABORTED and done.line == 4
    assert [(lit.predicate, lit.negated) for lit in done.conjunction] == [("offense", True)]
    assert play.timeout is None and play.opponent_roles == ()
    assert [r.number for r in play.roles] == [1, 2, 3, 4]
    assert [[c.tactic for c in r.tactics] for r in play.roles] == [
        ["shoot"], ["defend_point"], ["defend_lane"], ["defend_point"]]
    assert _args(play.roles[0].tactics[0]) == {"mode": "aim"}
    point = _args(play.roles[1].tactics[0])
    assert point["coordinate_1"] == Coordinate(-1.4, 0.25)
    assert point["min_dist"] == 0.0 and point["max_dist"] == pytest.approx(0.7)
    lane = _args(play.roles[2].tactics[0])
    assert lane["coordinate_1"] == Coordinate(0.0, -0.2, ball_relative=True)
    assert lane["coordinate_2"] == Coordinate(1.175, -0.2, ball_relative=True)
    assert _args(play.roles[3].tactics[0])["max_dist"] == pytest.approx(1.4)
    assert play.roles[3].tactics[0].line == 16


def test_table_7_4_corner_dribble():
    play = load_play(PLAYS / "two_attackers_corner_dribble_1.play")
    assert play.name == "Two Attackers, Corner Dribble 1"
    # Table 7.4 spells it in_their_corner; the canonical name is ball_in_their_corner.
    assert [lit.predicate for lit in play.applicable[0]] == ["offense", "ball_in_their_corner"]
    assert play.timeout == 15.0
    dribble, shoot = play.roles[0].tactics
    region = dribble.arg("region")
    assert region == Rectangle(Coordinate(1.1, 0.8, True), Coordinate(0.7, 0.8, True),
                               pytest.approx(0.3))
    assert dribble.active and shoot.arg("mode") == "aim"
    block = _args(play.roles[1].tactics[0])
    assert block == {"min_dist": pytest.approx(0.32), "max_dist": pytest.approx(0.9),
                     "side_pref": -1}
    assert play.roles[2].tactics[0].arg("region").width == pytest.approx(0.5)
    line = _args(play.roles[3].tactics[0])
    assert line["coordinate_1"] == Coordinate(-1.4, 1.15)
    assert line["coordinate_2"] == Coordinate(-1.4, -1.15)
    assert (line["min_dist"], line["max_dist"]) == (pytest.approx(1.1), pytest.approx(1.4))


def test_table_7_5_pass_with_an_opponent_role():
    play = load_play(PLAYS / "two_attackers_pass.play")
    assert play.name == "Two Attackers, Pass"
    (opponent,) = play.opponent_roles
    assert (opponent.number, opponent.criterion, opponent.line) == (0, "closest_to_ball", 6)
    passer, blocker, receiver, defender = play.roles
    assert [c.tactic for c in passer.tactics] == ["pass", "mark"]
    assert passer.tactics[0].arg("target") == 3
    assert _args(passer.tactics[1]) == {"opponent": 0, "from": "from_shot"}
    assert [c.tactic for c in receiver.tactics] == ["position_for_pass", "receive_pass", "shoot"]
    assert receiver.tactics[0].arg("region") == Rectangle(Coordinate(1.0, 0.0),
                                                          Coordinate(0.7, 0.0), 0.5)
    assert receiver.tactics[1].args == ()
    assert defender.tactics[0].arg("min_dist") == pytest.approx(1.0)
    assert [c.active for c in receiver.tactics] == [False, True, True]


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.stem)
def test_canonical_text_parses_back_to_the_same_play(path):
    play = load_play(path)
    again = parse_play(play.text(), play.source)
    strip = {"line"}

    def shape(value):
        if dataclasses.is_dataclass(value):
            return {f.name: shape(getattr(value, f.name)) for f in dataclasses.fields(value)
                    if f.name not in strip}
        if isinstance(value, tuple):
            return tuple(shape(v) for v in value)
        return round(value, 9) if isinstance(value, float) else value

    assert shape(again) == shape(play)


def test_plays_are_frozen():
    play = load_play(FILES[0])
    with pytest.raises(dataclasses.FrozenInstanceError):
        play.name = "other"


MINIMAL = "PLAY P\nAPPLICABLE offense\nROLE 1\n  {tactic}\n  none\n"


@pytest.mark.parametrize("tactic, name, value", [
    ("shoot Aim", "mode", "aim"), ("shoot NoAim", "mode", "noaim"), ("shoot N", "mode", "noaim"),
    ("mark 0 shot", "from", "from_shot"), ("mark 0 our-goal", "from", "from_our_goal"),
    ("position {B S 100 -50} 1.5", "coordinate", Coordinate(0.1, -0.05, True, YAxis.BALL_SIDE)),
    ("position {SO 100 -50} 0", "coordinate", Coordinate(0.1, -0.05, False,
                                                         YAxis.BALL_THEN_OPPONENTS)),
    ("spin_to_region {C {B 0 0} 250}", "region", Circle(Coordinate(0, 0, True), 0.25)),
    ("velocity 500 -250 1.0", "vy", -0.25),
    ("steal", "coordinate", None), ("steal {0 0}", "coordinate", Coordinate(0.0, 0.0)),
    ("position_for_rebound", "region", None),
])
def test_parameter_spellings_and_units(tactic, name, value):
    text = MINIMAL.format(tactic=tactic)
    if tactic.startswith("mark"):
        text = text.replace("ROLE 1", "ROLE 0 closest_to_ball\nROLE 1")
    call = parse_play(text).roles[0].tactics[0]
    assert call.arg(name) == value


def test_shoot_deflect_takes_a_role_and_predicates_take_millimetres():
    play = parse_play("PLAY P\nAPPLICABLE ball_x.gt -500 !ball_absy_lt 200\n"
                      "APPLICABLE nopponents.our_side 2 ball.in.their.corner\n"
                      "DONE succeeded our_ball\nDONE completed defense\n"
                      "ROLE 1\n shoot D 2\n none\nROLE 2\n receive_deflection\n none\n")
    assert play.roles[0].tactics[0].arg("target") == 2
    first, second = play.applicable
    assert [(lit.predicate, lit.args, lit.negated) for lit in first] == [
        ("ball_x_gt", (-0.5,), False), ("ball_absy_lt", (0.2,), True)]
    assert [(lit.predicate, lit.args) for lit in second] == [
        ("nopponents_our_side", (2.0,)), ("ball_in_their_corner", ())]
    assert [d.result for d in play.done] == [Result.SUCCEEDED, Result.COMPLETED]


@pytest.mark.parametrize("text, line, expected", [
    ("", 1, "expected 'PLAY <name>'"),
    ("ROLE 1\n", 1, "expected 'PLAY <name>' first"),
    ("PLAY\n", 1, "name after PLAY"),
    ("PLAY P\nROLE 1\n shoot A\n none\n", 4, "at least one APPLICABLE"),
    ("PLAY P\nAPPLICABLE offence\n", 2, "unknown predicate 'offence'"),
    ("PLAY P\nAPPLICABLE\n", 2, "at least one predicate"),
    ("PLAY P\nAPPLICABLE ball_x_gt\n", 2, "ball_x_gt's distance (mm), found the end"),
    ("PLAY P\nAPPLICABLE ball_x_gt 1e400\n", 2, "out of range"),
    ("PLAY P\nAPPLICABLE ball_x_gt nan\n", 2, "(a number), found 'nan'"),
    ("PLAY P\nAPPLICABLE !\n", 2, "predicate right after '!'"),
    ("PLAY P\nAPPLICABLE offense\nDONE won offense\n", 3, "expected a result"),
    ("PLAY P\nAPPLICABLE offense\nTIMEOUT -3\n", 3, "timeout must be > 0"),
    ("PLAY P\nAPPLICABLE offense\nROLE 1\n  shot A\n  none\n", 4, "unknown tactic 'shot'"),
    ("PLAY P\nAPPLICABLE offense\nROLE 1\n  shoot\n  none\n", 4, "shoot's <mode>"),
    ("PLAY P\nAPPLICABLE offense\nROLE 1\n  shoot A 3\n  none\n", 4, "unexpected '3'"),
    ("PLAY P\nAPPLICABLE offense\nROLE 1\n  shoot A\n", 4, "expected 'none' to end ROLE 1"),
    ("PLAY P\nAPPLICABLE offense\nROLE 2\n  shoot A\n  none\n", 3, "expected ROLE 1"),
    ("PLAY P\nAPPLICABLE offense\nROLE 1\n  none\n", 4, "at least one tactic"),
    ("PLAY P\nAPPLICABLE offense\nROLE 1\n  shoot A\n  none more\n", 5, "unexpected 'more'"),
    ("PLAY P\nAPPLICABLE offense\nROLE 1\n  block 900 320 -1\n  none\n", 4, "exceeds"),
    ("PLAY P\nAPPLICABLE offense\nROLE 1\n  block 320 900 2\n  none\n", 4, "-1, 0 or 1"),
    ("PLAY P\nAPPLICABLE offense\nROLE 1\n  defend_point {0 0 0} 0 1\n  none\n", 4, "'}'"),
    ("PLAY P\nAPPLICABLE offense\nROLE 1\n  defend_lane {BB 0 0} {0 0}\n  none\n", 4,
     "repeated coordinate flag"),
    ("PLAY P\nAPPLICABLE offense\nROLE 1\n  dribble_to_region {Q {0 0} 5}\n  none\n", 4,
     "expected R (rectangle) or C (circle)"),
    ("PLAY P\nAPPLICABLE offense\nROLE 1\n  pass 1\n  none\n", 4, "refers to role 1"),
    ("PLAY P\nAPPLICABLE offense\nROLE 1\n  mark 0 from_shot\n  none\n", 4,
     "opponent role 0, which the play does not define"),
    ("PLAY P\nAPPLICABLE offense\nROLE 1\n  shoot A\n  none\nROLE 0 closest_to_ball\n", 6,
     "opponent roles come first"),
    ("PLAY P\nAPPLICABLE offense\nROLE 0 nearest\n", 3, "unknown opponent-role criterion"),
    ("PLAY P\nAPPLICABLE offense\nROLE 1\n  shoot A\n  none\nDONE failed defense\n", 6,
     "DONE after the team roles"),
])
def test_malformed_plays_name_file_line_and_expectation(text, line, expected):
    with pytest.raises(ParseError) as caught:
        parse_play(text, "bad.play")
    error = caught.value
    assert (error.source, error.line) == ("bad.play", line), str(error)
    assert expected in error.message
    assert str(error).startswith(f"bad.play:{line}: ")
    assert "\n" not in str(error)


@pytest.mark.parametrize("tactic, expected", [
    ("block 300", "(usage: block <min_dist> <max_dist> <side_pref>)"),
    ("shoot Sideways", "(usage: shoot (aim | deflect <role> | noaim))"),
    ("mark 0 from_nowhere", "(usage: mark <opponent> ("),
])
def test_a_tactic_with_wrong_arguments_is_shown_its_usage(tactic, expected):
    """A short or wrong argument list names the tactic's whole signature, so the user sees
    every argument still to give, not only the next one."""
    with pytest.raises(ParseError) as caught:
        parse_tactic(tactic)
    assert expected in caught.value.message
    assert "\n" not in str(caught.value)


def test_non_utf8_bytes_are_a_parse_error_with_the_line():
    with pytest.raises(ParseError) as caught:
        parse_bytes(b"PLAY P\nAPPLICABLE \xff\n", "x.play")
    assert caught.value.line == 2 and "UTF-8" in caught.value.message


def test_comments_blank_lines_and_keyword_case():
    play = parse_play("# a comment\n\nplay  Spaced   Name  # trailing\napplicable offense\n"
                      "role 1\n shoot a\n none\n")
    assert play.name == "Spaced Name" and play.roles[0].tactics[0].arg("mode") == "aim"


def test_every_tactic_of_table_7_6_is_known():
    assert len(TACTICS) == 28
    assert {"shoot", "defend_line", "position_for_rebound", "velocity"} <= set(TACTICS)
    assert TACTICS["defend_line"].signature() == (
        "defend_line <coordinate_1> <coordinate_2> <min_dist> <max_dist>")


def test_coordinate_resolution():
    ball = np.array([0.5, -0.3])
    assert np.allclose(Coordinate(0.1, 0.2, True).resolve(ball), [0.6, -0.1])
    assert np.allclose(Coordinate(0.1, 0.2, False, YAxis.BALL_SIDE).resolve(ball, -1.0),
                       [0.1, -0.2])
    assert np.allclose(Coordinate(0.1, 0.2).resolve(ball, -1.0), [0.1, 0.2])


SAMPLES = [f.read_bytes() for f in FILES]
_FUZZ = settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _parses_or_parse_error(data: bytes) -> None:
    try:
        parse_bytes(data, "fuzz.play")
    except ParseError as error:
        assert error.source == "fuzz.play" and error.line >= 1


@_FUZZ
@given(st.binary(max_size=400))
def test_random_bytes_parse_or_raise_parse_error(data):
    _parses_or_parse_error(data)


@st.composite
def _mutated(draw):
    data = bytearray(draw(st.sampled_from(SAMPLES)))
    for _ in range(draw(st.integers(1, 6))):
        action = draw(st.sampled_from(["flip", "delete", "insert", "duplicate"]))
        at = draw(st.integers(0, len(data)))
        if action == "flip" and at < len(data):
            data[at] = draw(st.integers(0, 255))
        elif action == "delete":
            del data[at:at + draw(st.integers(1, 20))]
        elif action == "insert":
            data[at:at] = draw(st.sampled_from(
                [b"{", b"}", b"!", b" none\n", b"ROLE 0 closest_to_ball\n", b"\n", b"-",
                 b"1e309", b"B", b"{R", b"#", b"\xc3", b"99999999999999999999", b"\x00"]))
        else:
            end = min(len(data), at + draw(st.integers(1, 40)))
            data[at:at] = data[at:end]
    return bytes(data)


@_FUZZ
@given(_mutated())
def test_mutated_plays_parse_or_raise_parse_error(data):
    _parses_or_parse_error(data)


@_FUZZ
@given(st.lists(st.sampled_from(
    ["PLAY", "APPLICABLE", "DONE", "TIMEOUT", "ROLE", "OROLE", "none", "shoot", "A", "pass",
     "mark", "block", "{", "}", "R", "C", "B", "S", "O", "0", "1", "2", "-1", "300", "1.5",
     "offense", "!offense", "aborted", "closest_to_ball", "position", "\n", "from_shot",
     "dribble_to_shoot", "ball_x_gt", "TIMEOUT 15"]),
    max_size=60))
def test_token_soup_parses_or_raises_parse_error(tokens):
    _parses_or_parse_error(" ".join(tokens).encode())


_ARGUMENT_TOKENS = ["{", "}", "R", "C", "B", "S", "O", "SO", "BS", "0", "2", "-1", "300",
                    "-1400", "1.5", "1e9", "A", "Aim", "D", "N", "from_shot", "shot", "x"]


@_FUZZ
@given(st.lists(st.tuples(st.sampled_from(sorted(TACTICS)),
                          st.lists(st.sampled_from(_ARGUMENT_TOKENS), max_size=12)),
                min_size=1, max_size=4),
       st.booleans())
def test_random_tactic_lines_parse_or_raise_parse_error(lines, ended):
    body = "".join(f"  {name} {' '.join(tokens)}\n" for name, tokens in lines)
    text = ("PLAY P\nAPPLICABLE offense\nROLE 0 closest_to_ball\nROLE 1\n" + body
            + ("  none\nROLE 2\n  receive_pass\n  none\n" if ended else ""))
    _parses_or_parse_error(text.encode())


GOLDEN = Path(__file__).parent / "golden"


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.stem)
def test_parsed_plays_match_their_golden_files(path):
    # regenerate with `PYTHONPATH=. python scripts/regenerate_play_goldens.py` after a
    # deliberate change to the parser or the printer
    parsed = parse_bytes(path.read_bytes(), path.name).describe()
    assert parsed == (GOLDEN / f"{path.stem}.txt").read_text()


_MM_VALUES = st.integers(-3000, 3000).map(str)


@st.composite
def _coordinate_text(draw):
    flags = draw(st.sampled_from(["", "B ", "S ", "BSO ", "O "]))
    return f"{{{flags}{draw(_MM_VALUES)} {draw(_MM_VALUES)}}}"


@st.composite
def _argument_text(draw, param, roles):
    from keepout.soccer.tactic_specs import ParamKind as K

    kind = param.kind
    if kind is K.COORDINATE:
        return draw(_coordinate_text())
    if kind is K.REGION:
        if draw(st.booleans()):
            return (f"{{R {draw(_coordinate_text())} {draw(_coordinate_text())} "
                    f"{draw(st.integers(0, 900))}}}")
        return f"{{C {draw(_coordinate_text())} {draw(st.integers(1, 900))}}}"
    if kind in (K.DISTANCE, K.SPEED):
        return str(draw(st.integers(0, 2000)))
    if kind in (K.ANGLE, K.ANGULAR_SPEED):
        return draw(st.sampled_from(["0", "1.5", "-3.14159"]))
    if kind is K.SIDE:
        return draw(st.sampled_from(["-1", "0", "1"]))
    if kind in (K.ROLE, K.OPPONENT_ROLE):
        return str(draw(st.sampled_from(roles if kind is K.ROLE else [0])))
    word = draw(st.sampled_from(sorted(param.aliases)))
    follow = param.follow.get(param.canonical(word), ())
    return " ".join([word, *(draw(_argument_text(p, roles)) for p in follow)])


@st.composite
def _valid_play(draw):
    count = draw(st.integers(2, 4))
    lines = ["PLAY Generated", "APPLICABLE offense !ball_x_gt -250",
             "DONE completed ball_in_their_corner", "TIMEOUT 12.5", "ROLE 0 closest_to_ball"]
    for number in range(1, count + 1):
        others = [n for n in range(1, count + 1) if n != number]
        lines.append(f"ROLE {number}")
        for name in draw(st.lists(st.sampled_from(sorted(TACTICS)), min_size=1, max_size=3)):
            spec = TACTICS[name]
            params = [p for p in spec.params if not p.optional or draw(st.booleans())]
            if name in ("defend_line", "defend_point", "block"):
                low, high = sorted(draw(st.lists(st.integers(0, 2000), min_size=2,
                                                 max_size=2)))
                words = [draw(_argument_text(p, others)) for p in params]
                names = [p.name for p in params]
                words[names.index("min_dist")], words[names.index("max_dist")] = (
                    str(low), str(high))
            else:
                words = [draw(_argument_text(p, others)) for p in params]
            lines.append("  " + " ".join([name, *words]))
        lines.append("  none")
    return "\n".join(lines) + "\n"


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_valid_play())
def test_generated_plays_parse_and_print_back_to_themselves(text):
    play = parse_play(text)
    assert parse_play(play.text()).text() == play.text()
    assert len(play.roles) == text.count("\nROLE ") - 1
