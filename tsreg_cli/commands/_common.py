"""What every command shares: error mapping, signals, output guards and progress on stderr."""

import functools
import os
import signal
import sys
import threading
import traceback
import warnings
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any, ParamSpec, TypeVar

import typer

from tsreg_cli.errors import (
    EXIT_FAILED,
    EXIT_INTERRUPTED,
    Terminated,
    TsregError,
    raise_terminated,
)
from tsreg_cli.files.guard import Output, OutputKind, guarded

if TYPE_CHECKING:
    from pydantic import BaseModel

P = ParamSpec("P")
R = TypeVar("R")
M = TypeVar("M", bound="BaseModel")

ProgressCallback = Callable[[int, int], None]
"""Called as ``progress(done, total)`` by long-running core functions."""

OUTPUT_OPTIONS = {"out": "--out", "plot": "--plot"}
"""Command parameters that name outputs; every other path parameter is an input."""

# exits and usage errors the command line itself reports (Typer's own, and its Click's)
_PASSED_ON: tuple[type[BaseException], ...] = (
    typer.Exit,
    typer.Abort,
    SystemExit,
    GeneratorExit,
    *(c for c in typer.BadParameter.__mro__ if c.__name__ == "ClickException"),
)


def _paths(value: object) -> list[Path]:
    if isinstance(value, Path):
        return [value]
    if isinstance(value, list | tuple):
        return [v for v in value if isinstance(v, Path)]
    return []


def command_files(
    kwargs: Mapping[str, Any], out: OutputKind, recordings: tuple[str, ...]
) -> tuple[list[Output], list[Path], list[Path]]:
    """A command's outputs, inputs and recordings, from the values it was called with."""
    outputs = [
        Output(value, out if name == "out" else "file", option)
        for name, option in OUTPUT_OPTIONS.items()
        if isinstance(value := kwargs.get(name), Path)
    ]
    inputs = [p for name, v in kwargs.items() if name not in OUTPUT_OPTIONS for p in _paths(v)]
    return outputs, inputs, [p for name in recordings for p in _paths(kwargs.get(name))]


@contextmanager
def sigterm_raises() -> Iterator[None]:
    """SIGTERM raises :class:`Terminated` in the block, so temporaries are removed on the way."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGTERM, raise_terminated)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, signal.SIG_DFL if previous is None else previous)


@contextmanager
def one_line_warnings(command: str) -> Iterator[None]:
    """A warning is one ``tsreg COMMAND: warning: ...`` line, not Python's two."""

    def show(message: Warning | str, *args: object, **kwargs: object) -> None:
        typer.echo(f"tsreg {command}: warning: {message}", err=True)

    with warnings.catch_warnings():
        warnings.showwarning = show
        yield


def failure_lines(exc: BaseException) -> tuple[list[str], int]:
    """What an exception that ended a command prints (one line per problem) and its exit code
    (the rule: :data:`tsreg_cli.errors.EXIT_CODES`; a tsreg error's class carries its code)."""
    if isinstance(exc, TsregError):
        return str(exc).splitlines() or [type(exc).__name__], exc.exit_code
    if isinstance(exc, KeyboardInterrupt):
        return ["interrupted"], EXIT_INTERRUPTED
    if isinstance(exc, Terminated):
        return ["terminated (SIGTERM)"], Terminated.exit_code
    if isinstance(exc, MemoryError):
        return ["out of memory"], EXIT_FAILED
    if isinstance(exc, OSError) and exc.filename:
        return [f"{exc.filename}: {exc.strerror or exc}"], EXIT_FAILED
    if os.environ.get("TSREG_DEBUG") == "1":
        traceback.print_exception(exc, file=sys.stderr)
    hint = "" if os.environ.get("TSREG_DEBUG") == "1" else "; TSREG_DEBUG=1 shows the traceback"
    text = " / ".join(line.strip() for line in str(exc).splitlines() if line.strip())
    return [f"internal error: {type(exc).__name__}: {text} (please report{hint})"], EXIT_FAILED


def reports_errors(
    command: str, *, out: OutputKind = "file", recordings: tuple[str, ...] = ()
) -> Callable[[Callable[P, R]], Callable[P, R]]:
    """Run a command with its outputs guarded, and every failure as ``tsreg COMMAND: error:``
    lines and the exit code of :data:`tsreg_cli.errors.EXIT_CODES` (2: what it was given
    cannot be used; 1: the work failed; 130 / 143: interrupted / terminated).

    out : what ``--out`` is: a file, a folder replaced whole, or a collection written into.
    recordings : parameters naming recordings, inside which nothing may be written.
    """

    def decorate(fn: Callable[P, R]) -> Callable[P, R]:
        @functools.wraps(fn)
        def wrapper(*args: P.args, **kwargs: P.kwargs) -> R:
            try:
                with (
                    sigterm_raises(),
                    one_line_warnings(command),
                    guarded(*command_files(kwargs, out, recordings)),
                ):
                    return fn(*args, **kwargs)
            except _PASSED_ON:
                raise
            except BaseException as exc:
                lines, code = failure_lines(exc)
                for line in lines:
                    typer.echo(f"tsreg {command}: error: {line}", err=True)
                raise typer.Exit(code) from None

        return wrapper

    return decorate


def option_model(model: type[M], **values: object) -> M:
    """``model`` from command-line values; each bad value is one line naming its option (exit
    2), e.g. ``--index-scale: Input should be less than or equal to 1000000``."""
    from pydantic import ValidationError

    from tsreg_cli.errors import UsageError

    try:
        return model(**values)
    except ValidationError as err:
        raise UsageError(
            "\n".join(
                f"--{'-'.join(str(p) for p in e['loc']).replace('_', '-')}: {e['msg']}"
                for e in err.errors(include_url=False)
            )
        ) from None


def info(message: str) -> None:
    """A line of what the command did, on stderr (stdout stays free for data)."""
    typer.echo(message, err=True)


PLAIN_PROGRESS_EVERY_S = 10.0
"""Without a terminal (a Makefile, a batch log) progress is a plain line this often, at most."""


class PlainProgress:
    """The core's callback for a log: ``description: done/total (elapsed)`` on stderr, no more
    often than ``every`` seconds; a job shorter than that prints nothing."""

    def __init__(
        self, description: str, clock: Callable[[], float], every: float = PLAIN_PROGRESS_EVERY_S
    ) -> None:
        self._description, self._clock, self._every = description, clock, every
        self._start = self._last = clock()

    def __call__(self, done: int, total: int) -> None:
        now = self._clock()
        if now - self._last >= self._every:
            self._last = now
            typer.echo(f"{self._description}: {done}/{total} ({now - self._start:.0f} s)", err=True)


@contextmanager
def progress_bar(description: str, total: int) -> Iterator[ProgressCallback]:
    """A progress bar on stderr when it is a terminal, else a plain line every 10 s (see
    :class:`PlainProgress`); yields the core's callback."""
    if not sys.stderr.isatty():
        import time

        yield PlainProgress(description, time.monotonic)
        return
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeRemainingColumn

    with Progress(
        "[progress.description]{task.description}",
        BarColumn(),
        MofNCompleteColumn(),
        TimeRemainingColumn(),
        console=Console(stderr=True),
        transient=True,
    ) as bar:
        task = bar.add_task(description, total=total)

        def update(done: int, total: int) -> None:
            bar.update(task, completed=done, total=total)

        yield update
