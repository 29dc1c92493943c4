"""Size of an exported RLBench episode against what RLBench itself would write for the same frames.

RLBench's tools/dataset_generator.py saves every image with PIL's PNG encoder at its defaults
(Image.fromarray(...).save(path): zlib level 6) and pickles the Demo with Python's pickle. This
script decodes every PNG of one exported episode folder, re-encodes it that way, re-pickles
low_dim_obs.pkl with Python's pickle (through the stand-in classes of tests/python), and prints
both totals.

  /usr/bin/python3 scripts/python/rlbench_export_size.py OUT/<task>/variation0/episodes/episode0
"""

import io
import os
import pickle
import sys
from typing import Tuple

from PIL import Image

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tests", "python", "rlbench_standin"))


def episode_sizes(episode: str) -> Tuple[int, int, int]:
    """(bytes as exported, bytes RLBench's PIL + pickle would write, number of PNGs)."""
    ours = theirs = pngs = 0
    for root, _, files in os.walk(episode):
        for name in files:
            path = os.path.join(root, name)
            size = os.path.getsize(path)
            ours += size
            if name.endswith(".png"):
                buffer = io.BytesIO()
                Image.open(path).save(buffer, format="PNG")
                theirs += buffer.tell()
                pngs += 1
            elif name == "low_dim_obs.pkl":
                with open(path, "rb") as f:
                    theirs += len(pickle.dumps(pickle.load(f)))
            else:
                theirs += size
    return ours, theirs, pngs


def main() -> None:
    if len(sys.argv) != 2:
        sys.exit("usage: rlbench_export_size.py EPISODE_FOLDER")
    ours, theirs, pngs = episode_sizes(sys.argv[1])
    print("episode %s: %d PNGs; exported %.2f MB, RLBench (PIL defaults, pickle) %.2f MB, "
          "ratio %.2f" % (sys.argv[1], pngs, ours / 1e6, theirs / 1e6, ours / theirs))


if __name__ == "__main__":
    main()
