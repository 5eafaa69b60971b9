"""Stand-ins for `tsreg run`'s pair function that the batch tests submit to real executors.

A "recording" here is a small JSON file ``{"length": L, "stretch": S}``; the task reads both
recordings (a missing one raises, as extraction would), writes ``summary.json`` and returns it.
The Cartesian space fails when the recorded stretch is above 1%, the tangent space passes.
"""

import json

from tsreg_cli.batch.jobs import PairJob
from tsreg_cli.errors import InputFileError
from tsreg_cli.models.run import RunSummary, SpaceSummary
from tsreg_cli.pipeline import RunFolder


def _read(path: object) -> dict[str, float]:
    try:
        with open(str(path), encoding="utf-8") as fh:
            data: dict[str, float] = json.load(fh)
            return data
    except FileNotFoundError:
        raise InputFileError(f"{path}: no such file") from None


def fake_summary(job: PairJob, length: float, stretch: float) -> RunSummary:
    """What a run of ``job`` reports when its test rope demands ``stretch`` of a Cartesian plan."""
    spaces = [
        SpaceSummary(
            space=space,
            verdict="fail" if space == "cartesian" and stretch > 0.01 else "pass",
            max_stretch=stretch if space == "cartesian" else 0.0,
            max_compression=0.0,
            target_length_change=stretch if space == "cartesian" else 0.0,
            final_length_change=0.0,
            final_mean_distance=0.002,
            grasp_nodes=[{"right": 49}],
            violations=int(space == "cartesian" and stretch > 0.01),
            folder=space,
            programs=[],
        )
        for space in job.spaces
    ]
    return RunSummary(
        experiment=job.name,
        train=str(job.train[0].name),
        test=str(job.test.name),
        kind="rope",
        steps=1,
        object_length=length,
        spaces=spaces,
    )


def fake_run_pair(job: PairJob) -> RunSummary:
    for train in job.train:
        _read(train)
    test = _read(job.test)
    summary = fake_summary(job, float(test["length"]), float(test["stretch"]))
    RunFolder(job.out).save_summary(summary)
    return summary


def existing_recordings_pair(job: PairJob) -> RunSummary:
    """For real recordings: checks that they are there, and passes both spaces."""
    for recording in (*job.train, job.test):
        if not recording.exists():
            raise InputFileError(f"{recording}: no such recording")
    summary = fake_summary(job, 0.5, 0.0)
    RunFolder(job.out).save_summary(summary)
    return summary


def killed_pair(job: PairJob) -> RunSummary:
    """As fake_run_pair, but the process of pair ``flaky`` is killed (SIGKILL) the first time
    it runs, and that of pair ``doomed`` every time: what the OOM killer does."""
    import os
    import signal

    tried = job.out.parent / f".{job.name}.tried"
    if job.name == "doomed" or (job.name == "flaky" and not tried.exists()):
        tried.parent.mkdir(parents=True, exist_ok=True)
        tried.touch()
        os.kill(os.getpid(), signal.SIGKILL)
    return fake_run_pair(job)


DEADLINE_S = 600
"""How long a test waits for a pair's process to reach a state before it fails (a loaded machine
slows every step; nothing waits for a time to pass)."""


def stalled_pair(job: PairJob) -> RunSummary:
    """Pair ``quick`` runs at once (its process id in ``OUT/.quick.pid``); any other pair starts
    writing its folder and then waits for a signal, as a long extraction would (for
    :data:`DEADLINE_S` at most, should none come)."""
    import time

    from tsreg_cli.fileio import atomic_directory

    if job.name == "quick":
        import os

        job.out.parent.mkdir(parents=True, exist_ok=True)
        (job.out.parent / ".quick.pid").write_text(str(os.getpid()))
        return fake_run_pair(job)
    with atomic_directory(job.out) as tmp:
        (tmp / "half.json").write_text("{}")
        time.sleep(DEADLINE_S)
    raise AssertionError("not stopped")
