"""Match._write puts an order straight into the command record's arrays: the same fields,
the same values (mirrored for away), as the record's own setters would write."""

from __future__ import annotations

import math

import numpy as np
import pytest

from keepout.engine.command import CommandRecord
from keepout.soccer.match import Match
from keepout.soccer.tactics import Order


def _setters_write(match: Match, i: int, order: Order, record: CommandRecord) -> None:
    """The order written through the record's setters (what ``Match._write`` did before)."""
    away = match._who[i][1]
    if order.mode == "pose":
        x, y, heading = order.x, order.y, order.heading
        if away:
            x, y = -x, -y
            heading = None if heading is None else math.pi - (-heading) % (2 * math.pi)
        record.go_to(i, x, y, heading)
    elif order.mode == "velocity":
        sign = -1.0 if away else 1.0
        record.hold_velocity(i, sign * order.vx, sign * order.vy, order.omega)
    else:
        record.stop(i)
    record.kick(i, min(order.kick_speed, match._kick_limit))
    record.dribble(i, order.dribble)


def _random_order(rng: np.random.Generator) -> Order:
    order = Order()
    kind = rng.integers(3)
    if kind == 0:
        order.go_to(rng.normal(size=2), None if rng.random() < 0.3 else rng.uniform(-9, 9))
    elif kind == 1:
        order.hold_velocity(*rng.normal(size=3))
    order.kick_speed = float(rng.choice([0.0, rng.uniform(0, 10)]))
    order.dribble = float(rng.choice([0.0, 1.0, rng.uniform()]))
    return order


@pytest.fixture(scope="module")
def match() -> Match:
    return Match(["goalie", "stop"], ["goalie", "stop"], seed=1, seconds=1.0)


def test_an_order_lands_in_the_record_as_the_setters_would_write_it(match):
    rng = np.random.default_rng(3)
    n = len(match.tactics)
    direct, setters = CommandRecord(n), CommandRecord(n)
    for _ in range(400):
        i, order = int(rng.integers(n)), _random_order(rng)
        match._write(i, order, direct)
        _setters_write(match, i, order, setters)
        assert direct.written == setters.written
        for name in direct.array.dtype.names:
            if name != "serial":  # bumped once a write, not once a setter
                np.testing.assert_array_equal(direct.fields[name], setters.fields[name], name)
        direct.written.clear()
        setters.written.clear()
    assert (direct.array["serial"] > 0).all()


@pytest.mark.parametrize("change, message", [
    (lambda o: o.go_to(np.array([math.nan, 0.0])), "target must be finite"),
    (lambda o: o.go_to(np.zeros(2), math.inf), "heading must be finite"),
    (lambda o: o.hold_velocity(0.0, math.nan, 0.0), "velocity must be finite"),
    (lambda o: setattr(o, "kick_speed", -1.0), "kick speed must be finite and >= 0"),
    (lambda o: setattr(o, "kick_speed", math.nan), "kick speed must be finite and >= 0"),
    (lambda o: setattr(o, "dribble", 1.5), r"dribble must be in \[0, 1\]"),
])
def test_a_bad_order_is_refused_in_one_line_before_anything_is_written(match, change, message):
    record = CommandRecord(len(match.tactics))
    before = record.array.copy()
    order = Order()
    change(order)
    with pytest.raises(ValueError, match=message) as error:
        match._write(1, order, record)
    assert "\n" not in str(error.value)
    for name in before.dtype.names:  # field by field: NaN headings compare equal
        np.testing.assert_array_equal(record.fields[name], before[name], name)
    assert not record.written
