"""keepout: multiagent learning among limited robots, after Bowling (2003).

Layers, each a subpackage, pointing one way: ``sim`` (MuJoCo world, camera, latency) ←
``control`` (tracker, motion control, ERRT, agent loop) ← task code; ``learning`` stands
alone and knows nothing of MuJoCo.
"""

__version__ = "0.1.0"

from keepout.kernel_cache import configure as _configure_kernel_cache

KERNEL_CACHE = _configure_kernel_cache()
