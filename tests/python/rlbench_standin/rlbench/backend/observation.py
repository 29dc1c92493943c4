"""Stand-in for rlbench.backend.observation: a plain record of named fields."""

from typing import Any


class Observation:
    """Every field (gripper_pose, joint_velocities, misc, ...) is an attribute set by pickle."""

    def __init__(self, **fields: Any) -> None:
        self.__dict__.update(fields)
