#!/usr/bin/env python3
"""Print the README's set-up commands, one a line: the lines of its first ```bash block.

CI runs exactly these, in order, in one fresh virtual environment (.ci/run), so that a README change
that breaks the sequence a new user types turns CI red. Exits 2, saying why, unless the block holds
exactly two commands.
"""

import sys
from pathlib import Path


def setup_commands(readme: str) -> list[str]:
    """The non-empty lines of the first fenced ``bash`` block of ``readme`` (the README's text)."""
    lines = readme.splitlines()
    try:
        start = lines.index("```bash") + 1
        end = lines.index("```", start)
    except ValueError:
        return []
    return [line.strip() for line in lines[start:end] if line.strip()]


def main() -> int:
    path = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parent.parent / "README.md"
    commands = setup_commands(path.read_text(encoding="utf-8"))
    if len(commands) != 2:
        print(f"{path}: the first ```bash block must hold the two set-up commands; found {commands!r}",
              file=sys.stderr)
        return 2
    print("\n".join(commands))
    return 0


if __name__ == "__main__":
    sys.exit(main())
