"""Typed settings: every field of a configuration dataclass is checked against its type
annotation and range, however the value arrived (a constructor call, a flag, TOML, JSON,
``--set``, a run's own ``config.json``).

Python does not enforce annotations, and the file formats do not know them: TOML and JSON
give ``"two"`` for a count, ``1e400`` (infinity) for a rate, a list where a table was meant,
and ``"no"`` is a true string. A configuration class calls :func:`check_fields` first in its
``__post_init__`` and :func:`require` for its ranges; :func:`from_spec` builds one from a
parsed file. Every problem is a :class:`SettingError` naming the key (dotted for nested
settings), the value and what is expected.
"""

from __future__ import annotations

import dataclasses
import enum
import functools
import math
import types
import typing
from typing import Any, TypeVar

T = TypeVar("T")


class SettingError(ValueError):
    """A setting of the wrong type or out of range: ``<key> must be <expected>, got <value>``."""

    def __init__(self, key: str, expected: str, value: object) -> None:
        super().__init__(f"{key} must be {expected}, got {value!r}")
        self.key, self.expected, self.value = key, expected, value

    def within(self, parent: str) -> SettingError:
        """The same problem, keyed from the enclosing setting (``keepout.n_actions``)."""
        return SettingError(f"{parent}.{self.key}", self.expected, self.value)


@functools.cache
def _hints(cls: type) -> dict[str, Any]:
    return typing.get_type_hints(cls)


def _is_number(value: object) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def expected_type(hint: Any, value: object) -> str | None:
    """What ``hint`` wants, when ``value`` is not of it; None when it is (or the hint is not
    one this module checks: such fields are their own class's business)."""
    if hint is bool:
        return None if isinstance(value, bool) else "true or false"
    if hint is int:
        return None if isinstance(value, int) and not isinstance(value, bool) else "an integer"
    if hint is float:
        if _is_number(value) and math.isfinite(value):
            return None
        return "a finite number"
    if hint is str:
        return None if isinstance(value, str) else "a string"
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if origin in (types.UnionType, typing.Union):
        if value is None and type(None) in args:
            return None
        options = [a for a in args if a is not type(None)]
        wants = [expected_type(a, value) for a in options]
        if None in wants:
            return None
        return " or ".join(w for w in wants if w) + (" or null" if type(None) in args else "")
    if origin is tuple and len(args) == 2 and args[1] is Ellipsis:
        noun = {int: "integers", float: "finite numbers", str: "strings",
                bool: "true/false values"}.get(args[0], "values")
        if not isinstance(value, tuple) or any(expected_type(args[0], v) for v in value):
            return f"a list of {noun}"
        return None
    if isinstance(hint, type) and (dataclasses.is_dataclass(hint) or issubclass(hint, enum.Enum)):
        return None if isinstance(value, hint) else f"a {hint.__name__}"
    return None


def check_fields(instance: object) -> None:
    """Raise :class:`SettingError` for the first field not of its annotated type."""
    hints = _hints(type(instance))
    for field in dataclasses.fields(instance):
        value = getattr(instance, field.name)
        expected = expected_type(hints[field.name], value)
        if expected is not None:
            raise SettingError(field.name, expected, value)


def require(instance: object, name: str, ok: bool, expected: str) -> None:
    """Raise :class:`SettingError` for field ``name`` unless ``ok``."""
    if not ok:
        raise SettingError(name, expected, getattr(instance, name))


def require_all(instance: object, names: tuple[str, ...], test, expected: str) -> None:
    """:func:`require` with ``test(value)`` for each of ``names``."""
    for name in names:
        require(instance, name, test(getattr(instance, name)), expected)


def from_spec(cls: type[T], spec: object, what: str) -> T:
    """Build the configuration ``cls`` from a parsed file's table: unknown keys are an error,
    lists become the tuples the class holds, nested tables build nested configurations, and
    every error names its key from the top (``keepout.collision_rule``)."""
    if not isinstance(spec, dict):
        raise ValueError(f"{what} settings must be a table of KEY = VALUE, got {spec!r}")
    hints = _hints(cls)
    unknown = sorted(str(key) for key in spec if key not in hints)
    if unknown:
        raise ValueError(f"unknown {what} settings: {', '.join(unknown)}")
    values = {}
    for name, value in spec.items():
        hint = hints[name]
        if typing.get_origin(hint) is tuple and isinstance(value, list):
            value = tuple(value)
        elif isinstance(hint, type) and dataclasses.is_dataclass(hint) and isinstance(value, dict):
            try:
                value = hint.from_dict(value)
            except SettingError as error:
                raise error.within(name) from None
        values[name] = value
    return cls(**values)
