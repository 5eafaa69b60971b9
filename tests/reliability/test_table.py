"""The reliability contract, case by case: corrupt and malformed files and recordings, extreme
options, bad output paths. Each case runs one command and asserts its exit code (the rule of
tsreg_cli.errors.EXIT_CODES: 2 for what the command was given, 1 for an output it cannot
write), exactly the expected number of lines on stderr (one per problem), each `tsreg CMD:
error: ...`, one of them matching the case's message, no traceback, and a workspace exactly as
it was: inputs untouched, no output, no temporary, lock or folder left behind. FAILED_WORK:
work that runs and fails (exit 1), its outputs whole.
"""

import json
import os
import re
import shutil
from collections.abc import Callable
from pathlib import Path
from typing import Any, NamedTuple

import pytest
from typer.testing import CliRunner

from tests.reliability.files import REPO, snapshot, variant, write
from tsreg_cli.cli import app

Argv = Callable[[Path], list[str]]  # given the workspace (in which it may write inputs)


class Case(NamedTuple):
    id: str
    argv: Argv
    code: int
    message: str  # a regular expression one stderr line matches
    lines: int = 1


def _set(path: tuple[Any, ...], value: Any) -> Callable[[Any], None]:
    def edit(data: Any) -> None:
        for key in path[:-1]:
            data = data[key]
        data[path[-1]] = value

    return edit


def nodes_variant(path: tuple[Any, ...], value: Any) -> Callable[[Path], str]:
    return lambda w: str(variant(w, "test.nodes.json", "bad.nodes.json", _set(path, value)))


def warp_variant(path: tuple[Any, ...], value: Any) -> Callable[[Path], str]:
    return lambda w: str(variant(w, "tangent.warp.json", "bad.warp.json", _set(path, value)))


def registration_variant(path: tuple[Any, ...], value: Any) -> Argv:
    """warp --registration: the demo's own tangent registration, one field edited."""

    def argv(w: Path) -> list[str]:
        edited = variant(w, "tangent.registration.json", "bad.reg.json", _set(path, value))
        return ["warp", str(w / "demo.json"), str(w / "test.nodes.json"), "--registration",
                str(edited), "--out", str(w / "w.json")]  # fmt: skip

    return argv


def cell_variant(path: tuple[Any, ...], value: Any) -> Callable[[Path], str]:
    """The built-in cell as a file, one field edited."""
    from tsreg_cli.models import Cell

    def make(w: Path) -> str:
        data = Cell().model_dump(mode="json")
        _set(path, value)(data)
        return str(write(w, "cell.json", json.dumps(data)))

    return make


def text_file(name: str, content: str | bytes) -> Callable[[Path], str]:
    return lambda w: str(write(w, name, content))


def tangent_of(make: Callable[[Path], str]) -> Argv:
    return lambda w: ["tangent", make(w), "--out", str(w / "t.json")]


def plan_of(make: Callable[[Path], str]) -> Argv:
    return lambda w: ["plan", make(w), "--out", str(w / "plan")]


def register(*options: str, out: Callable[[Path], str] = lambda w: str(w / "r.json")) -> Argv:
    return lambda w: [
        "register", str(w / "train.nodes.json"), str(w / "test.nodes.json"), *options,
        "--out", out(w),
    ]  # fmt: skip


def fifo(w: Path) -> str:
    os.mkfifo(w / "pipe")
    return str(w / "pipe")


def device(w: Path) -> str:
    """A character device like /dev/full (1, 7), made in the workspace, never the real one."""
    try:
        os.mknod(w / "full", 0o666 | 0o020000, os.makedev(1, 7))
    except PermissionError:
        pytest.skip("making a device node needs root")
    return str(w / "full")


def hard_link(w: Path) -> str:
    os.link(w / "train.nodes.json", w / "link.json")
    return str(w / "link.json")


def folder_of_mine(w: Path) -> str:
    (w / "plan").mkdir()
    (w / "plan" / "notes.txt").write_text("mine")
    return str(w / "plan")


