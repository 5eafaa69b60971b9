"""`tsreg run`: extract the recordings, then warp, plan and play back in each space.

The output folder is a :class:`RunFolder`: every intermediate file under the name the stage
command that makes it uses, so any stage can be re-run alone. Each space's playback is the one
`tsreg simulate` does on the written plan: the programs parsed back from the .LS text, the test
state and the manifest's targets. Everything is deterministic: the same inputs give
byte-identical files.

Several training recordings: each is extracted into ``demos/<k>/``, ranked against the test
state (:mod:`~tsreg_cli.pipeline.select`) and the best becomes ``train/``. A test recording with
several states (the object observed after each executed step) is run closed loop: step k+1 is
planned on the state observed after step k, and on the previous step's prediction only where no
state was observed (or with ``loop="open"``).
"""

from collections.abc import Callable, Sequence
from contextlib import AbstractContextManager, nullcontext
from pathlib import Path
from typing import Literal, NamedTuple

from tsreg_cli.errors import RecordingError, TsregError, UsageError, prefixed
from tsreg_cli.extract import Extraction, check_recording_path, extract
from tsreg_cli.fileio import atomic_directory, load_model, save_model
from tsreg_cli.models.cell import Cell
from tsreg_cli.models.extract_config import ExtractConfig
from tsreg_cli.models.nodes import Demonstration, NodeSet
from tsreg_cli.models.registration import RegistrationParams, Space
from tsreg_cli.models.report import PlaybackReport
from tsreg_cli.models.run import DemoSelection, RunSummary
from tsreg_cli.models.tangent import TangentScaling
from tsreg_cli.models.warp import Warp
from tsreg_cli.pipeline.folder import (
    TEST_STATE,
    ExtractFolder,
    RunFiles,
    RunFolder,
    SpaceFiles,
    SpaceFolder,
)
from tsreg_cli.pipeline.select import rank_demonstrations
from tsreg_cli.pipeline.summary import summarize
from tsreg_cli.plan.folder import plan_goal
from tsreg_cli.plan.gate import GatedPlan, gate
from tsreg_cli.plotting import png_bytes
from tsreg_cli.registration import to_model
from tsreg_cli.simulate.playback import play_back
from tsreg_cli.tangent import tangent_set
from tsreg_cli.warp import warp_demonstration

SPACE_STAGES = ("warp", "plan", "simulate")


class Stage(NamedTuple):
    """One stage of a run, as progress reports name it."""

    number: int  # from 1, over every stage this run does
    total: int
    name: str  # "extract train", "extract test", "warp tangent", "plan cartesian", ...
    detail: str  # the recording it reads; empty for the stages of a space


StageReporter = Callable[[Stage], AbstractContextManager[object]]
"""``with on_stage(stage):`` encloses the stage's work, from its start to its files written."""


def stage_names(spaces: Sequence[Space], trains: int = 1) -> list[str]:
    """The stages of a run over ``spaces``, in order: the extractions (and, with several
    training recordings, the choice among them), then each space's."""
    extract = (
        ["extract train"] if trains == 1 else [f"extract train {k}" for k in range(1, trains + 1)]
    )
    select = [] if trains == 1 else ["select demonstration"]
    return [*extract, "extract test", *select, *(f"{s} {p}" for p in spaces for s in SPACE_STAGES)]


def _quiet(stage: Stage) -> AbstractContextManager[object]:
    return nullcontext()


LoopChoice = Literal["closed", "open"]


class ExtractConfigs(NamedTuple):
    """A config for each recording of a pair."""

    train: ExtractConfig
    test: ExtractConfig


class RunSettings(NamedTuple):
    """What a run is configured with besides its recordings."""

    extract: ExtractConfig | ExtractConfigs  # one for both recordings, or one each
    cell: Cell
    params: RegistrationParams
    loop: LoopChoice = "closed"  # open: ignore the test's states after the first


class Pair(NamedTuple):
    demonstration: Demonstration
    test: NodeSet  # the test recording's first state
    observed: tuple[NodeSet | None, ...] = ()  # per step, the state observed before it


