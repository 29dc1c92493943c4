#!/usr/bin/python3
"""Checks that the rooms (src/<room>, include/decobench/<room>) include only rooms above them.

The order is the README's picture ("How the pieces fit"): every line of its first code block
that starts with `src/<room>` lists a room, top to bottom, and a room may include the headers of
the rooms listed before it, never of itself-later ones. An arrow the picture does not allow (an
upward or sideways include, or a room the picture does not list) fails with the file and line.

Usage: /usr/bin/python3 scripts/check_layering.py [--root REPO]
"""

from __future__ import annotations

import argparse
import pathlib
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]decobench/(\w+)/')
ROOM_LINE = re.compile(r"^src/(\w+)\b")


def rooms_in_order(readme: pathlib.Path) -> list[str]:
    """The rooms of the README's picture, top to bottom."""
    text = readme.read_text(encoding="utf-8")
    start = text.find("## How the pieces fit")
    if start < 0:
        raise SystemExit(f"{readme}: no '## How the pieces fit' section")
    block = text[start:].split("```")
    if len(block) < 3:
        raise SystemExit(f"{readme}: the 'How the pieces fit' section has no code block")
    rooms: list[str] = []
    for line in block[1].splitlines():
        match = ROOM_LINE.match(line)
        if match and match.group(1) not in rooms:
            rooms.append(match.group(1))
    if not rooms:
        raise SystemExit(f"{readme}: the picture lists no src/<room> lines")
    return rooms


def arrows(root: pathlib.Path) -> list[tuple[str, str, pathlib.Path, int]]:
    """Every include of another room: (from room, to room, file, line number)."""
    found = []
    for base in (root / "src", root / "include" / "decobench"):
        if not base.is_dir():
            continue
        for room_dir in sorted(p for p in base.iterdir() if p.is_dir()):
            for path in sorted(room_dir.rglob("*")):
                if path.suffix not in (".h", ".cc", ".in"):
                    continue
                lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
                for number, line in enumerate(lines, start=1):
                    match = INCLUDE.match(line)
                    if match and match.group(1) != room_dir.name:
                        found.append((room_dir.name, match.group(1), path, number))
    return found


def violations(root: pathlib.Path) -> list[str]:
    """One message per include the README's picture does not allow."""
    order = rooms_in_order(root / "README.md")
    rank = {room: i for i, room in enumerate(order)}
    messages = []
    for source, target, path, number in arrows(root):
        where = f"{path.relative_to(root)}:{number}"
        if source not in rank:
            messages.append(f"{where}: room '{source}' is not in the README's picture; add it "
                            "where it belongs in the list")
        elif target not in rank:
            messages.append(f"{where}: includes room '{target}', which the README's picture "
                            "does not list")
        elif rank[target] >= rank[source]:
            messages.append(f"{where}: room '{source}' includes '{target}', which the README's "
                            f"picture puts below it (order: {' > '.join(order)}); move the "
                            "shared type down into a room both can include")
    return messages


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", type=pathlib.Path,
                        default=pathlib.Path(__file__).resolve().parent.parent)
    args = parser.parse_args()
    problems = violations(args.root)
    for problem in problems:
        print(problem, file=sys.stderr)
    if problems:
        print(f"check_layering: {len(problems)} include(s) against the layering", file=sys.stderr)
        return 1
    order = rooms_in_order(args.root / "README.md")
    print(f"check_layering: {len(arrows(args.root))} includes between {len(order)} rooms, all "
          "downward")
    return 0


if __name__ == "__main__":
    sys.exit(main())
