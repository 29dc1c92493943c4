"""Stand-in for rlbench.backend.observation: a plain record of named fields."""

from typing import Any, Dict


class Observation:
    """Every field (gripper_pose, joint_velocities, misc, ...) is an attribute set by pickle.

    Like RLBench's class, the constructor needs arguments: pickle must restore instances without
    calling it, as it does for RLBench's own files.
    """

    def __init__(self, gripper_pose: Any, misc: Dict[str, Any], **fields: Any) -> None:
        self.gripper_pose = gripper_pose
        self.misc = misc
        self.__dict__.update(fields)
