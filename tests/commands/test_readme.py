"""The README's command-line examples, run or checked against the commands, so they cannot drift.

The demo block is run and its output compared; the pipeline table is run stage by stage on a
shipped pair; the error example is provoked; every `tsreg COMMAND ... --option` the README
shows names an option COMMAND has; the parameters table gives the defaults the options have.
"""

import json
import re
import shlex
from pathlib import Path

import pytest
import typer
import yaml
from typer.testing import CliRunner

from tsreg_cli.cli import app
from tsreg_cli.fileio import save_model
from tsreg_cli.models import Cell
from tsreg_cli.studies.straightening import rope_straightening

ROOT = Path(__file__).resolve().parents[2]
README = (ROOT / "README.md").read_text(encoding="utf-8")
SAMPLE = ROOT / "sample_data" / "rope_straighten"
runner = CliRunner()


def commands() -> dict[str, typer.core.TyperCommand]:
    group = typer.main.get_command(app)
    assert isinstance(group, typer.core.TyperGroup)
    return dict(group.commands)  # type: ignore[arg-type]


def console_block(command: str) -> tuple[list[str], list[str]]:
    """The ```console block that starts with ``$ COMMAND``: its arguments and output lines."""
    for block in re.findall(r"```console\n(.*?)```", README, flags=re.DOTALL):
        first, *output = block.rstrip("\n").split("\n")
        if first.startswith(f"$ {command}"):
            return shlex.split(first.removeprefix("$ tsreg ")), output
    raise AssertionError(f"no ```console block starting with $ {command} in README.md")


def test_demo_prints_what_the_readme_shows(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    args, expected = console_block("tsreg demo")
    monkeypatch.chdir(tmp_path)
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.stderr
    assert result.stderr.splitlines() == expected
    assert Path("out/demo/tangent.warp.png").is_file()


def test_the_error_example_is_what_warp_prints(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    line = re.search(r"\(`(tsreg warp: error: demo\.json: [^`]+)`\)", README.replace("\n", " "))
    assert line is not None, "the README's error example is gone"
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


# what each placeholder of the pipeline table stands for, per stage
PLACES = {
    "extract": {
        "RECORDING": str(SAMPLE / "train.bag"),
        "extract.yaml": str(SAMPLE / "extract.yaml"),
        "DIR": "train",
    },
    "tangent": {"NODES.json": "test/state_0.nodes.json", "T.json": "test.tangent.json"},
    "register": {
        "TRAIN.nodes.json": "train/state_0.nodes.json",
        "TEST.nodes.json": "test/state_0.nodes.json",
        "R.json": "r.json",
    },
    "warp": {
        "DEMO.json": "train/demo.json",
        "TEST.nodes.json": "test/state_0.nodes.json",
        "R.json": "r.json",
        "W.png": "w.png",
        "W.json": "w.json",
    },
    "plan": {"W.json": "w.json", "cell.yaml": "cell.yaml", "DIR": "plan"},
    "simulate": {
        "DIR": "plan",
        "TEST.nodes.json": "test/state_0.nodes.json",
        "REPORT.json": "report.json",
        "P.png": "p.png",
    },
}


def table_commands() -> list[list[str]]:
    """The pipeline table's commands, optional parts included, first alternative taken."""
    rows = re.findall(r"^\| \d \| `tsreg ([^`]+)` \|", README, flags=re.MULTILINE)
    out = []
    for row in rows:
        text = re.sub(r"\[([^]]+)\]", r"\1", row)  # [--plot W.png] -> --plot W.png
        text = re.sub(r"(\w+)\\\|\w+", r"\1", text).replace("...", "tangent")
        words = shlex.split(text)
        places = PLACES[words[0]]
        unknown = [w for w in words[1:] if not w.startswith("-") and w not in places]
        assert unknown in ([], ["tangent"]), f"placeholders the test does not know: {unknown}"
        out.append([places.get(w, w) for w in words])
    return out


def test_the_pipeline_table_runs_stage_by_stage(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    rows = table_commands()
    assert [r[0] for r in rows] == list(PLACES)
    monkeypatch.chdir(tmp_path)
    Path("cell.yaml").write_text(yaml.safe_dump(Cell().model_dump(mode="json")))
    extract = rows[0]
    test = ["extract", str(SAMPLE / "test_1"), *[w.replace("train", "test") for w in extract[2:]]]
    for args in [extract, test, *rows[1:]]:
        result = runner.invoke(app, args)
        assert result.exit_code == 0, (args, result.stderr)
    written = ["test.tangent.json", "r.json", "w.json", "w.png", "plan/manifest.json"]
    assert all(Path(p).is_file() for p in [*written, "report.json", "p.png"])
    assert json.loads(Path("report.json").read_text())["verdict"] == "pass"


ROOT_OPTIONS = {"--help", "-h", "--version", "--install-completion", "--show-completion"}


def shown_commands() -> list[str]:
    """Every `tsreg COMMAND ...` of the README: code spans, code blocks, indented examples."""
    spans = re.findall(r"`(tsreg [^`]+)`", README)
    fenced = "\n".join(re.findall(r"```\w*\n(.*?)```", README, flags=re.DOTALL))
    lines = [
        line.strip().removeprefix("$ ")
        for line in [*fenced.splitlines(), *README.splitlines()]
        if re.match(r"^(    |\$ )tsreg ", line) or (line.startswith("tsreg ") and line in fenced)
    ]
    return spans + lines


def test_every_option_the_readme_shows_exists() -> None:
    known = commands()
    shown = shown_commands()
    assert len(shown) > 20
    for text in shown:
        name = text.split()[1].rstrip(":`")
        options = re.findall(r"(?<![\w-])--[a-z][a-z-]*", text)
        if name.startswith("-") or name == "COMMAND":
            assert set(options) <= ROOT_OPTIONS, text
            continue
        assert name in known, f"README shows `tsreg {name}`, which is not a command"
        flags = {o for p in known[name].params for o in (*p.opts, *p.secondary_opts)}
        assert set(options) <= flags | {"--help"}, (text, set(options) - flags)


def _same(default: object, documented: str) -> bool:
    """Whether the table's ``documented`` default (off / on, a number, a name) is ``default``."""
    if isinstance(default, bool):
        return documented == ("on" if default else "off")
    if isinstance(default, int | float):
        return float(documented) == default
    return documented == str(getattr(default, "value", default))


def test_the_parameters_table_gives_the_option_defaults() -> None:
    section = README.split("### Parameters", 1)[1].split("###", 1)[0]
    rows = re.findall(r"^\| `(--[^|]+)` \| ([^|]+) \|", section, flags=re.MULTILINE)
    params = {p.opts[0]: p for p in commands()["warp"].params if p.opts}
    documented: dict[str, str] = {}
    for options, defaults in rows:
        flags = re.findall(r"--[a-z-]+", options)
        values = [d.strip(" `") for d in defaults.split(",")]
        documented |= dict(zip(flags, values, strict=True))
    wrong = {f: v for f, v in documented.items() if not _same(params[f].default, v)}
    assert not wrong, f"README defaults that are not the options': {wrong}"
    assert len(documented) == 15  # with --tangent and --pitch-scale (the 3-D tangent space)


@pytest.mark.parametrize("extra", re.findall(r"pip install '\.\[(\w+)\]'", README))
def test_the_extras_the_readme_names_exist(extra: str) -> None:
    pyproject = (ROOT / "pyproject.toml").read_text()
    assert re.search(rf"^{extra} = \[", pyproject, flags=re.MULTILINE), extra
