"""A camera that misses one robot in every frame: for tests of what the views and
observations do with a robot its tracker has never seen."""

import numpy as np


def hide_from_camera(world, name: str) -> None:
    """Wrap ``world.step_frame`` so that every observation misses ``name`` (NaN pose)."""
    step_frame, hidden = world.step_frame, world.robot_names.index(name)

    def occluded(commands=None):
        observations = step_frame(commands)
        for observation in observations:
            observation.poses[hidden] = np.nan  # the camera misses the robot
        return observations

    world.step_frame = occluded
