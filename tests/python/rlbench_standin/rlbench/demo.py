"""Stand-in for rlbench.demo: a demonstration is a sequence of observations."""

from typing import Any, List


class Demo:
    """Holds `_observations` as RLBench's Demo does; pickle restores the attributes directly."""

    def __init__(self, observations: List[Any], random_seed: Any = None,
                 num_reset_attempts: Any = None) -> None:
        self._observations = observations
        self.random_seed = random_seed
        self.num_reset_attempts = num_reset_attempts

    def __len__(self) -> int:
        return len(self._observations)

    def __getitem__(self, i: int) -> Any:
        return self._observations[i]
