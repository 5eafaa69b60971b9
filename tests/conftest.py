"""What every test shares: Hypothesis draws the same examples on every run and on every
machine (derandomized, no example database in the work tree), and none of its checks depends on
how fast or how loaded the machine is (no deadline, no too-slow health check)."""

from hypothesis import HealthCheck, settings

settings.register_profile(
    "tsreg",
    derandomize=True,
    database=None,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile("tsreg")
