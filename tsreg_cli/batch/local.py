"""Running pairs on local cores, each in a process of its own (`tsreg batch` without --scheduler).

A pair's process is forked from a fork server that has imported the pipeline once (start in
milliseconds, and no threads of the parent to inherit, which can deadlock a forked BLAS or
open3d). One process per pair means a killed process costs its own pair only, and is known as
lost (:class:`WorkerLostError`) rather than breaking a shared pool. The processes ignore Ctrl-C:
the batch stops them with SIGTERM, on which they remove their temporaries before exiting.
"""

import multiprocessing
import signal
import sys
import threading
from collections.abc import Callable, Iterator
from concurrent.futures import ThreadPoolExecutor
from contextlib import contextmanager
from multiprocessing.connection import Connection
from multiprocessing.context import BaseContext
from multiprocessing.process import BaseProcess
from typing import NamedTuple

from tsreg_cli.batch.execute import FutureLike, PairTask, Submit, WorkerLostError, describe_failure
from tsreg_cli.batch.jobs import PairJob
from tsreg_cli.errors import EXIT_TERMINATED, PipelineError, Terminated, raise_terminated
from tsreg_cli.models.run import RunSummary


class PairFailedError(PipelineError):
    """The pair's own error, as its process described it."""


def _context() -> BaseContext:
    if "forkserver" in multiprocessing.get_all_start_methods():
        context = multiprocessing.get_context("forkserver")
        context.set_forkserver_preload(["tsreg_cli.pipeline"])
        return context
    return multiprocessing.get_context("spawn")


def _child(task: PairTask, job: PairJob, send: Connection) -> None:
    """A pair's process: the summary or the error's line goes back through ``send``."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, raise_terminated)
    try:
        summary = task(job)
        signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGTERM})  # a finished pair reports
        send.send(("ok", summary))
    except Terminated:
        sys.exit(EXIT_TERMINATED)
    except BaseException as exc:
        send.send(("error", describe_failure(exc)))
    finally:
        send.close()


def _lost(process: BaseProcess) -> str:
    code = process.exitcode
    if code is not None and code < 0:
        name = signal.Signals(-code).name
        return f"its worker process was killed by {name} (out of memory, or stopped)"
    return f"its worker process ended with exit code {code} before it reported"


class _Processes:
    """The running pairs' processes, so that a stopped batch can end them."""

    def __init__(self) -> None:
        self.context = _context()
        self.running: set[BaseProcess] = set()
        self.lock = threading.Lock()
        self.stopping = False

    def run(self, task: PairTask, job: PairJob) -> RunSummary:
        receive, send = self.context.Pipe(duplex=False)
        process = self.context.Process(  # type: ignore[attr-defined]
            target=_child, args=(task, job, send), name=f"tsreg pair {job.name}"
        )
        with self.lock:
            if self.stopping:
                raise WorkerLostError("not started: the batch was stopped")
            process.start()
            self.running.add(process)
        send.close()
        try:
            message = receive.recv()
        except EOFError:
            message = None
        finally:
            receive.close()
            process.join()
            with self.lock:
                self.running.discard(process)
        if message is None:
            raise WorkerLostError(_lost(process))
        kind, value = message
        if kind == "ok":
            summary: RunSummary = value
            return summary
        raise PairFailedError(value)

    def stop(self) -> None:
        with self.lock:
            self.stopping = True
            for process in self.running:
                process.terminate()


class LocalPool(NamedTuple):
    submit: Submit
    stop: Callable[[], None]  # SIGTERM to the pairs running; no new pair starts


@contextmanager
def local_submitter(workers: int) -> Iterator[LocalPool]:
    """Run at most ``workers`` pairs at a time, each in its own process; on leaving, pairs
    still running are stopped and waited for."""
    processes = _Processes()
    pool = ThreadPoolExecutor(workers, thread_name_prefix="tsreg-pair")

    def submit(task: PairTask, job: PairJob) -> FutureLike:
        return pool.submit(processes.run, task, job)

    try:
        yield LocalPool(submit, processes.stop)
    finally:
        processes.stop()
        pool.shutdown(wait=True, cancel_futures=True)
