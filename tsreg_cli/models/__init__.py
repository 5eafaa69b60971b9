"""Every file tsreg reads or writes, as pydantic models; `schemas/` is generated from these.

The names below are imported on first use (PEP 562): building a pydantic model costs a few
milliseconds, and a command should pay only for the files it reads and writes.
"""

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from tsreg_cli.models.base import TsregModel, Vec3
    from tsreg_cli.models.batch import BatchManifest
    from tsreg_cli.models.cell import Cell
    from tsreg_cli.models.extract_config import ExtractConfig
    from tsreg_cli.models.nodes import Demonstration, KeyFrame, NodeSet, Step
    from tsreg_cli.models.recording import RecordingTruth
    from tsreg_cli.models.registration import NonRigidField, Registration, RegistrationParams
    from tsreg_cli.models.report import PlanManifest, PlaybackReport
    from tsreg_cli.models.run import DemoScore, DemoSelection, RunSummary, SpaceSummary
    from tsreg_cli.models.tangent import TangentScaling, TangentSet
    from tsreg_cli.models.warp import RigidAlignment, Warp, WarpStep

    FILE_MODELS: dict[str, type[TsregModel]]

_HOMES = {
    "TsregModel": "base",
    "Vec3": "base",
    "BatchManifest": "batch",
    "Cell": "cell",
    "ExtractConfig": "extract_config",
    "Demonstration": "nodes",
    "KeyFrame": "nodes",
    "NodeSet": "nodes",
    "Step": "nodes",
    "RecordingTruth": "recording",
    "NonRigidField": "registration",
    "Registration": "registration",
    "RegistrationParams": "registration",
    "PlanManifest": "report",
    "PlaybackReport": "report",
    "DemoScore": "run",
    "DemoSelection": "run",
    "RunSummary": "run",
    "SpaceSummary": "run",
    "TangentScaling": "tangent",
    "TangentSet": "tangent",
    "RigidAlignment": "warp",
    "Warp": "warp",
    "WarpStep": "warp",
}

# Top-level file models, by the schema file name each is exported as.
_FILE_MODEL_NAMES = (
    "NodeSet",
    "Demonstration",
    "TangentSet",
    "Registration",
    "Warp",
    "Cell",
    "PlanManifest",
    "PlaybackReport",
    "RunSummary",
    "DemoSelection",
    "ExtractConfig",
    "RecordingTruth",
    "BatchManifest",
)


def __getattr__(name: str) -> Any:
    if name == "FILE_MODELS":
        return {n: __getattr__(n) for n in _FILE_MODEL_NAMES}
    if name not in _HOMES:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    module = importlib.import_module(f"{__name__}.{_HOMES[name]}")
    value = getattr(module, name)
    globals()[name] = value
    return value


__all__ = [
    "FILE_MODELS",
    "BatchManifest",
    "Cell",
    "DemoScore",
    "DemoSelection",
    "Demonstration",
    "ExtractConfig",
    "KeyFrame",
    "NodeSet",
    "NonRigidField",
    "PlanManifest",
    "PlaybackReport",
    "RecordingTruth",
    "Registration",
    "RegistrationParams",
    "RigidAlignment",
    "RunSummary",
    "SpaceSummary",
    "Step",
    "TangentScaling",
    "TangentSet",
    "TsregModel",
    "Vec3",
    "Warp",
    "WarpStep",
]
