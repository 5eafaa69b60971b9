"""The layout of a `tsreg run` folder, defined once: every path, and loading and saving its files.

    DIR/train/         demo.json, <state>.nodes.json, <state>.tangent.json  (tsreg extract, tangent)
    DIR/test/          <state>.nodes.json, <state>.tangent.json             (tsreg extract, tangent)
    DIR/demos/<k>/     demo.json, <state>.nodes.json, <state>.tangent.json  (tsreg run)
    DIR/selection.json                                                      (tsreg run)
    DIR/<space>/       registration.json                                    (tsreg register)
    DIR/<space>/       warp.json, warp.png or warp.step<K>.png per step     (tsreg warp --plot)
    DIR/<space>/plan/  manifest.json, <program>.LS per arm                  (tsreg plan --force)
    DIR/<space>/       report.json, playback.png                            (tsreg simulate)
    DIR/summary.json                                                        (tsreg summarize)

Every space warps onto and plays back on the test recording's first state, ``state_0``; a test
recording with more states observed the object after each step, and step k+1 is planned on
``state_k`` (closed loop). ``<program>`` is each arm's program name in the cell (TSREG_L,
TSREG_R by default). ``demos/`` and ``selection.json`` are there only when several training
recordings were given (``k`` counts them from 1 in the order given). `tsreg run`
writes the folder, `tsreg summarize`, `report`, `export` and `batch` read it, and the Makefile
pipelines (``pipelines.mk``) build the same files stage by stage.
"""

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple, TypeVar

from tsreg_cli.errors import InputFileError
from tsreg_cli.fileio import load_model, save_model, write_bytes, write_text
from tsreg_cli.models.base import TsregModel
from tsreg_cli.models.nodes import Demonstration, NodeSet
from tsreg_cli.models.registration import Registration, RegistrationParams, Space
from tsreg_cli.models.report import PlanManifest, PlaybackReport
from tsreg_cli.models.run import DemoSelection, RunSummary, SpaceSummary
from tsreg_cli.models.tangent import TangentSet
from tsreg_cli.models.warp import Warp
from tsreg_cli.plan.folder import MANIFEST

SPACE_ORDER: tuple[Space, ...] = ("tangent", "cartesian")
TEST_STATE = "state_0"
"""The test recording's first state: the object every space warps onto and plays back on."""


def state_name(k: int) -> str:
    """The name `tsreg extract` gives the k-th state (from 0): ``state_<k>``."""
    return f"state_{k}"


M = TypeVar("M", bound=TsregModel)


def step_figures(plot: Path, steps: int) -> list[Path]:
    """Where `tsreg warp --plot PLOT` puts its figures: PLOT for one step, else one per step,
    ``<stem>.step1<suffix>``, ``<stem>.step2<suffix>``, ..."""
    if steps == 1:
        return [plot]
    return [plot.with_stem(f"{plot.stem}.step{k}") for k in range(1, steps + 1)]


def _optional(path: Path, model: type[M]) -> M | None:
    return load_model(path, model) if path.is_file() else None


@dataclass(frozen=True)
class ExtractFolder:
    """``train/`` or ``test/``: what `tsreg extract` and `tsreg tangent` write."""

    root: Path

    def nodes(self, state: str) -> Path:
        return self.root / f"{state}.nodes.json"

    def tangent(self, state: str) -> Path:
        return self.root / f"{state}.tangent.json"

    @property
    def demonstration(self) -> Path:
        return self.root / "demo.json"

    def save_state(self, state: str, nodes: NodeSet, tangent: TangentSet) -> None:
        save_model(self.nodes(state), nodes)
        save_model(self.tangent(state), tangent)

    def save_demonstration(self, demonstration: Demonstration) -> None:
        save_model(self.demonstration, demonstration)

    def files(self, states: Iterable[str], *, demonstration: bool) -> set[Path]:
        """The files of ``states`` (and ``demo.json`` when ``demonstration``)."""
        found = {p for s in states for p in (self.nodes(s), self.tangent(s))}
        return (found | {self.demonstration}) if demonstration else found


