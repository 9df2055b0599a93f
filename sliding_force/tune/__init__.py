"""Worst-case tuning of scenario values over a scenario set (CMA-ES on the sweep backends)."""

from .runner import TuneResult, tune
from .spec import TuneSpec, load_tune_spec

__all__ = ["TuneResult", "TuneSpec", "load_tune_spec", "tune"]
