"""The `tsreg` command: one Typer sub-command per stage, each in `tsreg_cli.commands`.

Command modules import only Typer at import time, so `tsreg --help` stays fast; each command
imports the numerical core it needs when it runs.
"""

import importlib
import os
import sys
from collections.abc import Sequence
from typing import Any

import typer
from typer.core import TyperGroup

from tsreg_cli.errors import EXIT_FAILED, EXIT_INTERRUPTED, exit_code_lines

# tsreg's matrices are small to mid-sized: one BLAS thread per process is faster than two that
# contend (measured: a 300 x 300 Cholesky solve 0.45 ms vs 265 ms on a loaded 2-core machine).
# Export OPENBLAS_NUM_THREADS / OMP_NUM_THREADS to choose otherwise.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
# tsreg uses no pydantic plugins; looking for them scans every installed package's entry points
# (15 ms of each command's start-up). Export PYDANTIC_DISABLE_PLUGINS= (empty) to load them.
os.environ.setdefault("PYDANTIC_DISABLE_PLUGINS", "__all__")

# `tsreg --help` lists the commands in this order, one help panel per group: the stages in
# pipeline order, then what runs and compares whole experiments, then the tools. Each module
# defines `register(app)`, adding its sub-command(s); the menu is decided here, not there.
COMMAND_PANELS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("Stages", ("extract", "tangent", "register", "warp", "plan", "simulate")),
    ("Experiments", ("run", "summarize", "report", "batch", "export")),
    ("Tools", ("demo", "bend_study", "sample", "schema")),
)


class OneLineUsageErrors(TyperGroup):
    """The `tsreg` group, whose usage errors (an unknown option, a value that does not parse, a
    missing argument) are one line, ``tsreg COMMAND: error: ...``, exit 2, like every other
    problem (Click prints a usage block and a framed message)."""

    def main(
        self,
        args: Sequence[str] | None = None,
        prog_name: str | None = None,
        complete_var: str | None = None,
        standalone_mode: bool = True,
        windows_expand_args: bool = True,
        **extra: Any,
    ) -> Any:
        run = (args, prog_name, complete_var, False, windows_expand_args)
        if not standalone_mode:
            return super().main(*run, **extra)
        try:
            code = super().main(*run, **extra)
        except typer.TyperException as exc:  # Click's usage errors
            if exc.format_message():
                typer.echo(usage_line(exc), err=True)
            else:  # `tsreg` alone: the help, as Click shows it
                exc.show()  # type: ignore[attr-defined]
            sys.exit(exc.exit_code)
        except typer.Abort as exc:  # Click's: Ctrl-C (or end of input) outside a command's body
            interrupted = isinstance(exc.__context__, KeyboardInterrupt)
            typer.echo(f"tsreg: error: {'interrupted' if interrupted else 'aborted'}", err=True)
            sys.exit(EXIT_INTERRUPTED if interrupted else EXIT_FAILED)
        sys.exit(code if isinstance(code, int) else 0)


def usage_line(exc: typer.TyperException) -> str:
    """``tsreg COMMAND: error: MESSAGE (tsreg COMMAND -h lists ...)`` for a usage error."""
    ctx = getattr(exc, "ctx", None)
    command = f"tsreg {ctx.info_name}" if ctx is not None and ctx.parent is not None else "tsreg"
    message = " ".join(exc.format_message().split())
    hint = "its options" if command != "tsreg" else "the commands"
    return f"{command}: error: {message} (`{command} -h` lists {hint})"


app = typer.Typer(
    name="tsreg",
    cls=OneLineUsageErrors,
    help=(
        "Teach a dual-arm robot rope and cloth manipulation from one demonstration, by "
        "tangent-space point set registration."
    ),
    epilog="\n\n".join(["Exit codes:", *exit_code_lines()]),
    no_args_is_help=True,
    context_settings={"help_option_names": ["-h", "--help"]},
    pretty_exceptions_enable=False,
)


def _version(value: bool) -> None:
    if value:
        from tsreg_cli import __version__

        typer.echo(f"tsreg {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="print the version and exit"
    ),
) -> None:
    """Teach a dual-arm robot rope and cloth manipulation from one demonstration."""


for _panel, _modules in COMMAND_PANELS:
    for _name in _modules:
        _first = len(app.registered_commands)
        importlib.import_module(f"tsreg_cli.commands.{_name}").register(app)
        for _command in app.registered_commands[_first:]:
            _command.rich_help_panel = _panel


def main() -> None:
    """Console-script entry point; the last resort for what no command caught (every command
    reports its own failures, `commands._common.reports_errors`)."""
    import sys

    try:
        app()
    except Exception as exc:
        from tsreg_cli.commands._common import failure_lines

        lines, code = failure_lines(exc)
        for line in lines:
            typer.echo(f"tsreg: error: {line}", err=True)
        sys.exit(code)
