"""What the robot believes: a particle filter over the object's pose, its physics and the pusher's
calibration offset (`pushlab.estimation.particle_filter`)."""

from pushlab.estimation.particle_filter import (
    ESTIMATORS,
    STATE_NAMES,
    BeliefSamples,
    FilterConfig,
    ParticleFilter,
    run_up_starts,
)

__all__ = ["ESTIMATORS", "STATE_NAMES", "BeliefSamples", "FilterConfig", "ParticleFilter", "run_up_starts"]
