"""Gait analysis: run a gait on a leg, peaks, energy index, parameter sweeps."""

from pinleg.analysis.run import GaitResult, Peak, energy_index, run_gait
from pinleg.analysis.sweep import sweep
from pinleg.analysis.zmp import LipmWalk, lipm_walk, zmp

__all__ = [
    "GaitResult",
    "LipmWalk",
    "Peak",
    "energy_index",
    "lipm_walk",
    "run_gait",
    "sweep",
    "zmp",
]
