"""benchmarks/results.py: the header every results page starts with, the atomic write, the load
judgement that makes a goal verdict "loaded: verdict not valid", and the pinning that sets
tsreg's E-step pool."""

import os
import re
import subprocess
from pathlib import Path

import pytest

from benchmarks import results
from benchmarks.results import GENERATED, RESULTS, Page, Reading, Window, verdict
from tsreg_cli.cpd.em import available_cores


def reading(others: float, clock: float, busy: float, own: float) -> Reading:
    return Reading(average=(9.0, 9.0, 9.0), others=others, clock=clock, busy=busy, own=own)


def test_other_work_at_the_start_at_the_end_or_in_between_makes_a_window_loaded() -> None:
    idle = Window(reading(0.0, 0.0, 100.0, 1.0), reading(0.4, 10.0, 120.0, 20.0), cores=2)
    assert idle.others_busy == pytest.approx(0.1)  # 20 s busy, 19 s of it ours, over 10 s
    assert idle.loaded() == ""  # the load average (ours included) is not what is judged
    started = Window(reading(1.5, 0.0, 100.0, 1.0), reading(0.0, 10.0, 120.0, 20.0), cores=2)
    assert started.loaded() == "1.5 other runnable tasks at the start"
    shared = Window(reading(0.0, 0.0, 100.0, 1.0), reading(0.0, 10.0, 130.0, 11.0), cores=2)
    assert shared.loaded() == "other processes kept 2.0 cores busy"


def test_a_verdict_measured_loaded_is_not_valid_and_says_what_was_measured() -> None:
    idle = Window(reading(0.0, 0.0, 0.0, 0.0), reading(0.0, 1.0, 0.0, 0.0), cores=2)
    busy = Window(reading(3.0, 0.0, 0.0, 0.0), reading(0.0, 1.0, 0.0, 0.0), cores=2)
    assert verdict(True, idle) == "met"
    assert verdict(False, [idle, idle]) == "NOT met"
    assert verdict(True, [idle, busy]) == (
        "loaded: verdict not valid (met as measured; 3.0 other runnable tasks at the start)"
    )


def test_pinning_sets_the_e_step_pool_and_is_undone() -> None:
    before = os.sched_getaffinity(0)
    with results.pinned(1) as cores:
        assert len(cores) == 1 and os.sched_getaffinity(0) == set(cores)
        assert available_cores() == 1
    assert os.sched_getaffinity(0) == before
    with pytest.raises(ValueError, match="available"), results.pinned(len(before) + 1):
        pass


def test_a_page_starts_with_who_wrote_it_and_is_written_whole(tmp_path: Path) -> None:
    out = tmp_path / "page.md"
    out.write_text("old")
    Page("make bench", "Results: x").write(out, "body\n")
    text = out.read_text()
    lines = text.splitlines()
    assert lines[0] == GENERATED.format(command="make bench")
    assert lines[2] == "# Results: x" and lines[-1] == "body"
    fields = dict(re.findall(r"^\| ([a-z ]+) \| (.+) \|$", text, flags=re.M))
    assert fields["written by"] == "`make bench`"
    assert re.fullmatch(r"`([0-9a-f]{40}(\+dirty)?|unknown.*)`", fields["commit"])
    assert f"{os.cpu_count()} cores" in fields["machine"] and "numpy" in fields["machine"]
    assert fields["load"].startswith("at the start load average")
    assert [p.name for p in tmp_path.iterdir()] == ["page.md"]


def test_a_failed_write_leaves_the_old_page_and_no_temporary_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    out = tmp_path / "page.md"
    out.write_text("old")

    def refuse(src: str, dst: Path) -> None:
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", refuse)
    with pytest.raises(OSError, match="disk full"):
        results.atomic_write(out, "new")
    assert out.read_text() == "old" and [p.name for p in tmp_path.iterdir()] == ["page.md"]


def test_the_commit_is_marked_dirty_when_a_tracked_file_but_a_page_changed(tmp_path: Path) -> None:
    def git(*args: str) -> str:
        done = subprocess.run(
            ["git", "-c", "user.name=t", "-c", "user.email=t@t", *args],
            cwd=tmp_path,
            capture_output=True,
            text=True,
            check=True,
        )
        return done.stdout.strip()

    git("init", "-q")
    (tmp_path / "f").write_text("a")
    git("add", "f")
    git("commit", "-q", "-m", "x")
    head = git("rev-parse", "HEAD")
    (tmp_path / "untracked").write_text("u")
    assert results.commit(tmp_path) == head
    (tmp_path / "docs" / "results").mkdir(parents=True)
    (tmp_path / "docs" / "results" / "page.md").write_text("a")
    git("add", "docs")
    git("commit", "-q", "-m", "page")
    head = git("rev-parse", "HEAD")
    (tmp_path / "docs" / "results" / "page.md").write_text("rewritten by its script")
    assert results.commit(tmp_path) == head
    (tmp_path / "f").write_text("b")
    assert results.commit(tmp_path) == head + "+dirty"


WRITERS = {
    "experiments.md": {"make experiments"},
    "fold.md": {"make fold", "make experiments"},
    "extraction.md": {"python benchmarks/extract_accuracy.py"},
    "benchmarks.md": {"make bench"},  # the whole set: not a --only part of it
}


@pytest.mark.parametrize("name", sorted(WRITERS))
def test_every_committed_page_was_written_whole_by_its_command(name: str) -> None:
    lines = (RESULTS / name).read_text(encoding="utf-8").splitlines()
    written = re.fullmatch(GENERATED.format(command="(.+)"), lines[0])
    assert written is not None and written.group(1) in WRITERS[name]
    assert any(re.fullmatch(r"\| commit \| `[0-9a-f]{40}(\+dirty)?` \|", line) for line in lines)
