"""A plan folder as `tsreg plan` writes it: ``manifest.json`` and the .LS programs it names, with
the programs those CALL (``NAME.LS`` beside them, read the same way)."""

from pathlib import Path
from typing import NamedTuple

from tsreg_cli.errors import InputFileError
from tsreg_cli.fanuc.frames import user_frame_values
from tsreg_cli.fanuc.parser import LsSyntaxError, parse_ls
from tsreg_cli.fanuc.program import Program
from tsreg_cli.fileio import load_model
from tsreg_cli.files.guard import protect
from tsreg_cli.files.reading import MAX_INPUT_BYTES, read_bounded
from tsreg_cli.models.cell import Arm, Cell
from tsreg_cli.models.nodes import NodeSet
from tsreg_cli.models.report import PlanManifest
from tsreg_cli.simulate.verdict import Goal

MANIFEST = "manifest.json"

MAX_PROGRAM_BYTES = MAX_INPUT_BYTES
"""The largest .LS file read (a plan's program is a few kB)."""


class PlanFolder(NamedTuple):
    """The manifest, each arm's program parsed from its .LS file, and every program they CALL
    (by name, the arms' own among them when called)."""

    manifest: PlanManifest
    programs: dict[Arm, Program]
    called: dict[str, Program]


def read_program(path: Path) -> Program:
    """Parse the .LS file ``path``; an :class:`InputFileError` names the file and the line.

    The file becomes an input of the running command: no output may overwrite it."""
    return _read(path)[0]


def _read(path: Path) -> tuple[Program, list[int]]:
    """The program of ``path`` and the file line of each of its instructions."""
    protect(path)
    data = read_bounded(
        path, limit=MAX_PROGRAM_BYTES, expected="a .LS file", what="a .LS program", pipes=False
    )
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise InputFileError(
            f"{path}: line {line}: byte 0x{data[exc.start]:02x} is not UTF-8 text "
            "(a .LS program is ASCII text)"
        ) from None
    try:
        return parse_ls(text)
    except LsSyntaxError as exc:
        raise InputFileError(f"{path}: {exc}") from None


def program_file(folder: Path, name: str) -> Path | None:
    """``NAME.LS`` in ``folder`` (the extension in any case), None when there is none."""
    exact = folder / f"{name}.LS"
    if exact.is_file():
        return exact
    wanted = f"{name}.LS"
    return next((p for p in sorted(folder.iterdir()) if p.name.upper() == wanted), None)


def read_called(folder: Path, roots: dict[Path, tuple[Program, list[int]]]) -> dict[str, Program]:
    """Every program the ``roots`` (file -> its program and lines) CALL, directly or through
    others, read from ``folder``; a CALL of a program without its file is refused at its line."""
    loaded = {program.name: program for program, _ in roots.values()}
    pending = list(roots.items())
    while pending:
        path, (program, lines) = pending.pop()
        for k, name in program.calls():
            if name in loaded:
                continue
            found = program_file(folder, name)
            if found is None:
                raise InputFileError(
                    f"{path}: line {lines[k]}: CALL {name}: expected the program in "
                    f"{folder / (name + '.LS')}, there is no such file"
                )
            called = _read(found)
            if called[0].name != name:
                raise InputFileError(
                    f"{found}: /PROG {called[0].name}, but {path} line {lines[k]} calls it "
                    f"as {name}"
                )
            loaded[name] = called[0]
            pending.append((found, called))
    return loaded


def read_plan(folder: Path) -> PlanFolder:
    """The plan in ``folder``: its manifest and the programs it names, parsed from their text
    (a program edited by hand is read the same way)."""
    path = folder / MANIFEST
    manifest = load_model(path, PlanManifest)
    programs: dict[Arm, Program] = {}
    roots: dict[Path, tuple[Program, list[int]]] = {}
    for k, entry in enumerate(manifest.programs):
        read = _read(folder / entry.file)
        program = read[0]
        if program.name != entry.program:
            raise InputFileError(
                f"{path}: programs[{k}].program is {entry.program} but {entry.file} is "
                f"/PROG {program.name}"
            )
        programs[entry.arm] = program
        roots[folder / entry.file] = read
    return PlanFolder(manifest, programs, read_called(folder, roots))


def plan_goal(manifest: PlanManifest) -> Goal:
    """What the plan's programs are for, as the playback judges them."""
    return Goal(list(manifest.targets), [dict(step) for step in manifest.grasp_nodes])


def check_cell(manifest: PlanManifest, cell: Cell, path: Path) -> None:
    """The plan was made for ``cell``: its arms' frames are the ones the manifest says to teach."""
    for k, entry in enumerate(manifest.programs):
        arm = cell.arm(entry.arm)
        made = (entry.uframe_num, entry.uframe, entry.utool_num, entry.utool, entry.program)
        here = (arm.uframe, user_frame_values(arm), arm.utool, cell.tcp_mm, arm.program)
        if made != here:
            raise InputFileError(
                f"{path}: programs[{k}] ({entry.arm} arm) was planned for UFRAME {made[0]} "
                f"{made[1]}, UTOOL {made[2]} {made[3]}, /PROG {made[4]}; the cell has UFRAME "
                f"{here[0]} {here[1]}, UTOOL {here[2]} {here[3]}, /PROG {here[4]}"
            )


def check_test(manifest: PlanManifest, test: NodeSet, path: Path) -> None:
    """The plan was made for a test object like ``test`` (read from ``path``): its targets have
    the test object's node count."""
    counts = sorted({len(target.nodes) for target in manifest.targets})
    if counts and counts != [len(test.nodes)]:
        raise InputFileError(
            f"{path}: the test object has {len(test.nodes)} nodes but the plan's targets have "
            f"{' or '.join(map(str, counts))}: is it the test state the plan was made for?"
        )
