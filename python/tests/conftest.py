import os
import pathlib

import pytest


@pytest.fixture(scope="session")
def source_dir():
    return pathlib.Path(os.environ.get("BEAMGUIDE_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("BEAMGUIDE_CLI")
    if not path:
        pytest.fail("BEAMGUIDE_CLI is not set (run through ctest)")
    return path
