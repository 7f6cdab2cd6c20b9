"""Shared fixtures: the FMUs under test.

``FISH_FMU`` (``CONTROLLER_FMU``) names the FMU to test; without it the
tests build the current tree's FMU with the packager (through
:func:`fishtools.fmu.build_fmu`, quick when it is up to date), so they
never test a stale archive.
"""

import os
from pathlib import Path

import pytest

from fishtools.fmu import FishFMU, build_fmu


@pytest.fixture(scope="session")
def fmu_path() -> Path:
    named = os.environ.get("FISH_FMU")
    if named:
        path = Path(named)
        assert path.is_file(), f"FISH_FMU={named} does not exist"
        return path
    return build_fmu()


@pytest.fixture(scope="session")
def defaults(fmu_path) -> dict:
    """Start values of every Real parameter and input, from the FMU."""
    with FishFMU(fmu_path) as fish:
        return {name: fish.start_value(name) for name, v in fish.variables.items()
                if v.type == "Real" and v.start is not None}


@pytest.fixture(scope="session")
def controller_path(fmu_path) -> Path:
    named = os.environ.get("CONTROLLER_FMU")
    if named:
        path = Path(named)
        assert path.is_file(), f"CONTROLLER_FMU={named} does not exist"
        return path
    return build_fmu(model="controller")


@pytest.fixture(scope="session")
def fmi3_path() -> Path:
    """fish_fmi3.fmu: ``FISH_FMI3_FMU``, else built with the packager."""
    named = os.environ.get("FISH_FMI3_FMU")
    if named:
        path = Path(named)
        assert path.is_file(), f"FISH_FMI3_FMU={named} does not exist"
        return path
    return build_fmu(model="fish_fmi3")


@pytest.fixture(scope="session")
def link_archive():
    """``link_archive(n)``: the fish with n tail links, ``fish<n>links.fmu``,
    built once per session for linux64 (``--links n``)."""
    built: dict[int, Path] = {}

    def archive(n: int) -> Path:
        if n not in built:
            built[n] = build_fmu(links=n, platforms=["linux64"])
        return built[n]

    return archive
