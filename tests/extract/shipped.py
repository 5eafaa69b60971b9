"""What `extract` makes of a shipped recording (sample_data/) with its folder's extract.yaml,
extracted once per test run for every xdist worker (tests/shared.py)."""

from pathlib import Path

from tests.shared import Shared
from tsreg_cli.extract import Extraction, extract
from tsreg_cli.fileio import load_model
from tsreg_cli.models.extract_config import ExtractConfig

SAMPLE_DATA = Path(__file__).resolve().parents[2] / "sample_data"


def shipped_extraction(shared: Shared, name: str) -> Extraction:
    """``name``: the recording under sample_data/, e.g. ``rope_knot/train.bag``."""
    path = SAMPLE_DATA / name

    def compute() -> Extraction:
        return extract(path, load_model(path.parent / "extract.yaml", ExtractConfig))

    return shared.value(f"shipped/{name}", compute)