class SpaceFiles(NamedTuple):
    """One space's results as `tsreg summarize` needs them (in memory in `tsreg run`)."""

    warp: Warp
    manifest: PlanManifest
    report: PlaybackReport


@dataclass(frozen=True)
class SpaceFolder:
    """``<space>/``: the registration, warp, plan and playback of one space."""

    root: Path

    @property
    def registration(self) -> Path:
        return self.root / "registration.json"

    @property
    def warp(self) -> Path:
        return self.root / "warp.json"

    def warp_pngs(self, steps: int) -> list[Path]:
        """One figure per step: ``warp.png``, or ``warp.step1.png`` ... for several steps."""
        return step_figures(self.root / "warp.png", steps)

    @property
    def plan(self) -> Path:
        """The folder `tsreg plan` writes: the manifest and the programs it names."""
        return self.root / "plan"

    @property
    def manifest(self) -> Path:
        return self.plan / MANIFEST

    def program(self, file: str) -> Path:
        """A program named in the manifest (``ProgramEntry.file``)."""
        return self.plan / file

    @property
    def report(self) -> Path:
        return self.root / "report.json"

    @property
    def playback_png(self) -> Path:
        return self.root / "playback.png"

    def save_warp(self, registration: Registration, warp: Warp, pngs: Sequence[bytes]) -> None:
        """The first step's registration, the warp and one PNG per step."""
        save_model(self.registration, registration)
        save_model(self.warp, warp)
        for path, data in zip(self.warp_pngs(len(warp.steps)), pngs, strict=True):
            write_bytes(path, data)

    def save_plan(self, files: Mapping[str, str]) -> None:
        """The plan's files, name -> text (``GatedPlan.files``)."""
        for name, text in files.items():
            write_text(self.plan / name, text)

    def save_playback(self, report: PlaybackReport, png: bytes) -> None:
        save_model(self.report, report)
        write_bytes(self.playback_png, png)

    def load_files(self) -> SpaceFiles:
        return SpaceFiles(
            load_model(self.warp, Warp),
            load_model(self.manifest, PlanManifest),
            load_model(self.report, PlaybackReport),
        )

    def files(self, steps: int, programs: Iterable[str]) -> set[Path]:
        """Every file of a space whose warp has ``steps`` steps and whose plan ``programs``."""
        fixed = {self.registration, self.warp, self.manifest, self.report, self.playback_png}
        return fixed | set(self.warp_pngs(steps)) | {self.program(p) for p in programs}


class RunFiles(NamedTuple):
    """What a run's summary is computed from."""

    demonstration: Demonstration
    test: NodeSet  # test/state_0.nodes.json
    spaces: dict[Space, SpaceFiles]  # tangent first
    test_states: tuple[NodeSet, ...] = ()  # every test/state_<k>.nodes.json, in order
    selection: DemoSelection | None = None  # selection.json, when several trainings were given


@dataclass(frozen=True)
class SpaceRun:
    """One space's files of a run, as the report and the export read them."""

    summary: SpaceSummary
    warp: Warp
    playback: PlaybackReport | None
    manifest: PlanManifest | None


@dataclass(frozen=True)
class RunData:
    """Everything the report and the export read from one run folder."""

    name: str  # the folder's name
    summary: RunSummary
    demonstration: Demonstration | None  # train/demo.json
    spaces: dict[Space, SpaceRun]
    params: RegistrationParams | None = None  # registration.json's (Cartesian's when there)


def ordered_spaces(run: RunData) -> dict[Space, SpaceRun]:
    """The run's spaces, tangent first."""
    return {s: run.spaces[s] for s in SPACE_ORDER if s in run.spaces}


