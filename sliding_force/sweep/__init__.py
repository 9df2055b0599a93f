"""Parameter sweeps over scenarios: specs, the resumable parallel runner and the maps."""

from .runner import SweepOutcome, evaluate, run_sweep
from .spec import Point, SweepSpec, SweepSpecError, load_spec, point_key

__all__ = ["Point", "SweepOutcome", "SweepSpec", "SweepSpecError", "evaluate", "load_spec",
           "point_key", "run_sweep"]
