"""wtim from Python: the wheel-terrain interaction model, its fits and the lab.

    import wtim
    model = wtim.Model.from_toml("data/paper/table4_fjs1_wheel_a.toml")
    model.solve(load_N=[50, 80], slip=0.2)          # a pandas.DataFrame per row
    result = wtim.fit(df, model, free=["c", "phi", "K"])
    result.params                                    # value, std, identifiable

Everything runs the project's C++ (the same code as the `wtim` command line):
no physics is kept here.  Bad input raises ValueError naming the field and
the value; a model outcome is a per-row status; a failed fit raises FitFailed.
"""
from . import _paths

_paths.locate_installed_data()

from ._wtim import ConfigError  # noqa: E402  (after the data directory is known)
from .model import Model  # noqa: E402
from .jobs import (  # noqa: E402
    Comparison, Diagnosis, FitFailed, FitResult, JointFitResult, compare, diagnose, fit, fit_joint, predict)
from . import io, msg  # noqa: E402

__all__ = ["Model", "fit", "fit_joint", "compare", "diagnose", "predict", "FitResult", "JointFitResult", "Comparison",
           "Diagnosis", "FitFailed", "ConfigError", "io", "msg"]