@dataclass(frozen=True)
class RunFolder:
    """A `tsreg run` folder rooted at ``root`` (see the module docstring for the layout).

    ``RunFolder(Path())`` gives the paths relative to the run folder.
    """

    root: Path

    @property
    def train(self) -> ExtractFolder:
        return ExtractFolder(self.root / "train")

    @property
    def test(self) -> ExtractFolder:
        return ExtractFolder(self.root / "test")

    @property
    def test_state(self) -> Path:
        return self.test.nodes(TEST_STATE)

    def demo(self, k: int) -> ExtractFolder:
        """``demos/<k>/``: the k-th (from 1) of several training recordings."""
        return ExtractFolder(self.root / "demos" / str(k))

    @property
    def selection(self) -> Path:
        return self.root / "selection.json"

    def test_states(self) -> list[NodeSet]:
        """Every ``test/state_<k>.nodes.json``, k = 0, 1, ... while they exist."""
        states: list[NodeSet] = []
        while self.test.nodes(state_name(len(states))).is_file():
            states.append(load_model(self.test.nodes(state_name(len(states))), NodeSet))
        return states

    def space(self, space: Space) -> SpaceFolder:
        return SpaceFolder(self.root / space)

    @property
    def summary(self) -> Path:
        return self.root / "summary.json"

    def save_summary(self, summary: RunSummary) -> None:
        save_model(self.summary, summary)

    def load_summary(self) -> RunSummary:
        return load_model(self.summary, RunSummary)

    def files(
        self,
        *,
        train_states: Iterable[str],
        test_states: Iterable[str],
        spaces: Iterable[Space],
        steps: int,
        programs: Iterable[str],
        demo_states: Sequence[Iterable[str]] = (),
    ) -> set[Path]:
        """Every file of a complete run folder whose recordings have ``train_states`` and
        ``test_states``, whose warps have ``steps`` steps and whose plans ``programs`` (.LS
        file names); ``demo_states``: the states of each of several training recordings."""
        found = self.train.files(train_states, demonstration=True)
        found |= self.test.files(test_states, demonstration=False)
        for k, states in enumerate(demo_states, start=1):
            found |= self.demo(k).files(states, demonstration=True)
        if demo_states:
            found.add(self.selection)
        names = list(programs)
        for space in spaces:
            found |= self.space(space).files(steps, names)
        return found | {self.summary}

    def load_files(self) -> RunFiles:
        """The training, the test state and every space that has a ``report.json``."""
        spaces = {s: self.space(s) for s in SPACE_ORDER if self.space(s).report.is_file()}
        if not spaces:
            reports = " nor ".join(str(self.space(s).report) for s in SPACE_ORDER)
            raise InputFileError(f"{self.root}: neither {reports} exists; run `tsreg simulate`")
        return RunFiles(
            load_model(self.train.demonstration, Demonstration),
            load_model(self.test_state, NodeSet),
            {s: folder.load_files() for s, folder in spaces.items()},
            tuple(self.test_states()),
            _optional(self.selection, DemoSelection),
        )

    def load_run(self) -> RunData:
        """The summary, each of its spaces' warp and, when present, playback report, manifest
        and the training; a missing folder, summary or warp is an InputFileError (exit 2)."""
        if not self.root.is_dir():
            raise InputFileError(f"{self.root}: not a run folder (no such directory)")
        if not self.summary.is_file():
            raise InputFileError(
                f"{self.root}: not a run folder: no {self.summary.name} (run `tsreg run` first)"
            )
        summary = self.load_summary()
        spaces = [entry.space for entry in summary.spaces]
        chosen = "cartesian" if "cartesian" in spaces else spaces[0]
        registration = _optional(self.space(chosen).registration, Registration)
        return RunData(
            name=self.root.resolve().name,
            summary=summary,
            demonstration=_optional(self.train.demonstration, Demonstration),
            spaces={entry.space: self._space_run(entry) for entry in summary.spaces},
            params=registration.params if registration is not None else None,
        )

    def _space_run(self, entry: SpaceSummary) -> SpaceRun:
        folder = self.space(entry.space)
        if not folder.warp.is_file():
            raise InputFileError(f"{folder.warp}: missing ({entry.space} space of {self.summary})")
        return SpaceRun(
            summary=entry,
            warp=load_model(folder.warp, Warp),
            playback=_optional(folder.report, PlaybackReport),
            manifest=_optional(folder.manifest, PlanManifest),
        )
