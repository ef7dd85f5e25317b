# SPDX-License-Identifier: BSD-3-Clause
"""Shared inputs of the Python tests: the bundled scans and the built tools (from ctest's environment)."""
import os
import subprocess
from pathlib import Path

import pytest

import octoray

DATA = Path(os.environ.get("OCTORAY_TEST_DATA", Path(__file__).resolve().parents[2] / "tests" / "data"))
OUSTER_GRAPH = DATA / "ouster-os1-128" / "scans.graph"
RESOLUTION_M = 0.2
MAX_RANGE_M = 30.0


def tool(variable):
    """Path of a built tool ctest names in `variable`; the test is skipped without it."""
    path = os.environ.get(variable)
    if not path:
        pytest.skip(f"{variable} is not set (run through ctest)")
    return path


def run(*args):
    subprocess.run([str(a) for a in args], check=True, stdout=subprocess.DEVNULL)


@pytest.fixture(scope="session")
def ouster_scans():
    return list(octoray.open_scans(OUSTER_GRAPH))


@pytest.fixture(scope="session")
def ouster_mapper(ouster_scans):
    mapper = octoray.Mapper(resolution=RESOLUTION_M, max_range=MAX_RANGE_M, backend="tbb")
    for origin, points in ouster_scans:
        mapper.insert(points, origin)
    return mapper
