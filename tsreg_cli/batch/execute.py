"""Submitting jobs and collecting one outcome per pair; a failure is recorded, not raised.

``submit`` is anything shaped like ``concurrent.futures.Executor.submit`` or
``dask.distributed.Client.submit``: it takes the task and a job and returns a future whose
``result()`` gives the task's value or raises its exception. A pair whose worker process was
lost (:class:`WorkerLostError`: killed, out of memory) is submitted once more; Ctrl-C or SIGTERM
stops the collection, and the pairs that finished keep their outcomes.
"""

import functools
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import NamedTuple, Protocol

from tsreg_cli.batch.jobs import PairJob
from tsreg_cli.errors import PipelineError, PlaybackFailedError, Terminated, TsregError
from tsreg_cli.models.run import RunSummary

PairTask = Callable[[PairJob], RunSummary]

RETRIES_AFTER_LOSS = 1
"""How many more times a pair whose worker process was lost is run."""


class FutureLike(Protocol):
    def result(self) -> RunSummary: ...

    def done(self) -> bool: ...


Submit = Callable[[PairTask, PairJob], FutureLike]


class WorkerLostError(PipelineError):
    """The process running a pair ended without a result (killed by a signal, out of memory)."""


class PairOutcome(NamedTuple):
    job: PairJob
    summary: RunSummary | None  # None when the pair failed or did not run
    error: str  # one line, empty when the pair ran
    interrupted: bool = False  # the batch was stopped before this pair finished


class BatchRun(NamedTuple):
    outcomes: list[PairOutcome]  # one per job, in job order
    stopped: type[BaseException] | None  # KeyboardInterrupt or Terminated, if the run was stopped


def describe_failure(exc: BaseException) -> str:
    """One line: a tsreg error's own message, anything else prefixed by its type."""
    text = " / ".join(line.strip() for line in str(exc).splitlines() if line.strip())
    if isinstance(exc, TsregError):
        return text or type(exc).__name__
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


def _collect(job: PairJob, future: FutureLike, resubmit: Callable[[], FutureLike]) -> PairOutcome:
    losses = 0
    while True:
        try:
            return PairOutcome(job, future.result(), "")
        except WorkerLostError as exc:
            losses += 1
            if losses > RETRIES_AFTER_LOSS:
                return PairOutcome(job, None, f"{exc}; {losses} times, not run again")
            future = resubmit()
        except Exception as exc:  # a pair's failure must not stop the others
            return PairOutcome(job, None, describe_failure(exc))


def _when_stopped(job: PairJob, future: FutureLike, settle: bool) -> PairOutcome:
    """A pair's outcome once the batch was stopped: its result if it has one (``settle``: wait
    for it, its process being stopped), else not run."""
    if settle or future.done():
        try:
            return PairOutcome(job, future.result(), "")
        except WorkerLostError:
            pass
        except Exception as exc:
            return PairOutcome(job, None, describe_failure(exc))
    return PairOutcome(job, None, "not finished: the batch was interrupted", interrupted=True)


def run_batch(
    jobs: Sequence[PairJob],
    submit: Submit,
    task: PairTask,
    progress: Callable[[int, int], None] = lambda done, total: None,
    stop: Callable[[], None] | None = None,
) -> BatchRun:
    """Submit every job at once, then collect the outcomes in job order.

    stop : ends the pairs still running when the batch is interrupted, after which their
        futures settle at once (a pair that had finished keeps its result).
    """
    futures = [submit(task, job) for job in jobs]
    outcomes: list[PairOutcome] = []
    try:
        for job, future in zip(jobs, futures, strict=True):
            outcomes.append(_collect(job, future, functools.partial(submit, task, job)))
            progress(len(outcomes), len(jobs))
    except (KeyboardInterrupt, Terminated) as interrupt:
        if stop is not None:
            stop()
        rest = zip(jobs[len(outcomes) :], futures[len(outcomes) :], strict=True)
        outcomes += [_when_stopped(job, future, stop is not None) for job, future in rest]
        return BatchRun(outcomes, type(interrupt))
    return BatchRun(outcomes, None)


def batch_failure(outcomes: Sequence[PairOutcome], table: Path) -> TsregError | None:
    """What failed in a batch that ran to its end, as the error `tsreg batch` ends with (exit 1,
    one line per kind: pairs that failed, pairs with a space whose playback failed), or None.

    A pair's failure, whatever its cause (its own recordings included), is the batch's failure,
    not its input's: the other pairs ran and the tables are written.
    """
    failed = sum(o.summary is None for o in outcomes)
    failing = [
        o.job.name
        for o in outcomes
        if o.summary is not None and any(s.verdict == "fail" for s in o.summary.spaces)
    ]
    problems = []
    if failed:
        problems.append(f"{failed} of {len(outcomes)} pair(s) failed (see {table})")
    if failing:
        problems.append(
            f"{len(failing)} of {len(outcomes)} pair(s) have a space whose playback failed: "
            f"{', '.join(failing)} (see {table})"
        )
    if not problems:
        return None
    return (PipelineError if failed else PlaybackFailedError)("\n".join(problems))