def planned(w: Path) -> str:
    """A plan folder `tsreg plan` wrote from the workspace's tangent warp."""
    argv = ["plan", str(w / "tangent.warp.json"), "--out", str(w / "plan")]
    assert CliRunner().invoke(app, argv).exit_code == 0
    return str(w / "plan")


def simulate(out: Callable[[Path], str], *, plot: bool = False) -> Argv:
    def argv(w: Path) -> list[str]:
        plan, test = planned(w), str(w / "test.nodes.json")
        if plot:
            return ["simulate", plan, "--test", test, "--out", str(w / "s.json"), "--plot", out(w)]
        return ["simulate", plan, "--test", test, "--out", out(w)]

    return argv


def program_as(name: str, content: Callable[[Path], None]) -> Argv:
    """simulate on a plan whose program ``name`` was replaced by ``content``."""

    def argv(w: Path) -> list[str]:
        plan = Path(planned(w))
        (plan / name).unlink()
        content(plan / name)
        return ["simulate", str(plan), "--test", str(w / "test.nodes.json"), "--out",
                str(w / "s.json")]  # fmt: skip

    return argv


def truncated_mcap(w: Path) -> str:
    data = (REPO / "sample_data" / "rope_straighten" / "test_2.mcap").read_bytes()
    return str(write(w, "cut.mcap", data[: len(data) // 3]))


def alias_bomb() -> str:
    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    lines += [f"a{k}: &a{k} [{', '.join([f'*a{k - 1}'] * 10)}]" for k in range(1, 8)]
    return "\n".join(lines) + "\n"


NODES = ("nodes", 3, 0)
SEVEN = range(7)
TOO_LONG = "x" * 300

MALFORMED = [
    Case("nodes: a coordinate of 1e300 m", tangent_of(nodes_variant(NODES, 1e300)), 2,
         r"bad\.nodes\.json: nodes\[3\]\[0\]: Input should be less than or equal to 1000"),
    Case("nodes: strings and booleans as coordinates",
         tangent_of(nodes_variant(("nodes", 3), ["0.1", True, 0.0])), 2,
         r"bad\.nodes\.json: nodes\[3\]\[[01]\]: Input should be a valid number", lines=2),
    Case("nodes: all at one point", tangent_of(nodes_variant(("nodes",), [[0.4, 0.1, 0.0]] * 5)),
         2, r"bad\.nodes\.json: nodes: Value error, all 5 nodes lie at one table-plane position"),
    Case("nodes: one vertical line (a hanging rope, nothing on the table)",
         lambda w: ["register", str(w / "train.nodes.json"), nodes_variant(("nodes",), [
             [0.4, 0.1, 0.01 * k] for k in range(8)])(w), "--out", str(w / "r.json")], 2,
         r"bad\.nodes\.json: nodes: .*all 8 nodes lie at one table-plane position \(0\.4, 0\.1\)"),
    Case("json: a key given twice",
         tangent_of(text_file("dup.json", '{"nodes": [[0,0,0],[1,0,0],[2,0,0]], "nodes": []}')),
         2, r"dup\.json: not valid JSON: duplicate key 'nodes'"),
    Case("json: nested 100,000 deep", tangent_of(text_file("deep.json", "[" * 100_000)), 2,
         r"deep\.json: not valid JSON: nested too deeply"),
    Case("json: a 5000-digit number",
         tangent_of(text_file("digits.json", '{"stamp_ns": 1' + "0" * 4999 + "}")), 2,
         r"digits\.json: not valid JSON: an integer of 5000 digits \(at most 30\)"),
    Case("json: a NaN coordinate", tangent_of(nodes_variant(NODES, float("nan"))), 2,
         r"nodes\[3\]\[0\]: Input should be a finite number"),
    Case("json: cut short", tangent_of(text_file("cut.json", '{"nodes": [[0, 0, 0], [1, 0')), 2,
         r"cut\.json: not valid JSON: .* at line 1 column"),
    Case("json: not UTF-8", tangent_of(text_file("latin.json", b'{"kind": "\xe9"}')), 2,
         r"latin\.json: not UTF-8 text \(byte 10\)"),
    Case("json: empty", tangent_of(text_file("empty.json", "")), 2, r"empty\.json: not valid JSON"),
    Case("yaml: a key given twice",
         lambda w: ["plan", str(w / "tangent.warp.json"), "--out", str(w / "plan"), "--cell",
                    str(write(w, "cell.yaml", "speeds: {}\nspeeds: {}\n"))], 2,
         r"cell\.yaml: not valid YAML: duplicate key 'speeds' at line 2 column 1"),
    Case("cell: the hand-shake input is the gripper's closed sensor",
         lambda w: ["plan", str(w / "tangent.warp.json"), "--out", str(w / "plan"), "--cell",
                    cell_variant(("left", "handshake", "in_di"), 101)(w)], 2,
         r"cell\.json: left: Value error, handshake\.in_di DI\[101\] is also gripper\.closed_di"),
    Case("yaml: aliases expanding to 10^8 values",
         lambda w: ["plan", str(w / "tangent.warp.json"), "--out", str(w / "plan"), "--cell",
                    str(write(w, "bomb.yaml", alias_bomb()))], 2,
         r"bomb\.yaml: not valid YAML: more than 10,000,000 values"),
    Case("warp: stamp_ns 1e30", plan_of(warp_variant(("steps", 0, "target", "stamp_ns"), 1e30)),
         2, r"steps\[0\]\.target\.stamp_ns: "),
    Case("warp: stamp_ns 2**63, past int64 nanoseconds",
         plan_of(warp_variant(("steps", 0, "target", "stamp_ns"), 2**63)), 2,
         r"target\.stamp_ns: Input should be less than or equal to 9223372036854775807"),
    Case("warp: a target of another node count",
         plan_of(warp_variant(("steps", 0, "target", "nodes"), [[0.01 * k, 0, 0] for k in SEVEN])),
         2,
         r"steps\[0\]: Value error, the target has 7 nodes and the state it starts from 50"),
    Case("registration: a tangent one relabelled cartesian",
         registration_variant(("space",), "cartesian"), 2,
         r"bad\.reg\.json: moving: training point \d+ is .* from where a cartesian-space "
         r"registration with its params puts it"),
    Case("registration: params.scaling.index_scale edited",
         registration_variant(("params", "scaling", "index_scale"), 20.0), 2,
         r"bad\.reg\.json: moving: .*space, params and moving do not belong together"),
    Case("registration: params.prealign switched on",
         registration_variant(("params", "prealign"), True), 2, r"bad\.reg\.json: moving: "),
    Case("demonstration: W/P/R of 1e300 degrees",
         lambda w: ["warp", str(variant(w, "demo.json", "bad.json", _set(
             ("steps", 0, "keyframes", 0, "wpr_deg"), [1e300, 0, 0]))),
             str(w / "test.nodes.json"), "--out", str(w / "w.json")], 2,
         r"steps\[0\]\.keyframes\[0\]\.wpr_deg\[0\]: Input should be less than or equal to 360"),
    Case("input: /dev/zero", tangent_of(lambda w: "/dev/zero"), 2,
         r"/dev/zero: is a character device, expected a file"),
    Case("input: a folder", tangent_of(lambda w: str(w / "rec")), 2,
         r"rec: is a directory, expected a file"),
    Case("input: missing", tangent_of(lambda w: str(w / "none.json")), 2,
         r"none\.json: no such file"),
    Case("recording: an MCAP cut to a third", lambda w: ["extract", truncated_mcap(w), "--out",
         str(w / "ex")], 2, r"cut\.mcap: not a readable recording"),
    Case("recording: missing", lambda w: ["extract", str(w / "none.bag"), "--out", str(w / "ex")],
         2, r"none\.bag: no such recording"),
    Case("recording: a JSON file", lambda w: ["extract", str(w / "demo.json"), "--out",
         str(w / "ex")], 2, r"demo\.json: not a recording; expected a ROS 1 \.bag"),
    Case("run: a missing test recording", lambda w: ["run", str(w / "rec"), str(w / "none.mcap"),
         "--out", str(w / "o")], 2, r"none\.mcap: no such recording"),
    Case("simulate: a test object of another node count",
         lambda w: ["simulate", planned(w), "--test", nodes_variant(("nodes",), [
             [0.3 + 0.01 * k, 0.0, 0.0] for k in SEVEN])(w), "--out", str(w / "s.json")], 2,
         r"bad\.nodes\.json: the test object has 7 nodes but the plan's targets have 50"),
    Case("report: a folder that is not a run", lambda w: ["report", str(w / "rec"), "--out",
         str(w / "R.md")], 2, r"rec: not a run folder: no summary\.json"),
    Case("summarize: a folder without playback reports", lambda w: ["summarize", str(w / "rec"),
         "--experiment", "x", "--train", "t", "--test", "u"], 2,
         r"rec: neither .*tangent/report\.json nor .*cartesian/report\.json exists"),
    Case("export: no such run folder", lambda w: ["export", str(w / "none"), "--out",
         str(w / "x.mcap")], 2, r"none: not a run folder \(no such directory\)"),
]  # fmt: skip

EXTREME_OPTIONS = [
    Case("--beta 1e-300", register("--beta", "1e-300"), 2,
         r"--beta: Input should be greater than or equal to 0.000000001"),
    Case("--beta 1e300", register("--beta", "1e300"), 2,
         r"--beta: Input should be less than or equal to 1000000000"),
    Case("--beta nan", register("--beta", "nan"), 2, r"--beta: Input should be a finite number"),
    Case("--lam 1e300", register("--lam", "1e300"), 2, r"--lam: Input should be less than"),
    Case("--index-scale 1e300", register("--index-scale", "1e300"), 2,
         r"--index-scale: Input should be less than or equal to 1000000"),
    Case("--tol 1e300", register("--tol", "1e300"), 2, r"--tol: Input should be less than"),
    Case("--max-iter 10^9", register("--max-iter", "1000000000"), 2, r"--max-iter: Input should"),
    Case("tangent --angle-scale 0", lambda w: ["tangent", str(w / "test.nodes.json"), "--out",
         str(w / "t.json"), "--angle-scale", "0"], 2, r"--angle-scale: Input should be greater"),
    Case("warp --index-scale 1e300", lambda w: ["warp", str(w / "demo.json"),
         str(w / "test.nodes.json"), "--out", str(w / "w.json"), "--index-scale", "1e300"], 2,
         r"--index-scale: Input should be less than or equal to 1000000"),
    Case("demo --test-turn nan", lambda w: ["demo", "--out", str(w / "d"), "--test-turn", "nan"],
         2, r"--test-turn nan: expected -360 to 360 degrees"),
    Case("tangent --anchor past the last node", lambda w: ["tangent", str(w / "test.nodes.json"),
         "--anchor", "50", "--out", str(w / "t.json")], 2,
         r"--anchor 50: .*test\.nodes\.json has nodes 0 to 49"),
    Case("warp --anchor past the last node", lambda w: ["warp", str(w / "demo.json"),
         str(w / "test.nodes.json"), "--anchor", "99", "--out", str(w / "w.json")], 2,
         r"--anchor 99: .*test\.nodes\.json has nodes 0 to 49"),
    Case("sample --only a recording it does not make", lambda w: ["sample", "--out",
         str(w / "samples"), "--only", "nope/x"], 2,
         r"--only: unknown recording\(s\) \['nope/x'\]"),
]  # fmt: skip

BAD_OUTPUTS = [
    Case("register --out its training input", register(out=lambda w: str(w / "train.nodes.json")),
         2, r"--out .*train\.nodes\.json: is the input .*train\.nodes\.json; tsreg never "),
    Case("tangent --out its input", lambda w: ["tangent", str(w / "test.nodes.json"), "--out",
         str(w / "test.nodes.json")], 2, r"is the input .*test\.nodes\.json"),
    Case("warp --plot its demonstration", lambda w: ["warp", str(w / "demo.json"),
         str(w / "test.nodes.json"), "--out", str(w / "w.json"), "--plot", str(w / "demo.json")],
         2, r"--plot .*demo\.json: is the input .*demo\.json"),
    Case("--out a hard link to an input", register(out=hard_link), 2,
         r"--out .*link\.json: is the input .*train\.nodes\.json"),
    Case("extract DIR --out DIR", lambda w: ["extract", str(w / "rec"), "--out", str(w / "rec")],
         2, r"--out .*rec: is the input .*rec;"),
    Case("extract DIR --out DIR/nodes", lambda w: ["extract", str(w / "rec"), "--out",
         str(w / "rec" / "nodes")], 2, r"is inside the recording .*rec; tsreg writes nothing"),
    Case("run --out the folder holding the recordings", lambda w: ["run", str(w / "rec"),
         str(w / "rec"), "--out", str(w)], 2, r"holds the input .*rec, which writing it would"),
    Case("--out a character device", register(out=device), 1,
         r"full: cannot write: is a character device; tsreg writes regular files only"),
    Case("--out a FIFO", register(out=fifo), 1, r"pipe: cannot write: is a FIFO"),
    Case("--out an existing folder where a file goes", register(out=lambda w: str(w / "rec")), 1,
         r"rec: cannot write: is a directory, expected a file"),
    Case("--out under a file", register(out=lambda w: str(w / "demo.json" / "r.json")), 1,
         r"demo\.json/r\.json: cannot write: .*demo\.json is not a folder"),
    Case("--out a 300-character name, refused before any work",
         lambda w: ["run", str(w / "rec"), str(w / "rec"), "--out", str(w / TOO_LONG)], 1,
         r"cannot write: the name x{40}\.\.\. is 300 bytes long, the file system allows 255"),
    Case("--out a path of 4000 characters", register(out=lambda w: str(w / "/".join(
         ["y" * 200] * 20) / "r.json")), 1, r"the path is \d+ bytes long"),
    Case("plan --out a folder tsreg did not write",
         lambda w: ["plan", str(w / "tangent.warp.json"), "--out", folder_of_mine(w)],
         1, r"plan: exists and was not written by tsreg \(it has no \.tsreg-output\)"),
    Case("simulate --out one of the plan's programs",
         simulate(lambda w: str(w / "plan" / "TSREG_L.LS")), 2,
         r"plan/TSREG_L\.LS: is the input .*plan/TSREG_L\.LS; tsreg never overwrites"),
    Case("simulate --plot a program, named through ..",
         simulate(lambda w: str(w / "plan" / ".." / "plan" / "TSREG_R.LS"), plot=True), 2,
         r"TSREG_R\.LS: is the input .*plan/TSREG_R\.LS"),
    Case("simulate: a program that is a link to /dev/zero",
         program_as("TSREG_L.LS", lambda p: p.symlink_to("/dev/zero")), 2,
         r"TSREG_L\.LS: is a character device, expected a \.LS file"),
    Case("plan --out an existing file", lambda w: ["plan", str(w / "tangent.warp.json"), "--out",
         str(w / "demo.json")], 1, r"demo\.json: cannot write: is a file, expected a folder"),
]  # fmt: skip

USAGE = [
    Case("an option value that is not a number", register("--beta", "abc"), 2,
         r"Invalid value for '--beta': .*a number \(`tsreg register -h` lists its options\)"),
    Case("an unknown option", register("--bogus"), 2, r"No such option: --bogus"),
    Case("a missing required option",
         lambda w: ["simulate", planned(w), "--out", str(w / "s.json")], 2,
         r"^tsreg simulate: error: Missing option '--test'"),
    Case("a missing argument", lambda w: ["register", str(w / "train.nodes.json")], 2,
         r"Missing argument 'test'"),
    Case("a choice not offered", register("--space", "polar"), 2,
         r"Invalid value for '--space': .*'polar' is not one of 'tangent', 'cartesian'"),
]  # fmt: skip

CASES = MALFORMED + EXTREME_OPTIONS + BAD_OUTPUTS + USAGE


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_the_contract(case: Case, workspace: Path) -> None:
    argv = case.argv(workspace)
    before = snapshot(workspace)
    result = CliRunner().invoke(app, argv)
    assert result.exit_code == case.code, result.stderr
    lines = result.stderr.splitlines()
    assert len(lines) == case.lines, result.stderr
    assert all(line.startswith(f"tsreg {argv[0]}: error: ") for line in lines), result.stderr
    assert any(re.search(case.message, line) for line in lines), result.stderr
    assert "Traceback" not in result.stderr + result.stdout
    assert snapshot(workspace) == before


class Failure(NamedTuple):
    """A case whose work runs and fails (exit 1): ``written`` is every file it leaves."""

    id: str
    argv: Argv
    message: str  # a regular expression the last stderr line matches
    written: tuple[str, ...] = ()


def forced_cartesian_plan(w: Path) -> str:
    """A plan of the demo's Cartesian warp, written despite its problems (--force)."""
    argv = ["plan", str(w / "cartesian.warp.json"), "--force", "--out", str(w / "plan")]
    assert CliRunner().invoke(app, argv).exit_code == 0
    return str(w / "plan")


FAILED_WORK = [
    Failure("plan: the Cartesian warp's targets out of reach",
        lambda w: ["plan", str(w / "cartesian.warp.json"), "--out", str(w / "plan")],
        r"refusing to write .*plan \(use --force to write anyway\)"),
    Failure("simulate: a forced plan's playback fails",
        lambda w: ["simulate", forced_cartesian_plan(w), "--test", str(w / "test.nodes.json"),
                   "--out", str(w / "s.json")],
        r"the playback failed; the report is complete \(.*s\.json\)", ("s.json",)),
]  # fmt: skip


@pytest.mark.parametrize("case", FAILED_WORK, ids=[c.id for c in FAILED_WORK])
def test_failed_work_is_exit_1_with_its_outputs_whole(
    case: Failure, workspace: Path, demo_output: Path
) -> None:
    """Exit 1: the work ran and failed; its last stderr line says so, and what it writes (a
    failed playback's report) is written whole, nothing else."""
    shutil.copy(demo_output / "cartesian.warp.json", workspace)  # a warp whose plan fails
    argv = case.argv(workspace)
    before = snapshot(workspace)
    result = CliRunner().invoke(app, argv)
    assert result.exit_code == 1, result.stderr
    last = result.stderr.splitlines()[-1]
    assert last.startswith(f"tsreg {argv[0]}: error: ") and re.search(case.message, last), last
    assert "Traceback" not in result.stderr + result.stdout
    after = snapshot(workspace)
    assert {k: v for k, v in after.items() if k in before} == before
    assert sorted(set(after) - set(before)) == sorted(case.written)
    for name in case.written:
        assert json.loads((workspace / name).read_text())["verdict"] == "fail"


def test_a_test_recording_as_the_training_is_an_input_error(workspace: Path) -> None:
    """Exit 2, as for any recording that does not hold what its role needs, after the stage that
    found it out (its progress line before the error), and nothing written."""
    argv = ["run", str(workspace / "rec"), str(workspace / "rec"), "--out", str(workspace / "o")]
    before = snapshot(workspace)
    result = CliRunner().invoke(app, argv)
    assert result.exit_code == 2, result.stderr
    assert result.stderr.splitlines()[-1] == (
        f"tsreg run: error: {workspace / 'rec'}: no demonstration in the training recording "
        "(no key-frame markers)"
    )
    assert snapshot(workspace) == before


def test_a_folder_output_is_replaced_whole(workspace: Path) -> None:
    """Re-running into an old run's folder leaves none of its files: no stale state, figure or
    program of another run."""
    argv = ["plan", str(workspace / "tangent.warp.json"), "--out", str(workspace / "plan")]
    assert CliRunner().invoke(app, argv).exit_code == 0
    (workspace / "plan" / "TSREG_X.LS").write_text("an old run's program")
    result = CliRunner().invoke(app, argv)
    assert result.exit_code == 0, result.stderr
    names = sorted(p.name for p in (workspace / "plan").iterdir())
    assert names == [".tsreg-output", "TSREG_L.LS", "TSREG_R.LS", "manifest.json"]
    assert not [p for p in workspace.iterdir() if p.name.startswith(".")]


def test_an_interrupted_sample_keeps_the_old_recording(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """`sample --only` renders the new recording beside the old one; Ctrl-C half-way through
    leaves the old recording whole (it used to be deleted first)."""
    import tsreg_cli.sample

    group = tmp_path / "rope_straighten"
    shutil.copytree(REPO / "sample_data" / "rope_straighten" / "test_1", group / "test_1")
    before = snapshot(tmp_path)
    real = tsreg_cli.sample.write_sample

    def interrupted(sample: Any, folder: Path, tick: Callable[[], None]) -> Any:
        (folder / sample.filename).mkdir()
        (folder / sample.filename / "metadata.yaml").write_text("half")
        raise KeyboardInterrupt

    monkeypatch.setattr(tsreg_cli.sample, "write_sample", interrupted)
    argv = ["sample", "--out", str(tmp_path), "--only", "rope_straighten/test_1"]
    result = CliRunner().invoke(app, argv)
    assert result.exit_code == 130
    assert result.stderr.splitlines()[-1] == "tsreg sample: error: interrupted"
    after = snapshot(tmp_path)
    assert {k: v for k, v in after.items() if k.startswith("rope_straighten/test_1")} == {
        k: v for k, v in before.items() if k.startswith("rope_straighten/test_1")
    }
    assert not [k for k in after if "/." in k or k.startswith(".")]  # no temporary left
    assert real is not interrupted


@pytest.mark.parametrize("debug", ["", "1"])
def test_an_unexpected_exception_is_one_line(
    workspace: Path, monkeypatch: pytest.MonkeyPatch, debug: str
) -> None:
    import tsreg_cli.tangent

    def broken(*args: object) -> None:
        raise ZeroDivisionError("float division by zero")

    monkeypatch.setattr(tsreg_cli.tangent, "tangent_set", broken)
    monkeypatch.setenv("TSREG_DEBUG", debug)
    argv = ["tangent", str(workspace / "test.nodes.json"), "--out", str(workspace / "t.json")]
    before = snapshot(workspace)
    result = CliRunner().invoke(app, argv)
    assert result.exit_code == 1
    lines = result.stderr.splitlines()
    assert lines[-1].startswith(
        "tsreg tangent: error: internal error: ZeroDivisionError: float division by zero "
        "(please report"
    )
    if debug:
        assert "Traceback (most recent call last)" in result.stderr
    else:
        assert lines == [lines[-1]] and lines[-1].endswith("TSREG_DEBUG=1 shows the traceback)")
    assert snapshot(workspace) == before


def test_a_yaml_exponent_is_a_number_and_a_merge_key_may_be_overridden(tmp_path: Path) -> None:
    from tsreg_cli.fileio import load_model
    from tsreg_cli.models import BatchManifest

    path = write(tmp_path, "m.yaml", (
        "defaults:\n  registration: &r {tol: 1e-3, lam: 5}\n"
        "pairs:\n  - {name: a, train: t.bag, test: u.bag,\n"
        "     config: {registration: {<<: *r, lam: 7}}}\n"
    ))  # fmt: skip
    manifest = load_model(path, BatchManifest)
    assert manifest.defaults.registration == {"tol": 1e-3, "lam": 5}
    assert manifest.pairs[0].config.registration == {"tol": 1e-3, "lam": 7}
    assert json.loads(json.dumps(manifest.model_dump(mode="json")))["pairs"][0]["name"] == "a"
