"""Stand-in for rlbench.backend."""
