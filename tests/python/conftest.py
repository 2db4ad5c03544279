"""Shared fixtures of the Python test-suite."""

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

import fmu_helpers as fh  # noqa: E402


def missing_fmu_message(path: Path) -> str:
    return (f"The FMU under test does not exist: {path}\n"
            "Build and package it first (the packaging step writes "
            "target/fmu/TwoAxleRailVehicle.fmu), or point RAILSIM_FMU at an FMU.")


@pytest.fixture(scope="session")
def fmu_file(tmp_path_factory) -> fh.FmuFile:
    """The extracted FMU with its model description (fails if it is missing)."""
    path = fh.fmu_path()
    if not path.is_file():
        pytest.fail(missing_fmu_message(path), pytrace=False)
    return fh.FmuFile.open(path, str(tmp_path_factory.mktemp("fmu")))


@pytest.fixture(scope="session")
def fmu3_file(tmp_path_factory) -> fh.FmuFile:
    """The extracted FMI 3.0 edition (fails if it is missing)."""
    path = fh.fmu3_path()
    if not path.is_file():
        pytest.fail(missing_fmu_message(path).replace("TwoAxleRailVehicle.fmu", "TwoAxleRailVehicle-fmi3.fmu"), pytrace=False)
    return fh.FmuFile.open(path, str(tmp_path_factory.mktemp("fmu3")))


def instances(make_one):
    """A fixture's body: a factory of fresh instances (``make_one(**kw)``), all freed at the end of the test."""
    made = []

    def make(**kw):
        inst = make_one(**kw)
        made.append(inst)
        return inst

    yield make
    for inst in made:
        try:
            inst.free()
        except Exception:   # a crashed instance must not hide the test result
            pass


@pytest.fixture
def instance(fmu_file):
    """Factory of fresh instances, all freed at the end of the test."""
    yield from instances(lambda **kw: fh.Instance(fmu_file, **kw))


@pytest.fixture
def instance3(fmu3_file):
    """Factory of fresh instances of the FMI 3.0 edition (Model Exchange with me=True), freed at the end."""
    yield from instances(lambda me=False, **kw: (fh.MeInstance3 if me else fh.Instance3)(fmu3_file, **kw))


# ---------------------------------------------------------------- all FMUs
# Every FMU of the workspace, for the conformance tests that hold for each
# (tests/python/test_fmu_conformance.py). The companions sit next to the vehicle.
FMU_NAMES = ["TwoAxleRailVehicle", "SkyhookController", "Coupler", "TrackLine"]


@pytest.fixture(scope="session")
def fmu_files(tmp_path_factory):
    """name -> extracted FmuFile, opened once per session on first use."""
    opened = {}

    def get(name):
        if name not in opened:
            path = fh.fmu_path() if name == "TwoAxleRailVehicle" else fh.companion_path(name)
            if not path.is_file():
                pytest.fail(missing_fmu_message(path), pytrace=False)
            opened[name] = fh.FmuFile.open(path, str(tmp_path_factory.mktemp(name)))
        return opened[name]

    return get


@pytest.fixture(params=FMU_NAMES)
def any_fmu(request, fmu_files):
    """Each FMU of the workspace in turn."""
    return fmu_files(request.param)
