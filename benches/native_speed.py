"""fish.fmu's speed through its native C API: the real-time factor of a
loop of fmi2DoStep at 10 ms communication steps and the default inputs and
parameters, loaded with dlopen by a small C program (benches/c/speed.c,
built here with gcc), as a C importer runs it.

    .venv/bin/python benches/native_speed.py [--fmu PATH] [--against OLD.fmu ...]
        [--seconds 300] [--step 0.01] [--reps 7]

Runs, in turn within each repetition (so that all see the same machine
load): the archive at its defaults, the same archive with `tolerance` 0 (the
reference setting, RK4 at 1 ms), and each `--against` archive at its own
defaults (for example a build from before a change). Prints per run the
median and least CPU seconds and the median real-time factor (simulated
seconds per CPU second of the process), and the median over repetitions of
each pair's ratio of CPU times against the first run.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path
from xml.etree import ElementTree

ROOT = Path(__file__).resolve().parents[1]


def library_of(fmu: Path, into: Path) -> tuple[Path, str, dict]:
    """The linux64 library of `fmu` extracted into `into`, its GUID, and its
    variables' value references by name."""
    with zipfile.ZipFile(fmu) as z:
        md = ElementTree.fromstring(z.read("modelDescription.xml"))
        identifier = md.find("CoSimulation").get("modelIdentifier")
        lib = into / f"{identifier}.so"
        lib.write_bytes(z.read(f"binaries/linux64/{identifier}.so"))
    vrs = {v.get("name"): v.get("valueReference") for v in md.iter("ScalarVariable")}
    return lib, md.get("guid"), vrs


def run(exe: Path, lib: Path, guid: str, seconds: float, step: float, extra: list[str]) -> float:
    out = subprocess.run([str(exe), str(lib), guid, str(seconds), str(step), *extra],
                         capture_output=True, text=True, check=True).stdout.split()
    return float(out[out.index("cpu") + 1])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--fmu", default=str(ROOT / "target" / "fmu" / "fish.fmu"))
    ap.add_argument("--against", nargs="*", default=[], help="archives to time at their defaults")
    ap.add_argument("--seconds", type=float, default=300.0, help="simulated time per run [s]")
    ap.add_argument("--step", type=float, default=0.01, help="communication step [s]")
    ap.add_argument("--reps", type=int, default=7)
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        exe = tmp / "speed"
        subprocess.run(["gcc", "-O2", "-Wall", "-Wextra", "-Werror", "-o", str(exe),
                        str(ROOT / "benches" / "c" / "speed.c"), "-ldl"], check=True)
        runs = []
        (tmp / "new").mkdir()
        lib, guid, vrs = library_of(Path(args.fmu), tmp / "new")
        runs.append((f"{Path(args.fmu).name}, defaults", lib, guid, []))
        runs.append((f"{Path(args.fmu).name}, tolerance 0 (RK4 at 1 ms)", lib, guid,
                     [vrs["tolerance"], "0"]))
        for k, other in enumerate(args.against):
            (tmp / f"old{k}").mkdir()
            lib_o, guid_o, _ = library_of(Path(other), tmp / f"old{k}")
            runs.append((f"{other}, defaults", lib_o, guid_o, []))
        cpu = {name: [] for name, *_ in runs}
        for _ in range(args.reps):
            for name, lib, guid, extra in runs:
                cpu[name].append(run(exe, lib, guid, args.seconds, args.step, extra))
    first = runs[0][0]
    print(f"{args.seconds:g} s simulated in {args.step * 1e3:g} ms steps, {args.reps} repetitions")
    for name, *_ in runs:
        times = cpu[name]
        med = statistics.median(times)
        ratio = statistics.median(t / f for t, f in zip(times, cpu[first]))
        print(f"{name}: CPU {med:.4f} s (least {min(times):.4f}), "
              f"{args.seconds / med:.0f}x real time; {ratio:.3f} of the first's time")
    return 0


if __name__ == "__main__":
    sys.exit(main())