def _save_states(folder: ExtractFolder, result: Extraction, scaling: TangentScaling) -> None:
    for name, state in zip(result.names, result.states, strict=True):
        anchor = state.pinned[0] if state.pinned else 0
        folder.save_state(name, state, tangent_set(state, anchor, scaling))


def _extract_train(train: Path, config: ExtractConfig) -> tuple[Extraction, Demonstration]:
    trained = extract(train, config)
    if trained.demonstration is None:
        raise RecordingError(
            f"{train}: no demonstration in the training recording (no key-frame markers)"
        )
    return trained, trained.demonstration


def _extract_test(test: Path, config: ExtractConfig) -> Extraction:
    tested = extract(test, config)
    if tested.names[0] != TEST_STATE:
        raise RecordingError(f"{test}: expected its first state to be named {TEST_STATE}")
    if tested.demonstration is not None:
        raise RecordingError(
            f"{test}: the test recording has key-frame markers; it should observe the object "
            "only (state markers)"
        )
    return tested


def observations(
    states: Sequence[NodeSet], steps: int, loop: LoopChoice, test: Path
) -> tuple[NodeSet | None, ...]:
    """Per step, the test state observed before it (None for the first and unobserved ones)."""
    if len(states) > steps + 1:
        raise RecordingError(
            f"{test}: {len(states)} states, but the demonstration has {steps} step(s): at most "
            f"{steps + 1} (one before each step and one after the last)"
        )
    if loop == "open":
        return ()
    return (None, *states[1:steps])


def _warp_stage(
    space: Space, pair: Pair, folder: SpaceFolder, params: RegistrationParams, run_name: str
) -> Warp:
    from tsreg_cli.warp.plot import warp_figure

    warp, outcomes = warp_demonstration(
        pair.demonstration, pair.test, space, params=params, observed=pair.observed
    )
    steps = len(warp.steps)
    pngs = [
        png_bytes(
            warp_figure(space, step, warped, outcome, run=run_name, step_number=k, steps=steps)
        )
        for k, (step, warped, outcome) in enumerate(
            zip(pair.demonstration.steps, warp.steps, outcomes, strict=True), start=1
        )
    ]
    folder.save_warp(to_model(outcomes[0], params), warp, pngs)
    return warp


def _plan_stage(warp: Warp, folder: SpaceFolder, cell: Cell) -> GatedPlan:
    gated = gate(warp, cell, force=True)
    folder.save_plan(gated.files)
    return gated


def _simulate_stage(
    gated: GatedPlan, pair: Pair, folder: SpaceFolder, cell: Cell, run_name: str
) -> PlaybackReport:
    from tsreg_cli.simulate.plot import playback_figure

    # what `tsreg simulate PLAN --test test/state_0.nodes.json` plays back, with the same inputs
    targets = gated.manifest.targets
    playback = play_back(gated.programs, cell, pair.test, plan_goal(gated.manifest))
    space = gated.manifest.space
    figure = playback_figure(
        playback, pair.test, targets, cell.tolerances, run=run_name, space=space
    )
    png = png_bytes(figure)
    folder.save_playback(playback.report, png)
    return playback.report


class _Stages(NamedTuple):
    names: list[str]
    on_stage: StageReporter

    def __call__(self, name: str, detail: str = "") -> AbstractContextManager[object]:
        return self.on_stage(Stage(self.names.index(name) + 1, len(self.names), name, detail))


def _space_run(
    space: Space,
    pair: Pair,
    folder: RunFolder,
    *,
    cell: Cell,
    params: RegistrationParams,
    stage: _Stages,
    run_name: str,
) -> SpaceFiles:
    target = folder.space(space)
    with stage(f"warp {space}"):
        warp = _warp_stage(space, pair, target, params, run_name)
    with stage(f"plan {space}"):
        gated = _plan_stage(warp, target, cell)
    with stage(f"simulate {space}"):
        report = _simulate_stage(gated, pair, target, cell, run_name)
    return SpaceFiles(warp, gated.manifest, report)


class _Training(NamedTuple):
    recording: Path
    extraction: Extraction
    demonstration: Demonstration


