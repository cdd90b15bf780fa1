import os
import sys

import matplotlib

matplotlib.use("Agg")

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "bench"))

import pytest


def pytest_configure(config):
    config.addinivalue_line("markers", "slow: a long test, skipped unless SWARMC_SLOW=1")


def pytest_collection_modifyitems(config, items):
    """Tests marked ``slow`` run only with SWARMC_SLOW=1 (CI's budget keeps them out by default)."""
    if os.environ.get("SWARMC_SLOW") == "1":
        return
    skip = pytest.mark.skip(reason="slow (set SWARMC_SLOW=1 to run it)")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip)


@pytest.fixture(scope="session")
def client():
    """A real Dask LocalCluster (2 worker processes, one thread each), shared by the executor tests:
    each leaves it as it found it (no hook installed, no task left running)."""
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()
