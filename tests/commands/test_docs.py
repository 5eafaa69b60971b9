"""The command lines of README.md and docs/, checked against the commands, so they cannot drift.

tests/test_examples.py runs every shell example as written; here: the built-in demo prints
what docs/experiments.md shows (and writes its figures); every command of the README's stage
table has a runnable example with all its options on docs/stages/index.md (and so is run); the
error example is provoked; every `tsreg COMMAND ... --option` any page shows names an option
COMMAND has; the parameters table gives the defaults the options have.
"""

import json
import re
from pathlib import Path

import pytest
import typer
from typer.testing import CliRunner

from tests.pages import commands as shell_examples
from tests.pages import page, pages, section
from tsreg_cli.cli import app
from tsreg_cli.fileio import save_model
from tsreg_cli.studies.straightening import rope_straightening

ROOT = Path(__file__).resolve().parents[2]
README = page("README.md")
TEXTS = {p.relative_to(ROOT).as_posix(): p.read_text(encoding="utf-8") for p in pages()}
runner = CliRunner()


def commands() -> dict[str, typer.core.TyperCommand]:
    group = typer.main.get_command(app)
    assert isinstance(group, typer.core.TyperGroup)
    return dict(group.commands)  # type: ignore[arg-type]


def test_demo_prints_what_the_docs_show(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    (demo,) = [c for c in shell_examples(page("experiments.md")) if c.words[1] == "demo"]
    monkeypatch.chdir(tmp_path)
    result = runner.invoke(app, demo.words[1:])
    assert result.exit_code == 0, result.stderr
    assert result.stderr.splitlines() == demo.output
    out = Path(demo.words[demo.words.index("--out") + 1])
    assert (out / "tangent.warp.png").is_file() and (out / "cartesian.warp.png").is_file()


def test_the_error_example_is_what_warp_prints(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    errors = page("errors.md").replace("\n", " ")
    line = re.search(r"\(`(tsreg warp: error: demo\.json: [^`]+)`\)", errors)
    assert line is not None, "docs/errors.md's error example is gone"
    case = rope_straightening()
    demo = case.demonstration.model_dump(mode="json")
    demo["steps"][0]["keyframes"][2]["gripper"] = "ajar"
    monkeypatch.chdir(tmp_path)
    Path("demo.json").write_text(json.dumps(demo))
    save_model(Path("test.nodes.json"), case.test)
    result = runner.invoke(app, ["warp", "demo.json", "test.nodes.json", "--out", "w.json"])
    assert result.exit_code == 2
    assert line.group(1) in result.stderr.splitlines()
    assert not Path("w.json").exists()


def table_rows(text: str) -> list[tuple[str, set[str]]]:
    """Each stage table row's command and the options it shows, optional ones included."""
    rows = re.findall(r"^\| [^|`]*\d[^|`]* \| `tsreg ([^`]+)` \|", text, flags=re.MULTILINE)
    return [(row.split()[0], set(re.findall(r"--[a-z][a-z-]*", row))) for row in rows]


def test_every_stage_of_the_table_has_a_runnable_example_with_its_options() -> None:
    readme, stages = table_rows(README), table_rows(page("stages/index.md"))
    names = ["extract", "tangent", "register", "warp", "plan", "simulate"]
    assert [r[0] for r in readme] == [r[0] for r in stages] == names
    assert all(a[1] <= b[1] for a, b in zip(readme, stages, strict=True)), "the tables differ"
    walk = section(page("stages/index.md"), "Stage by stage")
    run = [c for c in shell_examples(walk) if c.exit == 0]
    for name, options in stages:
        shown = [set(c.words) for c in run if c.words[1] == name]
        assert any(options <= words for words in shown), f"no example of {name} with {options}"


ROOT_OPTIONS = {"--help", "-h", "--version", "--install-completion", "--show-completion"}


def shown_commands(text: str) -> list[str]:
    """Every `tsreg COMMAND ...` of a page: code spans, code blocks, indented examples."""
    spans = re.findall(r"`(tsreg [^`]+)`", text.replace("\n", " "))
    fenced = "\n".join(re.findall(r"```\w*[^\n]*\n(.*?)```", text, flags=re.DOTALL))
    lines = [
        line.strip().removeprefix("$ ")
        for line in [*fenced.splitlines(), *text.splitlines()]
        if re.match(r"^\s*(    |\$ )tsreg ", line) or (line.startswith("tsreg ") and line in fenced)
    ]
    return spans + lines


@pytest.mark.parametrize("name", sorted(TEXTS))
def test_every_option_a_page_shows_exists(name: str) -> None:
    known = commands()
    for text in shown_commands(TEXTS[name]):
        command = text.split()[1].rstrip(":`")
        options = re.findall(r"(?<![\w-])--[a-z][a-z-]*", text)
        if command.startswith("-") or command == "COMMAND":
            assert set(options) <= ROOT_OPTIONS, text
            continue
        assert command in known, f"{name} shows `tsreg {command}`, which is not a command"
        flags = {o for p in known[command].params for o in (*p.opts, *p.secondary_opts)}
        assert set(options) <= flags | {"--help"}, (text, set(options) - flags)


def test_the_pages_show_many_commands() -> None:
    assert sum(len(shown_commands(text)) for text in TEXTS.values()) > 100


def _same(default: object, documented: str) -> bool:
    """Whether the table's ``documented`` default (off / on, a number, a name) is ``default``."""
    if isinstance(default, bool):
        return documented == ("on" if default else "off")
    if isinstance(default, int | float):
        return float(documented) == default
    return documented == str(getattr(default, "value", default))


def test_the_parameters_table_gives_the_option_defaults() -> None:
    table = section(page("stages/register.md"), "Parameters")
    rows = re.findall(r"^\| `(--[^|]+)` \| ([^|]+) \|", table, flags=re.MULTILINE)
    params = {p.opts[0]: p for p in commands()["warp"].params if p.opts}
    documented: dict[str, str] = {}
    for options, defaults in rows:
        flags = re.findall(r"--[a-z-]+", options)
        values = [d.strip(" `") for d in defaults.split(",")]
        documented |= dict(zip(flags, values, strict=True))
    wrong = {f: v for f, v in documented.items() if not _same(params[f].default, v)}
    assert not wrong, f"documented defaults that are not the options': {wrong}"
    # with --tangent, --pitch-scale (the 3-D tangent space), --memory-budget
    assert len(documented) == 16


@pytest.mark.parametrize(
    "extra", sorted({e for text in TEXTS.values() for e in re.findall(r"'\.\[(\w+)\]'", text)})
)
def test_the_extras_the_readme_names_exist(extra: str) -> None:
    pyproject = (ROOT / "pyproject.toml").read_text()
    assert re.search(rf"^{extra} = \[", pyproject, flags=re.MULTILINE), extra
