"""Instructions per derivative evaluation of the fish, by physics job.

Runs ``examples/profile_advance.rs`` (the paper's fish at the defaults,
settled 2 s, then 2 s in 10 ms advances) under callgrind, counting only the
measured advances, and sums callgrind's exclusive instruction counts by the
function they were executed in (inlined code counts in the function it was
inlined into), grouped into the jobs of BENCHMARKS.md's profile. Callgrind
counts instructions, not time, so the figures do not depend on the load of
a shared machine.

Run from the repository root (needs valgrind):

    cargo build --release --example profile_advance
    python3 benches/profile_jobs.py [--rk4]

profiles the FMU's defaults, or with ``--rk4`` the reference setting (RK4
at 1 ms, ``tolerance`` 0). Prints a Markdown table: instructions per
evaluation and share, per job.
"""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BINARY = ROOT / "target" / "release" / "examples" / "profile_advance"

# (job, patterns matched against the function's name, first match wins).
# Inlined code counts in the function it was inlined into: most of the
# link kinematics and the tail's sums are inlined into `assembly::assemble`.
JOBS = [
    ("joint references (the wave's Fourier series)",
     [r"::physics::wave::", r"::equations::references::"]),
    ("head terms (rigid body, added mass, Coriolis, restoring, head drag)",
     [r"::physics::head::", r"::physics::hydrostatics::"]),
    ("link kinematics", [r"::physics::kinematics::", r"::physics::tail::"]),
    ("mass matrix and right-hand side (the assembly, what is inlined into it)",
     [r"::equations::assembly::", r"::equations::forces::", r"::equations::body::"]),
    ("the solve (Cholesky)", [r"::numerics::linalg::"]),
    ("the servos", [r"::physics::servo::"]),
    ("the drag quadrature", [r"::physics::drag::"]),
    ("Lighthill", [r"::physics::lighthill::"]),
    ("the stiffness bound (the mass matrix's factor in a friction band)",
     [r"::equations::implicit::"]),
    ("the integrator, the state derivative, the outputs and the memo",
     [r"::integration::", r"::equations::", r"::fish::", r"::io::"]),
    ("libm (sin, cos, asin, expm1, tanh, pow)",
     [r"__sincos", r"__sin", r"__cos", r"asin", r"atan2", r"exp", r"tanh", r"pow",
      r"__ieee754", r"fenv"]),
    ("memcpy and the rest", [r""]),
]


def profile(extra: list[str]) -> tuple[dict[str, int], int]:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "callgrind.out"
        run = subprocess.run(
            ["valgrind", "--tool=callgrind", "--collect-atstart=no",
             "--toggle-collect=profile_advance::measured", f"--callgrind-out-file={out}",
             str(BINARY), *extra],
            capture_output=True, text=True, check=True)
        evaluations = int(re.search(r"(\d+) evaluations computed", run.stdout).group(1))
        text = subprocess.run(["callgrind_annotate", "--inclusive=no", "--threshold=100", "--auto=no", str(out)],
                              capture_output=True, text=True, check=True).stdout
    by_function: dict[str, int] = defaultdict(int)
    for line in text.splitlines():
        m = re.match(r"\s*([\d,]+) \(\s*[\d.]+%\)\s+(\S.*)$", line)
        if not m or "PROGRAM TOTALS" in line:
            continue
        # "file:function [object]": the function is after the last ':' of
        # the file part (files have no spaces; functions may hold '::').
        where = m.group(2).split(" [")[0]
        function = where.split(":", 1)[1] if ":" in where else where
        by_function[function] += int(m.group(1).replace(",", ""))
    return by_function, evaluations


def main() -> int:
    if not BINARY.exists():
        print(f"build it first: cargo build --release --example profile_advance", file=sys.stderr)
        return 2
    extra = ["2", "2", "rk4"] if "--rk4" in sys.argv[1:] else []
    by_function, evaluations = profile(extra)
    jobs: dict[str, int] = defaultdict(int)
    for function, count in by_function.items():
        for job, patterns in JOBS:
            if any(re.search(p, function) for p in patterns):
                jobs[job] += count
                break
    total = sum(jobs.values())
    print(f"{evaluations} evaluations, {total / evaluations:,.0f} instructions per evaluation\n")
    print("| job | instructions per evaluation | share |")
    print("| --- | ---: | ---: |")
    for job, _ in JOBS:
        n = jobs.get(job, 0)
        print(f"| {job} | {n / evaluations:,.0f} | {100 * n / total:.1f} % |")
    print(f"| total | {total / evaluations:,.0f} | 100 % |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
