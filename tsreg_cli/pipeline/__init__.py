"""Whole pairs through every stage, and the run folder they leave: the one layer besides the
commands that reads and writes files.

``folder`` defines the run folder's layout and reads and writes its files (:class:`RunFolder`);
``run`` runs a training/test pair into one (`tsreg run`, `tsreg batch`); ``summary`` computes
its summary.json from what a run holds in memory or a folder holds on disk (`tsreg summarize`).
"""

from tsreg_cli.pipeline.folder import (
    SPACE_ORDER,
    TEST_STATE,
    ExtractFolder,
    RunData,
    RunFiles,
    RunFolder,
    SpaceFiles,
    SpaceFolder,
    SpaceRun,
    ordered_spaces,
    step_figures,
)
from tsreg_cli.pipeline.run import (
    ExtractConfigs,
    RunSettings,
    Stage,
    StageReporter,
    experiment_name,
    run_pair,
    stage_names,
)
from tsreg_cli.pipeline.summary import space_summary, summarize

__all__ = [
    "SPACE_ORDER",
    "TEST_STATE",
    "ExtractConfigs",
    "ExtractFolder",
    "RunData",
    "RunFiles",
    "RunFolder",
    "RunSettings",
    "SpaceFiles",
    "SpaceFolder",
    "SpaceRun",
    "Stage",
    "StageReporter",
    "experiment_name",
    "ordered_spaces",
    "run_pair",
    "space_summary",
    "stage_names",
    "step_figures",
    "summarize",
]
