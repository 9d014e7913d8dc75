"""Test configuration: hypothesis runs derandomized by default, so the suite
(and CI) is reproducible; `pytest --hypothesis-profile=explore` searches afresh;
`HYPOTHESIS_PROFILE=fuzz` is the long fuzz run of tests/test_fuzz.py (by hand,
docs/format.md): fresh random inputs, thousands of examples."""
import os
import sys

from hypothesis import HealthCheck, settings

sys.path.insert(0, os.path.dirname(__file__))  # the test helpers (mechgen, graspgen)

settings.register_profile("default", derandomize=True, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("explore", derandomize=False, deadline=None, max_examples=200,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("fuzz", derandomize=False, deadline=None, max_examples=3000,
                          suppress_health_check=list(HealthCheck))
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))
