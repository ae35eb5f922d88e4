"""The learning core: tile coding, GraWoLF, WoLF-PHC, and the small games that validate them.

Knows nothing of MuJoCo: a robot task hands a learner integer feature indices per action and
reports rewards and durations; every random draw goes through a ``numpy.random.Generator``
passed in by the caller.
"""

from keepout.learning.grawolf import (
    GraWoLF,
    GraWoLFConfig,
    LearnerStats,
    Update,
    Variant,
    challenger_config,
    effective_rates,
    goofspiel_config,
    keepout_config,
)
from keepout.learning.policy import Agent, Decision, GibbsPolicy, Learner, UniformPolicy
from keepout.learning.schedules import Hyperbolic, constant
from keepout.learning.tiles import TileCoder, TilingGroup

__all__ = [
    "Agent", "Decision", "GibbsPolicy", "GraWoLF", "GraWoLFConfig", "Hyperbolic",
    "Learner", "LearnerStats", "TileCoder", "TilingGroup", "UniformPolicy", "Update", "Variant",
    "challenger_config", "constant", "effective_rates", "goofspiel_config", "keepout_config",
]
