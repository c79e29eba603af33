"""safevln: collision-safe vision-and-language navigation (Safe-VLN) for Python agents.

- safevln.safety: the occupancy mask, fusion, NMS, p_o and the re-selection layer
  (SafetyLayer), in ETPNav's heatmap conventions.
- safevln.Simulator: a scene with Habitat's actions, collision flag and 12-view panorama.
- safevln.Env: a gym-style environment over a benchmark split or an R2R-CE file, scored by
  the evaluator of `safevln eval` (write_results() gives files `safevln compare` reads).
- safevln.data: R2R-CE episode and ground-truth files.
- safevln.WaypointPredictor: a waypoint predictor checkpoint or TorchScript module.

Errors are safevln.InputError / safevln.ConfigError (both ValueError) with the one-line
message of the CLI.
"""
import sys as _sys

from ._safevln import (Action, ConfigError, Env, InputError, Simulator,  # noqa: F401
                       WaypointPredictor, data, safety)

# `import safevln.safety` and `from safevln.data import load_episodes` work like packages.
_sys.modules[__name__ + ".safety"] = safety
_sys.modules[__name__ + ".data"] = data

__all__ = ["Action", "ConfigError", "Env", "InputError", "Simulator", "WaypointPredictor",
           "data", "safety"]