def _save_training(folder: ExtractFolder, trained: _Training, scaling: TangentScaling) -> None:
    _save_states(folder, trained.extraction, scaling)
    folder.save_demonstration(trained.demonstration)


def _choose(
    trained: list[_Training], test: tuple[Path, NodeSet], folder: RunFolder, settings: RunSettings
) -> _Training:
    """Rank the trainings against the test state; save ``demos/``, ``selection.json`` and the
    best as ``train/``."""
    best, selection = rank_demonstrations(
        [t.demonstration for t in trained],
        [str(t.recording) for t in trained],
        test[1],
        str(test[0]),
        settings.params,
    )
    scaling = settings.params.scaling
    for k, training in enumerate(trained, start=1):
        _save_training(folder.demo(k), training, scaling)
    save_model(folder.selection, selection)
    _save_training(folder.train, trained[best], scaling)
    return trained[best]


def _extract_inputs(
    trains: Sequence[Path], test: Path, folder: RunFolder, settings: RunSettings, stage: _Stages
) -> tuple[Pair, Path]:
    """Extract every recording; the pair to warp and the training recording it comes from."""
    config, scaling = settings.extract, settings.params.scaling
    configs = config if isinstance(config, ExtractConfigs) else ExtractConfigs(config, config)
    trained: list[_Training] = []
    for k, train in enumerate(trains, start=1):
        with stage("extract train" if len(trains) == 1 else f"extract train {k}", str(train)):
            trained.append(_Training(train, *_extract_train(train, configs.train)))
            if len(trains) == 1:
                _save_training(folder.train, trained[0], scaling)
    with stage("extract test", str(test)):
        tested = _extract_test(test, configs.test)
        _save_states(folder.test, tested, scaling)
    chosen = trained[0]
    if len(trains) > 1:
        with stage("select demonstration"):
            chosen = _choose(trained, (test, tested.states[0]), folder, settings)
    steps = len(chosen.demonstration.steps)
    observed = observations(tested.states, steps, settings.loop, test)
    return Pair(chosen.demonstration, tested.states[0], observed), chosen.recording


def experiment_name(train: Path, test: Path) -> str:
    """``<scene>/<test>`` from the recordings' paths (``rope_straighten/test_1``)."""
    scene = train.resolve().parent.name
    return f"{scene}/{test.name.removesuffix(test.suffix) if test.suffix else test.name}"


def run_pair(
    train: Path | Sequence[Path],
    test: Path,
    out: Path,
    spaces: Sequence[Space],
    settings: RunSettings,
    *,
    experiment: str = "",
    on_stage: StageReporter = _quiet,
) -> RunSummary:
    """Run every stage on a training recording (or the best of several) and a test recording
    into the run folder ``out``.

    Files appear in ``out`` only when the whole run succeeded. A path that cannot be a
    recording is refused before the first stage.
    """
    trains = [train] if isinstance(train, Path) else list(train)
    if not spaces:
        raise UsageError("no space to run: give tangent, cartesian or both")
    if not trains:
        raise UsageError("no training recording to run")
    for recording in (*trains, test):  # nothing is done when one is missing or no recording
        check_recording_path(recording)
    stage = _Stages(stage_names(spaces, len(trains)), on_stage)
    run_name = experiment or experiment_name(trains[0], test)
    with atomic_directory(out) as tmp:
        folder = RunFolder(tmp)
        pair, source = _extract_inputs(trains, test, folder, settings, stage)
        results = {}
        for space in spaces:
            try:
                results[space] = _space_run(
                    space, pair, folder, cell=settings.cell, params=settings.params, stage=stage,
                    run_name=run_name,
                )  # fmt: skip
            except TsregError as exc:  # of its own class: the space's failure keeps its exit code
                raise prefixed(exc, f"{experiment or test}: {space} space") from None
        files = RunFiles(
            pair.demonstration,
            pair.test,
            results,
            tuple(folder.test_states()),
            _selection(folder),
        )
        summary = summarize(files, experiment=run_name, train=str(source), test=str(test))
        folder.save_summary(summary)
    return summary


def _selection(folder: RunFolder) -> DemoSelection | None:
    return load_model(folder.selection, DemoSelection) if folder.selection.is_file() else None
