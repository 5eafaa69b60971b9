"""Fail on merge-conflict markers left in the tracked tree (`make lint` runs this).

Every tracked text file (git grep -I skips binaries: the recordings, the figures) is searched
for lines that start a conflict (seven '<' and a space), separate its sides (exactly seven
'='), or end it (seven '>' and a space). Each is printed as ``path:line: text``; the exit code
is 1 when there is one, 0 when there is none.

    python3 tools/conflict_markers.py [REPO]    (default: the repository of the current folder)

The markers are built from their characters so that this file holds none.
"""

import subprocess
import sys
from pathlib import Path

START, MIDDLE, END = "<" * 7 + " ", "=" * 7, ">" * 7 + " "
PATTERN = f"^({START}|{MIDDLE}$|{END})"


def conflict_markers(repo: Path) -> list[str]:
    """``path:line: text`` of every conflict-marker line in the tracked text files of ``repo``."""
    found = subprocess.run(
        ["git", "-C", str(repo), "grep", "-n", "-I", "-E", "--full-name", PATTERN],
        capture_output=True,
        text=True,
        check=False,
    )
    if found.returncode > 1:  # 1: nothing found; more: git failed (not a repository ...)
        raise RuntimeError(found.stderr.strip() or f"git grep exited {found.returncode}")
    return found.stdout.splitlines()


def main(argv: list[str]) -> int:
    repo = Path(argv[1]) if len(argv) > 1 else Path()
    try:
        lines = conflict_markers(repo)
    except RuntimeError as error:
        print(f"conflict_markers: error: {error}", file=sys.stderr)
        return 2
    for line in lines:
        path, number, text = line.split(":", 2)
        print(f"{path}:{number}: merge-conflict marker: {text}", file=sys.stderr)
    if lines:
        print(f"{len(lines)} merge-conflict marker line(s): resolve them", file=sys.stderr)
    return 1 if lines else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
