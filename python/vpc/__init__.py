"""vpc: Visual Predictive Control of several robot arms sharing one workspace.

The C++ library vpc through pybind11: the same controller, the same defaults, the same messages.
Every class and function of the compiled module ``vpc._vpc`` is exported here; docs/python.md
lists them.
"""

import json as _json
import os as _os
import warnings as _warnings

from ._vpc import *  # noqa: F401,F403
from ._vpc import __version__, _run_scenario


def run_scenario(path, out=None, sets=None, quiet=True):
    """Runs a scenario file (docs/scenarios.md) in closed loop, as ``vpc_run --no-plots`` does.

    Writes log.csv, scenario.json and summary.json into ``out`` (default:
    ``results/<the scenario's name>``) and returns summary.json as a dict, with two more keys:
    ``output_dir`` (the folder written) and ``exit_code`` (vpc_run's: 0 converged with every
    constraint held, 1 not converged, 3 a ground-truth violation).

    ``sets`` overrides keys of the file, as ``vpc_run --set``: a dict ``{"controller.horizon": 8}``
    or a list of ``"key.path=value"`` strings. Raises vpc.ScenarioError (a ValueError) naming the
    file, the key and the expected value; OSError when the output folder cannot be made. The
    scenario's warnings are issued as Python warnings.
    """
    if sets is None:
        sets = []
    elif isinstance(sets, dict):
        sets = [f"{k}={_text(v)}" for k, v in sets.items()]
    else:
        sets = [str(s) for s in sets]
    code, out_dir, summary, warns, failures = _run_scenario(
        _os.fspath(path), "" if out is None else _os.fspath(out), sets, bool(quiet))
    for w in warns:
        _warnings.warn(w, stacklevel=2)
    if code == 2:
        raise OSError("; ".join(failures))
    result = _json.loads(summary)
    result["output_dir"] = out_dir
    result["exit_code"] = code
    result["failures"] = list(failures)
    return result


def _text(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_text(v) for v in value) + "]"
    return str(value)
