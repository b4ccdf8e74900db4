"""Fixtures of the fmpy harness: the built FMU and the plant crate's reference program.

`cargo xtask test` builds both and passes their paths in FMU_DIR and PLANT_TRAJECTORY; a run
without them fails (it does not skip), so the harness cannot pass without testing anything.
"""

import os
import sys
from pathlib import Path

import pytest

# The study script (examples/paper_scenario.py) holds what the harness shares with the main
# job: the paper's schedule, read from control/data/paper_faults.csv.
sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "examples"))


def _env_path(name: str) -> Path:
    value = os.environ.get(name)
    if not value:
        pytest.fail(f"{name} is not set: run the harness through `cargo xtask test`")
    path = Path(value)
    if not path.exists():
        pytest.fail(f"{name}={path} does not exist: run `cargo xtask fmu`")
    return path


@pytest.fixture(scope="session")
def aerostat_fmu() -> str:
    return str(_env_path("FMU_DIR") / "Aerostat.fmu")


@pytest.fixture(scope="session")
def plant_trajectory() -> Path:
    return _env_path("PLANT_TRAJECTORY")
