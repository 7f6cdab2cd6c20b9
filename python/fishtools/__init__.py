"""Tools that use fish.fmu as a user would: through fmpy, never the Rust
internals.

Modules (each runnable with ``python -m fishtools.<name> --help``):

- :mod:`fishtools.mission`: the default experiment, a CSV, a figure and a
  summary (speed, Strouhal number, power, cost of transport);
- :mod:`fishtools.sweep`: the operating region, steady speed over
  tail-beat frequency x wavelength (the seed paper's Fig. 5a), locally in
  parallel or on a Dask cluster;
- :mod:`fishtools.autopilot`: a heading and speed autopilot that follows
  waypoints;
- :mod:`fishtools.dive`: a ballast step, the sink rate and the settling in
  depth against buoyancy and heave drag.

Shared pieces: :mod:`fishtools.fmu` (finding, opening and stepping the
FMU) and :mod:`fishtools.analysis` (cycle averages and swimming numbers).
"""

__version__ = "0.1.0"
