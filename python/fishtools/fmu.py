"""Finding, opening and stepping fish.fmu through fmpy's FMU2Slave.

The FMU is used as any importer would use it: its modelDescription.xml is
read with fmpy, the archive is extracted, and the FMI 2.0 Co-Simulation
functions are called through :class:`fmpy.fmi2.FMU2Slave`.

Which FMU: an explicit path, else the environment variable ``FISH_FMU``,
else ``target/fmu/fish.fmu`` in the repository (what
``cargo run --release -p fmu`` writes; with ``CARGO_TARGET_DIR`` set the
packager writes ``$CARGO_TARGET_DIR/fmu/fish.fmu`` instead, and
:func:`build_fmu` returns that path).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

#: The repository root (this file is python/fishtools/fmu.py).
REPO_ROOT = Path(__file__).resolve().parents[2]

#: Where the packager writes the FMU with the default target directory.
DEFAULT_FMU = REPO_ROOT / "target" / "fmu" / "fish.fmu"


def resolve_fmu(path: str | os.PathLike | None = None) -> Path:
    """The FMU to use: ``path``, else ``$FISH_FMU``, else :data:`DEFAULT_FMU`.

    Raises FileNotFoundError, saying how to build it, when the file is
    missing.
    """
    if path is None:
        path = os.environ.get("FISH_FMU") or DEFAULT_FMU
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(
            f"{path} does not exist: build it with `cargo run --release -p fmu` "
            "at the repository root, or name an FMU with --fmu or FISH_FMU"
        )
    return path


def build_fmu(
    quiet: bool = True,
    model: str = "fish",
    links: int | None = None,
    platforms: list[str] | None = None,
) -> Path:
    """Builds fish.fmu (or, with ``model="controller"``, controller.fmu;
    with ``model="fish_fmi3"`` or ``"controller_fmi3"`` their FMI 3.0
    archives) with the
    packager and returns its path.

    Runs ``cargo run --release -p fmu --bin <model>`` at the repository
    root (the same target directory rules as cargo: ``CARGO_TARGET_DIR``
    holds); the packager prints the archive's path on its last line of
    output. ``links`` builds the fish with that many tail links instead
    (``fish<n>links.fmu``, ``--links``); ``platforms`` limits the archive
    to those platforms (``--platforms``, every platform by default).
    """
    if model not in ("fish", "controller", "fish_fmi3", "controller_fmi3"):
        raise ValueError(
            f"the packager builds fish, controller, fish_fmi3 or controller_fmi3, not {model!r}"
        )
    if links is not None and model != "fish":
        raise ValueError("only the fish has a number of tail links")
    cmd = ["cargo", "run", "--release", "-p", "fmu", "--bin", model, "--"]
    if quiet:
        cmd.insert(3, "-q")
    if links is not None:
        cmd += ["--links", str(links)]
    if platforms:
        cmd += ["--platforms", ",".join(platforms)]
    out = subprocess.run(
        cmd, cwd=REPO_ROOT, check=True, stdout=subprocess.PIPE, text=True
    )
    lines = [line for line in out.stdout.splitlines() if line.strip()]
    if not lines:
        raise RuntimeError("the packager printed no path")
    path = Path(lines[-1].strip())
    if not path.is_file():
        raise RuntimeError(f"the packager reported {path}, which does not exist")
    return path


class FishFMU:
    """One FMU2Slave instance of fish.fmu, reusable across runs.

    >>> with FishFMU() as fish:                      # doctest: +SKIP
    ...     fish.start({"tbf": 1.2})
    ...     for _ in range(100):
    ...         fish.step(0.01)
    ...     x, u = fish.get(["x", "u"])

    :meth:`start` resets the instance (``fmi2Reset``) when it has run
    before, so one instance serves many runs, as in fmpy's parameter
    variation example. Values are in the FMU's base units (SI).
    """

    def __init__(
        self,
        path: str | os.PathLike | None = None,
        instance_name: str = "fish",
        unzip_dir: str | os.PathLike | None = None,
    ):
        self.path = resolve_fmu(path)
        self.model_description = read_model_description(str(self.path))
        self.variables = {v.name: v for v in self.model_description.modelVariables}
        self._own_dir = unzip_dir is None
        self.unzip_dir = extract(str(self.path)) if unzip_dir is None else str(unzip_dir)
        self.slave = FMU2Slave(
            guid=self.model_description.guid,
            unzipDirectory=self.unzip_dir,
            modelIdentifier=self.model_description.coSimulation.modelIdentifier,
            instanceName=instance_name,
        )
        self.slave.instantiate()
        self.time = 0.0
        self._started = False
        self._closed = False

    # ---- names ----------------------------------------------------------
    def vr(self, name: str) -> int:
        """The value reference of the variable ``name`` (KeyError if none)."""
        try:
            return self.variables[name].valueReference
        except KeyError:
            raise KeyError(f"fish.fmu has no variable {name!r}") from None

    def start_value(self, name: str) -> float:
        """The start value of ``name`` from modelDescription.xml, as a float."""
        start = self.variables[name].start
        if start is None:
            raise ValueError(f"{name} has no start value")
        if isinstance(start, str) and start in ("true", "false"):
            return 1.0 if start == "true" else 0.0
        return float(start)

    def default_experiment(self) -> tuple[float, float, float]:
        """(start time, stop time, step size) of the DefaultExperiment."""
        de = self.model_description.defaultExperiment
        return float(de.startTime), float(de.stopTime), float(de.stepSize)

    # ---- runs -----------------------------------------------------------
    def start(self, values: dict | None = None, start_time: float = 0.0) -> None:
        """Starts a run at ``start_time`` with start values ``values``
        (parameters and inputs by name): Reset if this instance ran before,
        SetupExperiment, the values, Enter/ExitInitializationMode."""
        if self._started:
            self.slave.reset()
        self.slave.setupExperiment(startTime=start_time)
        if values:
            self.set(values)
        self.slave.enterInitializationMode()
        self.slave.exitInitializationMode()
        self.time = start_time
        self._started = True

    def set(self, values: dict) -> None:
        """Sets variables by name (Real or Boolean, by their declared type)."""
        reals, bools = {}, {}
        for name, value in values.items():
            var = self.variables.get(name)
            if var is None:
                raise KeyError(f"fish.fmu has no variable {name!r}")
            if var.type == "Boolean":
                bools[var.valueReference] = bool(value)
            elif var.type == "Real":
                reals[var.valueReference] = float(value)
            else:
                raise TypeError(f"{name} is of type {var.type}, not Real or Boolean")
        if reals:
            self.slave.setReal(list(reals), list(reals.values()))
        if bools:
            self.slave.setBoolean(list(bools), list(bools.values()))

    def get(self, names: list[str]) -> np.ndarray:
        """The Real variables ``names`` now, as a float array."""
        return np.asarray(self.slave.getReal([self.vr(n) for n in names]), dtype=float)

    def reader(self, names: list[str]):
        """A function of no arguments that returns the Real variables
        ``names`` now, as a list: :meth:`get` with the value references
        looked up once, for loops that read the same outputs at every
        step."""
        vrs = [self.vr(n) for n in names]
        get_real = self.slave.getReal
        return lambda: get_real(vrs)

    def step(self, h: float) -> float:
        """One communication step of ``h`` seconds; returns the new time."""
        self.slave.doStep(currentCommunicationPoint=self.time, communicationStepSize=h)
        self.time += h
        return self.time

    # ---- lifetime -------------------------------------------------------
    def close(self) -> None:
        """Terminate (if started), FreeInstance, remove the extracted files."""
        if self._closed:
            return
        self._closed = True
        try:
            if self._started:
                self.slave.terminate()
        finally:
            self.slave.freeInstance()
            if self._own_dir:
                shutil.rmtree(self.unzip_dir, ignore_errors=True)

    def __enter__(self) -> "FishFMU":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def fmu_from_bytes(data: bytes, instance_name: str = "fish") -> FishFMU:
    """A :class:`FishFMU` from the archive's bytes (for workers on other
    machines, which cannot read the client's file system)."""
    tmp = tempfile.mkdtemp(prefix="fish_fmu_")
    path = Path(tmp) / "fish.fmu"
    path.write_bytes(data)
    try:
        fish = FishFMU(path, instance_name=instance_name)
    finally:
        # The archive is extracted by now (or failed); drop the copy.
        shutil.rmtree(tmp, ignore_errors=True)
    return fish
