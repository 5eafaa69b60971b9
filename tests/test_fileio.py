"""Atomic writes: nothing half-written, ordinary permissions, directories replaced whole."""

import os
import stat
from pathlib import Path

import pytest

from tsreg_cli.errors import InputFileError
from tsreg_cli.fileio import atomic_directory, load_model, write_text
from tsreg_cli.models import NodeSet


def test_written_files_follow_the_umask(tmp_path: Path) -> None:
    old = os.umask(0o022)
    try:
        write_text(tmp_path / "a.json", "{}\n")
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "a.json").stat().st_mode) == 0o644
    assert [p.name for p in tmp_path.iterdir()] == ["a.json"]


def test_a_failed_directory_write_leaves_nothing(tmp_path: Path) -> None:
    out = tmp_path / "out"
    with pytest.raises(RuntimeError), atomic_directory(out) as tmp:
        write_text(tmp / "half.json", "{}")
        raise RuntimeError("stage failed")
    assert not out.exists()
    assert list(tmp_path.iterdir()) == []


def test_yaml_files_validate_like_json(tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text("nodes: [[0, 0, 0], [1, 0, 0], [2, 0, 0]]\npinned: [5]\n")
    with pytest.raises(
        InputFileError, match=r"s\.yaml: \(top level\): Value error, pinned indices \[5\]"
    ):
        load_model(path, NodeSet)


def test_a_file_of_another_kind_is_named(tmp_path: Path) -> None:
    from tsreg_cli.fileio import save_model
    from tsreg_cli.models import Warp

    path = tmp_path / "state.json"
    save_model(path, NodeSet(nodes=[(0, 0, 0), (1, 0, 0), (2, 0, 0)]))
    with pytest.raises(InputFileError, match=r"this is a NodeSet file; expected a Warp"):
        load_model(path, Warp)


def test_an_empty_object_is_not_called_a_file_of_another_kind(tmp_path: Path) -> None:
    """`{}` validates as a Cell (every field has a default); a report that is `{}` is not a
    Cell file, only a PlaybackReport missing its fields."""
    from tsreg_cli.models import PlaybackReport

    path = tmp_path / "report.json"
    path.write_text("{}")
    with pytest.raises(InputFileError) as raised:
        load_model(path, PlaybackReport)
    lines = str(raised.value).splitlines()
    assert lines[0] == f"{path}: verdict: Field required"
    assert not [line for line in lines if "this is a" in line]


def test_writing_onto_a_directory_names_it(tmp_path: Path) -> None:
    from tsreg_cli.errors import OutputFileError

    (tmp_path / "out").mkdir()
    with pytest.raises(OutputFileError, match=r"out: cannot write: is a directory"):
        write_text(tmp_path / "out", "x")
    assert [p.name for p in tmp_path.iterdir()] == ["out"]


def _dead_pid() -> int:
    import subprocess
    import sys

    child = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], check=True,
                           capture_output=True, text=True)  # fmt: skip
    return int(child.stdout)


def test_only_temporaries_of_dead_owners_are_removed(tmp_path: Path) -> None:
    from tsreg_cli.files.names import remove_stale

    dest = tmp_path / "out"
    dead, alive = _dead_pid(), os.getpid()
    (tmp_path / f".out.{dead}.0123abcd.tmp").mkdir()
    (tmp_path / f".out.{dead}.0123abcd.tmp" / "half.json").write_text("{")
    (tmp_path / f".out.{alive}.89abcdef.tmp").write_text("being written")
    (tmp_path / f".outer.{dead}.0123abcd.tmp").write_text("another output's")
    removed = remove_stale(dest)
    assert [p.name for p in removed] == [f".out.{dead}.0123abcd.tmp"]
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        f".out.{alive}.89abcdef.tmp",
        f".outer.{dead}.0123abcd.tmp",
    ]


def test_a_folder_set_aside_by_a_killed_replacement_is_put_back(tmp_path: Path) -> None:
    from tsreg_cli.files.names import remove_stale

    aside = tmp_path / f".out.{_dead_pid()}.0123abcd.old"
    aside.mkdir()
    (aside / "summary.json").write_text("{}")
    remove_stale(tmp_path / "out")
    assert [p.name for p in tmp_path.iterdir()] == ["out"]
    assert (tmp_path / "out" / "summary.json").read_text() == "{}"


@pytest.mark.parametrize("exchange", [True, False])
def test_a_folder_is_replaced_whole(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, exchange: bool
) -> None:
    """With renameat2's exchange, and with the two-rename fallback where it is missing."""
    from tsreg_cli.files import install

    if not exchange:
        monkeypatch.setattr(install, "_EXCHANGE", None)
    out = tmp_path / "out"
    with atomic_directory(out) as tmp:
        write_text(tmp / "a.json", "1")
        write_text(tmp / "sub" / "b.json", "1")
    with atomic_directory(out) as tmp:
        write_text(tmp / "a.json", "2")
    assert sorted(str(p.relative_to(out)) for p in out.rglob("*")) == [".tsreg-output", "a.json"]
    assert (out / "a.json").read_text() == "2"
    assert [p.name for p in tmp_path.iterdir()] == ["out"]


def test_locks_are_reentrant_in_a_process_and_exclusive_between_processes(tmp_path: Path) -> None:
    import subprocess
    import sys

    from tsreg_cli.files.locks import output_lock

    probe = (
        "import sys; from pathlib import Path; from tsreg_cli.files.locks import output_lock\n"
        "try:\n    with output_lock(Path(sys.argv[1])): print('locked')\n"
        "except Exception as exc: print(exc)"
    )
    dest = tmp_path / "out.json"
    with output_lock(dest), output_lock(dest):
        other = subprocess.run([sys.executable, "-c", probe, str(dest)], capture_output=True,
                               text=True, check=True)  # fmt: skip
        assert other.stdout.strip() == (
            f"{dest}: another tsreg command (process {os.getpid()}) is writing it; wait for it "
            "to finish or give another --out"
        )
        assert (tmp_path / ".out.json.lock").is_file()
    assert list(tmp_path.iterdir()) == []
    again = subprocess.run([sys.executable, "-c", probe, str(dest)], capture_output=True,
                           text=True, check=True)  # fmt: skip
    assert again.stdout.strip() == "locked"


def test_a_long_name_gets_a_short_hashed_temporary(tmp_path: Path) -> None:
    from tsreg_cli.files.names import lock_path, temporary

    dest = tmp_path / ("n" * 250)
    for sibling in (temporary(dest), lock_path(dest)):
        assert len(sibling.name) <= 255 and sibling.parent == tmp_path
    write_text(dest, "x")
    assert [p.name for p in tmp_path.iterdir()] == [dest.name]


def test_yaml_integers_are_bounded_and_plain_yaml_still_reads(tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text(f"stamp_ns: {'9' * 31}\nnodes: [[0, 0, 0], [1, 0, 0], [2, 0, 0]]\n")
    with pytest.raises(InputFileError, match=r"s\.yaml: not valid YAML: an integer of 31 digits"):
        load_model(path, NodeSet)
    path.write_text("stamp_ns: 1_000\nnodes: [[0, 0, 0], [1.5e-1, 0, 0], [2, 0, .5e1]]\n")
    state = load_model(path, NodeSet)
    assert state.stamp_ns == 1000 and state.nodes[1][0] == 0.15 and state.nodes[2][2] == 5.0
