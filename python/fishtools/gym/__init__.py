"""fish.fmu as Gymnasium environments, registered on import.

- ``FishWaypoint-v0`` (:class:`~fishtools.gym.waypoint.FishWaypointEnv`):
  swim to random targets within a few body lengths, one after the other;
- ``FishHeading-v0`` (:class:`~fishtools.gym.heading.FishHeadingEnv`):
  hold a commanded heading and speed that change at random times.

>>> import gymnasium, fishtools.gym                       # doctest: +SKIP
>>> env = gymnasium.make("FishWaypoint-v0", render_mode="rgb_array")
>>> obs, info = env.reset(seed=1)

Both drive the FMU through fmpy (the FMU is the model), instantiate it
once and reset by restoring saved FMU states; see
:mod:`fishtools.gym.core`. ``gymnasium.make_vec(id, num_envs=N)`` gives
their batched vector environment (:mod:`fishtools.gym.vector`: the N
environments in one block per CPU, this process stepping one, a worker
process each other); ``vectorization_mode="sync"`` or ``"async"`` gives
Gymnasium's. The autopilot's control law as a policy, and the numpy
policies the learner trains, are in :mod:`fishtools.gym.policies`; the
learner is ``python -m fishtools.train``.
"""

import gymnasium

from .core import FishEnv, InvalidAction
from .heading import FishHeadingEnv
from .vector import FishVectorEnv
from .waypoint import FishWaypointEnv

#: The registered ids and their entry points.
ENVIRONMENTS = {
    "FishWaypoint-v0": "fishtools.gym.waypoint:FishWaypointEnv",
    "FishHeading-v0": "fishtools.gym.heading:FishHeadingEnv",
}

#: Their vector entry points (``gymnasium.make_vec``'s default for them).
VECTOR_ENVIRONMENTS = {
    "FishWaypoint-v0": "fishtools.gym.vector:FishWaypointVectorEnv",
    "FishHeading-v0": "fishtools.gym.vector:FishHeadingVectorEnv",
}

for _id, _entry in ENVIRONMENTS.items():
    if _id not in gymnasium.registry:
        gymnasium.register(id=_id, entry_point=_entry,
                           vector_entry_point=VECTOR_ENVIRONMENTS[_id])

__all__ = ["ENVIRONMENTS", "VECTOR_ENVIRONMENTS", "FishEnv", "FishHeadingEnv",
           "FishVectorEnv", "FishWaypointEnv", "InvalidAction"]
