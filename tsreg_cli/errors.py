"""One exception root for tsreg, with a subclass per stage, and the one rule for exit codes.

The command layer maps every :class:`TsregError` to one line per problem on stderr and the exit
code its class carries; anything else is a bug, reported as one "internal error" line (with
the traceback when TSREG_DEBUG=1). No command decides an exit code itself: it raises the error
whose class states what happened, and :data:`EXIT_CODES` says what each code means.
"""

from typing import Final

EXIT_OK: Final = 0
EXIT_FAILED: Final = 1
EXIT_INPUT: Final = 2
EXIT_INTERRUPTED: Final = 130  # 128 + SIGINT
EXIT_TERMINATED: Final = 143  # 128 + SIGTERM, as a shell reports a process the signal ended

EXIT_CODES: Final[dict[int, str]] = {
    EXIT_OK: (
        "everything asked for was done, and every playback it ran passed (`summarize`, `report` "
        "and `export` describe verdicts; a failed one is no failure of theirs)"
    ),
    EXIT_FAILED: (
        "the work ran and failed: a stage failed; a playback failed, or any space of any pair "
        "of `run` or `batch` failed (their run folders, summaries and tables are still written "
        "whole); a pair of a batch failed, whatever its cause; an output cannot be written; or "
        "an internal error (please report it)"
    ),
    EXIT_INPUT: (
        "nothing was written, because what the command was given cannot be used: an input (a JSON "
        "or YAML file, a recording, a plan's programs, a run folder) is missing, unreadable, "
        "malformed or does not validate, inputs do not belong together, an option's value is "
        "invalid or options conflict, or an output would overwrite an input"
    ),
    EXIT_INTERRUPTED: "interrupted (Ctrl-C, SIGINT); temporaries are removed, nothing half-written",
    EXIT_TERMINATED: "terminated (SIGTERM); temporaries are removed, nothing half-written",
}
"""The exit-code rule, one line per code: what `tsreg --help` shows and the documentation says."""


def exit_code_lines() -> list[str]:
    """:data:`EXIT_CODES` as text, one ``CODE  meaning`` line per code."""
    return [f"{code:<3}  {meaning}" for code, meaning in EXIT_CODES.items()]


class TsregError(Exception):
    """Root of every error tsreg reports to its user: by default the work failed (exit 1)."""

    exit_code: int = EXIT_FAILED


class InputError(TsregError):
    """What the command was given cannot be used; nothing is written (exit 2)."""

    exit_code = EXIT_INPUT


class InputFileError(InputError):
    """A file given to a command is missing, unreadable or does not validate."""


class UsageError(InputError):
    """Command-line values that are invalid or do not fit together (or with the inputs), or an
    output that would overwrite an input."""


class OutputFileError(TsregError):
    """An output file or folder cannot be written."""


class CpdError(TsregError):
    """Coherent Point Drift was given point sets it cannot register."""


class TangentError(TsregError):
    """Nodes cannot be turned into (or back from) the tangent representation."""


class RegistrationError(TsregError):
    """The register stage failed."""


class WarpError(TsregError):
    """The warp stage failed."""


class ExtractError(TsregError):
    """A recording cannot be turned into nodes and key frames (the extract stage failed)."""


class RecordingError(InputFileError, ExtractError):
    """A recording is missing, unreadable or malformed: it is not a recording, its messages do
    not decode, a topic, camera info, transform or marker it must hold is missing or wrong, or
    it does not hold what its role (training, test) or its extract config needs."""


class SampleError(TsregError):
    """The sample-recording generator failed."""


class PlanError(TsregError):
    """Robot programs cannot (or must not) be written."""


class SimulateError(TsregError):
    """Programs cannot be played back."""


class PlaybackFailedError(TsregError):
    """A playback's verdict is fail (`simulate`, any space of `run`, any pair of `batch`); the
    outputs are written whole, and they say why."""


class PipelineError(TsregError):
    """The run, batch, report or export commands failed."""


def prefixed(exc: TsregError, where: str) -> TsregError:
    """``exc`` with ``where: `` before its message, of its own class (so of its exit code)."""
    copy = type(exc).__new__(type(exc))
    copy.__dict__.update(exc.__dict__)
    copy.args = (f"{where}: {exc}",)
    return copy


class Terminated(BaseException):
    """SIGTERM arrived: raised in the main thread so that temporaries are removed on the way out.

    A BaseException, like KeyboardInterrupt, so that no ``except Exception`` swallows it.
    """

    exit_code = EXIT_TERMINATED


def raise_terminated(signum: int, frame: object) -> None:
    """A SIGTERM handler: :class:`Terminated` in the main thread."""
    raise Terminated
