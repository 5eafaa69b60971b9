"""tools/conflict_markers.py (run by `make lint`) finds every kind of conflict marker in tracked
text files, and nothing in binaries, untracked files or lines that only look alike."""

import subprocess
import sys
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[2] / "tools" / "conflict_markers.py"
START, MIDDLE, END = "<" * 7, "=" * 7, ">" * 7


def check(repo: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, str(SCRIPT), str(repo)], capture_output=True, text=True, check=False
    )


@pytest.fixture
def repo(tmp_path: Path) -> Path:
    subprocess.run(["git", "init", "-q", str(tmp_path)], check=True)
    (tmp_path / "ok.md").write_text(f"a heading\n{'=' * 9}\n\n    {START} indented\n")
    subprocess.run(["git", "-C", str(tmp_path), "add", "."], check=True)
    return tmp_path


def add(repo: Path, name: str, data: bytes) -> None:
    (repo / name).write_bytes(data)
    subprocess.run(["git", "-C", str(repo), "add", name], check=True)


def test_a_clean_tree_passes(repo: Path) -> None:
    (repo / "untracked.txt").write_text(f"{START} HEAD\n")
    result = check(repo)
    assert result.returncode == 0, result.stderr


@pytest.mark.parametrize(
    ("line", "where"),
    [(f"{START} HEAD", 2), (MIDDLE, 2), (f"{END} branch", 2)],
)
def test_each_marker_fails_with_its_file_and_line(repo: Path, line: str, where: int) -> None:
    add(repo, "README.md", f"text\n{line}\nmore\n".encode())
    result = check(repo)
    assert result.returncode == 1
    assert result.stderr.splitlines()[0] == f"README.md:{where}: merge-conflict marker: {line}"


def test_a_whole_conflict_in_a_subfolder_is_every_line(repo: Path) -> None:
    (repo / "src").mkdir()
    add(repo, "src/a.py", f"x = 1\n{START} HEAD\ny = 1\n{MIDDLE}\ny = 2\n{END} red\n".encode())
    result = check(repo)
    assert result.returncode == 1
    assert [line.split(":")[:2] for line in result.stderr.splitlines()[:-1]] == [
        ["src/a.py", "2"],
        ["src/a.py", "4"],
        ["src/a.py", "6"],
    ]


def test_binaries_are_not_searched(repo: Path) -> None:
    add(repo, "figure.png", b"\x89PNG\x00\n" + f"{START} HEAD\n".encode())
    assert check(repo).returncode == 0


def test_this_repository_has_none() -> None:
    result = check(SCRIPT.parents[1])
    assert result.returncode == 0, result.stderr


def test_not_a_repository_is_an_error(tmp_path: Path) -> None:
    result = check(tmp_path)
    assert result.returncode == 2
    assert result.stderr.startswith("conflict_markers: error: ")
