"""CPU threads of torch and of the BLAS under it.

Debian's torch calls the system `libblas.so.3`, which `libopenblas0-pthread` provides. OpenBLAS
keeps its own thread pool (as many threads as cores) that `torch.set_num_threads` does not
control: with `--threads 1` every matrix product was still split over two OpenBLAS threads, which
wait for each other. On this shared 2-core machine that made a batched attention product take
~40 ms of CPU and ~450 ms of wall time instead of ~4 ms and ~12 ms (measured at load ~6), and
accounted for most of a training step. `set_threads` gives both the same count.
"""

import ctypes
from typing import Optional

import torch

_BLAS_NAMES = ("libblas.so.3", "libopenblas.so.0")


def _openblas() -> Optional[ctypes.CDLL]:
    for name in _BLAS_NAMES:
        try:
            lib = ctypes.CDLL(name)
        except OSError:
            continue
        if hasattr(lib, "openblas_set_num_threads"):
            return lib
    return None


def set_threads(n: int) -> int:
    """Sets torch's intra-op threads and OpenBLAS's threads to `n`; returns OpenBLAS's count
    afterwards (0 when the BLAS is not OpenBLAS)."""
    if n < 1:
        raise ValueError(f"--threads {n}: must be at least 1")
    torch.set_num_threads(n)
    lib = _openblas()
    if lib is None:
        return 0
    lib.openblas_set_num_threads(n)
    return int(lib.openblas_get_num_threads())
