"""rvt2mini: a reduced-size re-implementation of RVT-2 (Goyal et al. 2024) for DeCoBench.

Trained from the atomic HDF5 datasets (docs/dataset.md) with PyTorch on the CPU and served over
the remote-policy protocol (docs/remote_policy.md). docs/neural_policy.md describes the design and
every departure from the published model.

  python3 -m rvt2mini.train --data DIR --out CKPT_DIR      (PYTHONPATH=scripts/python)
  python3 -m rvt2mini.serve --checkpoint CKPT_DIR/last.pt --port 8000
"""

import os
import sys

# dataset_reader.py and policy_server.py live next to this package (scripts/python/).
_PARENT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if _PARENT not in sys.path:
    sys.path.insert(0, _PARENT)
