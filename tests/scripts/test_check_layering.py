"""Tests of scripts/check_layering.py on small trees it must accept and refuse."""

from __future__ import annotations

import pathlib
import subprocess
import sys
import tempfile
import unittest

SCRIPT = pathlib.Path(__file__).resolve().parents[2] / "scripts" / "check_layering.py"

README = """# x

## How the pieces fit

```
src/low      the bottom room
src/high     built on low
```
"""


def make_tree(root: pathlib.Path, files: dict[str, str]) -> None:
    (root / "README.md").write_text(README, encoding="utf-8")
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")


def run(root: pathlib.Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(SCRIPT), "--root", str(root)],
                          capture_output=True, text=True, check=False)


class CheckLayeringTest(unittest.TestCase):
    def test_downward_includes_pass(self) -> None:
        with tempfile.TemporaryDirectory() as tmp:
            root = pathlib.Path(tmp)
            make_tree(root, {"src/high/a.cc": "#include <decobench/low/b.h>\n",
                             "include/decobench/low/b.h": "#include <decobench/low/c.h>\n"})
            result = run(root)
            self.assertEqual(result.returncode, 0, result.stderr)
            self.assertIn("1 includes between 2 rooms", result.stdout)

    def test_upward_include_fails_with_file_and_line(self) -> None:
        with tempfile.TemporaryDirectory() as tmp:
            root = pathlib.Path(tmp)
            make_tree(root, {"include/decobench/low/b.h": "// doc\n#include <decobench/high/a.h>\n"})
            result = run(root)
            self.assertEqual(result.returncode, 1)
            self.assertIn("include/decobench/low/b.h:2: room 'low' includes 'high'", result.stderr)

    def test_unlisted_rooms_fail(self) -> None:
        with tempfile.TemporaryDirectory() as tmp:
            root = pathlib.Path(tmp)
            make_tree(root, {"src/high/a.cc": '#include "decobench/new_room/x.h"\n',
                             "src/other/b.cc": "#include <decobench/low/b.h>\n"})
            result = run(root)
            self.assertEqual(result.returncode, 1)
            self.assertIn("includes room 'new_room'", result.stderr)
            self.assertIn("room 'other' is not in the README's picture", result.stderr)

    def test_the_repository_itself_is_layered(self) -> None:
        result = run(SCRIPT.parent.parent)
        self.assertEqual(result.returncode, 0, result.stderr)


if __name__ == "__main__":
    unittest.main()
