"""Gait analysis: run a gait on a leg, peaks, energy index, parameter sweeps."""

from pinleg.analysis.run import GaitResult, Peak, energy_index, run_gait
from pinleg.analysis.sweep import sweep

__all__ = ["GaitResult", "Peak", "energy_index", "run_gait", "sweep"]
