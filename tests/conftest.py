"""Shared pytest configuration.

Slow validation cases carry ``@pytest.mark.slow``; they are skipped unless ``--runslow`` is
given or ``EXUDRILL_RUN_SLOW=1`` is set.  CI runs the fast representative subset.
"""

import importlib.util
import os
from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")


def pytest_addoption(parser):
    parser.addoption("--runslow", action="store_true", default=False,
                     help="also run tests marked slow (long validation cases)")


def pytest_collection_modifyitems(config, items):
    if config.getoption("--runslow") or os.environ.get("EXUDRILL_RUN_SLOW") == "1":
        return
    skip_slow = pytest.mark.skip(reason="slow validation case: run with --runslow")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip_slow)


@pytest.fixture(scope="session")
def load_example():
    """``load_example("custom_component/shock_sub.py")``: a script of ``examples/`` as a module."""
    root = Path(__file__).resolve().parents[1] / "examples"

    def load(relative_path):
        path = root / relative_path
        spec = importlib.util.spec_from_file_location(f"example_{path.stem}", path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        return module

    return load
