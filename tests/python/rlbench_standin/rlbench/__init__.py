"""A minimal stand-in for RLBench's package: only the two classes its dataset pickles name.

tests/python/test_rlbench_export.py puts tests/python/rlbench_standin first on sys.path so that
the exported low_dim_obs.pkl files unpickle as RLBench-based training code would see them,
without RLBench, PyRep or CoppeliaSim installed.
"""
