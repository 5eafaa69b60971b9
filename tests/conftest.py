"""What every test shares: the items several tests read, made once per test run for every
xdist worker (tests/shared.py); and Hypothesis drawing the same examples on every run and every
machine (derandomized, no example database in the work tree), with none of its checks depending
on how fast or how loaded the machine is (no deadline, no too-slow health check)."""

import pytest
from hypothesis import HealthCheck, settings

from tests.shared import Shared, shared_root

settings.register_profile(
    "tsreg",
    derandomize=True,
    database=None,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile("tsreg")


@pytest.fixture(scope="session")
def shared(tmp_path_factory: pytest.TempPathFactory) -> Shared:
    """What several tests read, made once per run for every xdist worker (tests/shared.py)."""
    return Shared(shared_root(tmp_path_factory))
