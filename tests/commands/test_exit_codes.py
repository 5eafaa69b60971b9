"""One exit-code rule (tsreg_cli.errors.EXIT_CODES), followed through the error types: every
error class carries its code, no command decides one itself, and `tsreg --help` states it."""

import importlib
import pkgutil
import re
from pathlib import Path

from typer.testing import CliRunner

import tsreg_cli
from tsreg_cli.cli import app
from tsreg_cli.errors import (
    EXIT_CODES,
    EXIT_FAILED,
    EXIT_INPUT,
    InputError,
    RecordingError,
    Terminated,
    TsregError,
    prefixed,
)

PACKAGE = Path(tsreg_cli.__file__).parent


def _subclasses(cls: type[TsregError]) -> set[type[TsregError]]:
    found: set[type[TsregError]] = set()
    for sub in cls.__subclasses__():
        found |= {sub, *_subclasses(sub)}
    return found


def test_every_error_class_carries_the_code_of_its_kind() -> None:
    """2 for what a command was given (InputError and its subclasses), 1 for everything else;
    no class anywhere in tsreg sets a code of its own."""
    for module in pkgutil.walk_packages([str(PACKAGE)], "tsreg_cli."):
        if not module.name.endswith("__main__"):  # that one runs the command line
            importlib.import_module(module.name)
    classes = _subclasses(TsregError)
    assert len(classes) > 15
    for cls in classes:
        want = EXIT_INPUT if issubclass(cls, InputError) else EXIT_FAILED
        assert cls.exit_code == want, cls
    assert set(EXIT_CODES) == {0, EXIT_FAILED, EXIT_INPUT, 130, Terminated.exit_code}


def test_a_malformed_recording_is_an_input_error_and_an_extract_error() -> None:
    from tsreg_cli.errors import ExtractError

    assert issubclass(RecordingError, ExtractError) and RecordingError.exit_code == EXIT_INPUT


def test_a_prefixed_error_keeps_its_class_and_so_its_code() -> None:
    from tsreg_cli.fanuc.parser import LsSyntaxError

    error = prefixed(LsSyntaxError(3, "unknown section /FOO"), "scene/test: tangent space")
    assert type(error) is LsSyntaxError and error.exit_code == EXIT_INPUT
    assert str(error) == "scene/test: tangent space: line 3: unknown section /FOO"
    assert error.line == 3


def test_no_command_decides_an_exit_code() -> None:
    """Only the error mapping (commands/_common.py), the entry point's handling of Click's own
    errors (cli.py) and a batch pair's process (batch/local.py) exit with a code."""
    allowed = {"commands/_common.py", "cli.py", "batch/local.py", "errors.py"}
    pattern = re.compile(r"typer\.Exit\(\s*[^)\s]|sys\.exit\(|\bexit_code\s*=")
    offenders = [
        f"{path.relative_to(PACKAGE)}:{number}"
        for path in sorted(PACKAGE.rglob("*.py"))
        if path.relative_to(PACKAGE).as_posix() not in allowed
        for number, line in enumerate(path.read_text().splitlines(), start=1)
        if pattern.search(line)
    ]
    assert offenders == []


def test_help_states_the_rule() -> None:
    text = " ".join(CliRunner().invoke(app, ["--help"]).stdout.split())
    assert "Exit codes:" in text
    for code, meaning in EXIT_CODES.items():
        assert f"{code} {' '.join(meaning.split())}" in text.replace("│", "")
