"""The engine below the tasks: N robots (and optionally the ball) on a leading robot axis,
each running the whole control stack every frame in one compiled call. It imports ``sim``
and ``control``, never ``task`` or ``learning``."""

from keepout.engine.command import (
    COMMAND_DTYPE,
    CommandMode,
    CommandRecord,
)

__all__ = ["COMMAND_DTYPE", "CommandMode", "CommandRecord"]
