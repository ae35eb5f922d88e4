"""keepout: multiagent learning among limited robots, after Bowling (2003).

Layers, each a subpackage, pointing one way: ``sim`` (MuJoCo world, camera, latency) ←
``control`` (tracker, motion control, ERRT, one robot's controller) ← ``engine`` (N robots
frame after frame, :mod:`keepout.engine`) ← task code; ``learning`` stands
alone and knows nothing of MuJoCo.

Importing keepout registers the Gymnasium environments ``keepout/Attacker-v0`` and
``keepout/Defender-v0`` (:mod:`keepout.task.gym_env`), so ``gymnasium.make`` finds them.
"""

__version__ = "0.1.0"

from keepout.kernel_cache import configure as _configure_kernel_cache

KERNEL_CACHE = _configure_kernel_cache()


def _register_gymnasium_envs() -> None:
    """Register by entry-point string: nothing heavy is imported until an env is made."""
    from gymnasium.envs.registration import register, registry

    for side in ("attacker", "defender"):
        env_id = f"keepout/{side.title()}-v0"
        if env_id not in registry:
            register(id=env_id, entry_point="keepout.task.gym_env:KeepoutGymEnv",
                     kwargs={"side": side})


_register_gymnasium_envs()
