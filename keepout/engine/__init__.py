"""The engine below the tasks: N robots (and optionally the ball) on a leading robot axis,
each running the whole control stack every frame in one compiled call. It imports ``sim``
and ``control``, never ``task`` or ``learning``.

A task uses :class:`Engine` (:mod:`keepout.engine.match`), the command record
(:mod:`keepout.engine.command`), a compiled referee (:mod:`keepout.engine.referee`) and
the views' ball filters (:mod:`keepout.engine.ball`).
"""

from keepout.engine.ball import BallFilterConfig
from keepout.engine.command import (
    COMMAND_DTYPE,
    CommandMode,
    CommandRecord,
)
from keepout.engine.match import Engine, FramesRun, RobotController, controllers_for
from keepout.engine.referee import REFEREE_SIGNATURE, no_referee

__all__ = ["COMMAND_DTYPE", "REFEREE_SIGNATURE", "BallFilterConfig", "CommandMode",
           "CommandRecord", "Engine", "FramesRun", "RobotController", "controllers_for",
           "no_referee"]
