"""The command line as Typer users expect: -h, completion, panels in pipeline order, fast help."""

import json
import subprocess
import sys

import pytest
import typer
from typer.testing import CliRunner

from tsreg_cli.cli import COMMAND_PANELS, app
from tsreg_cli.commands._common import PlainProgress
from tsreg_cli.commands._params import NAMES, REGISTRATION_PANEL

runner = CliRunner()
COMMANDS = [m.replace("_", "-") for _, modules in COMMAND_PANELS for m in modules]
HEAVY = ("numpy", "scipy", "pydantic", "matplotlib", "open3d", "rosbags", "mcap", "distributed")


def _help(*args: str) -> str:
    result = runner.invoke(app, [*args], env={"COLUMNS": "200", "TERM": "dumb"})
    assert result.exit_code == 0, result.output
    return result.output


def test_every_command_is_in_a_panel_in_pipeline_order() -> None:
    group = typer.main.get_command(app)
    assert isinstance(group, typer.core.TyperGroup)
    assert list(group.commands) == COMMANDS
    text = _help("--help")
    panels = [text.index(f"─ {panel} ") for panel, _ in COMMAND_PANELS]
    assert panels == sorted(panels), "panels out of order"
    positions = [text.index(f"│ {name} ") for name in COMMANDS]
    assert positions == sorted(positions), "commands out of pipeline order"
    assert positions[0] > panels[0]


@pytest.mark.parametrize("command", ["", *COMMANDS])
def test_h_is_help_everywhere(command: str) -> None:
    args = [command] if command else []
    assert _help(*args, "-h") == _help(*args, "--help")


@pytest.mark.parametrize("command", ["register", "warp", "run"])
def test_registration_options_have_their_own_panel(command: str) -> None:
    group = typer.main.get_command(app)
    assert isinstance(group, typer.core.TyperGroup)
    params = group.commands[command].params
    panelled = {p.name for p in params if getattr(p, "rich_help_panel", None) == REGISTRATION_PANEL}
    assert panelled == set(NAMES)
    assert len(NAMES) == 16  # ... --tangent, --pitch-scale (3-D tangent space), --memory-budget
    text = _help(command, "--help")
    start = text.index(f"─ {REGISTRATION_PANEL} ")
    end = text.index("╰", start)
    for name in NAMES:
        flag = "--" + name.replace("_", "-")
        assert text.index(flag, start) < end, f"{flag} not in the registration panel"


def test_shell_completion_is_offered() -> None:
    text = _help("--help")
    assert "--install-completion" in text and "--show-completion" in text
    result = runner.invoke(app, ["--show-completion", "bash"], prog_name="tsreg")
    assert result.exit_code == 0
    assert "_TSREG_COMPLETE" in result.output


def _imported_by_help(*args: str) -> list[str]:
    """The heavy libraries and tsreg model modules that ``tsreg ARGS`` imports (a fresh process)."""
    script = f"""
import contextlib, io, json, sys
from tsreg_cli.cli import app
with contextlib.redirect_stdout(io.StringIO()):
    try:
        app({list(args)!r}, prog_name="tsreg")
    except SystemExit as exit:
        assert exit.code == 0, exit.code
heavy = [m for m in {HEAVY!r} if m in sys.modules]
print(json.dumps(heavy + sorted(m for m in sys.modules if m.startswith("tsreg_cli.models"))))
"""
    done = subprocess.run(
        [sys.executable, "-c", script], check=False, capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    imported: list[str] = json.loads(done.stdout)
    return imported


def test_root_help_imports_no_numerical_library() -> None:
    """`tsreg --help` stays fast: command modules import only Typer until they run."""
    assert _imported_by_help("--help") == []


@pytest.mark.parametrize("command", ["warp", "run", "extract"])
def test_command_help_imports_nothing_of_the_core(command: str) -> None:
    # Typer (0.2x) itself validates parameters with pydantic once a sub-command is built
    assert [m for m in _imported_by_help(command, "--help") if m != "pydantic"] == []


def test_progress_without_a_terminal_is_a_plain_line_every_ten_seconds(
    capsys: pytest.CaptureFixture[str],
) -> None:
    times = iter([0.0, 3.0, 9.9, 10.0, 12.0, 20.5])
    update = PlainProgress("CPD iterations", lambda: next(times))
    for done in range(1, 6):
        update(done, 100)
    assert capsys.readouterr().err.splitlines() == [
        "CPD iterations: 3/100 (10 s)",
        "CPD iterations: 5/100 (20 s)",
    ]
