"""wtim.Model: a model config (the TOML every tool reads) and the model's
answers over numpy arrays, as pandas DataFrames."""
import copy
import tomllib

import numpy as np
import pandas as pd

from . import _wtim

# The inputs of each call, in order; the record's fields that repeat an input
# are left out of that call's table (the sweep CSV does the same).
_SINKAGE_INPUTS = ("sinkage_m", "slip", "slip_angle_deg")
_LOAD_INPUTS = ("load_N", "slip", "slip_angle_deg")


def _merge(base, overrides, where=""):
    """Nested dict `overrides` onto a copy of `base`: tables merge, values replace."""
    out = copy.deepcopy(base)
    for key, value in overrides.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value, f"{where}{key}.")
        else:
            out[key] = copy.deepcopy(value)
    return out


def _columns(names, values):
    """Broadcasts the inputs to one length: float arrays, or ValueError naming the input."""
    arrays = []
    for name, v in zip(names, values):
        try:
            a = np.asarray(v, dtype=float)
        except (TypeError, ValueError) as e:
            raise ValueError(f"{name}: not numbers ({e})") from None
        if a.ndim > 1:
            raise ValueError(f"{name}: expected a scalar or a 1-D array, got shape {a.shape}")
        arrays.append(a)
    try:
        arrays = np.broadcast_arrays(*arrays)
    except ValueError:
        shapes = ", ".join(f"{n} {a.shape}" for n, a in zip(names, arrays))
        raise ValueError(f"the inputs do not broadcast to one length: {shapes}") from None
    return [np.ascontiguousarray(np.atleast_1d(a), dtype=float) for a in arrays]


class Model:
    """One wheel on one soil: a config, checked as every `wtim` tool checks it.

    Model.from_toml(path) or Model.from_dict(config); model.with_(soil={...})
    gives a copy with some keys replaced.  Units are the config's (SI, angles
    in degrees where the key ends in _deg).
    """

    def __init__(self, config, source="<dict>", toml_text=None, _core=None):
        self._config = copy.deepcopy(config)
        self.source = source
        self._toml = toml_text if toml_text is not None else _wtim.toml_dumps(self._config)
        self._core = _core if _core is not None else _wtim.ModelCore(self._toml, source)

    @classmethod
    def from_toml(cls, path):
        path = str(path)
        with open(path, encoding="utf-8") as f:
            text = f.read()
        core = _wtim.ModelCore(text, path)  # first: the C++ reader's errors name the file, line and key
        return cls(tomllib.loads(text), source=path, toml_text=text, _core=core)

    @classmethod
    def from_dict(cls, config, source="<dict>"):
        if not isinstance(config, dict):
            raise TypeError(f"from_dict: expected a dict of config tables, got {type(config).__name__}")
        return cls(config, source)

    def with_(self, **tables):
        """A copy with tables merged in, e.g. with_(soil={"cohesion": 900.0})."""
        return Model(_merge(self._config, tables), source=f"{self.source} (with overrides)")

    @property
    def config(self):
        """The config as a dict (a copy)."""
        return copy.deepcopy(self._config)

    @property
    def toml(self):
        """The config as TOML text, as every tool reads it."""
        return self._toml

    def to_toml(self, path):
        with open(path, "w", encoding="utf-8") as f:
            f.write(_wtim.toml_dumps(self._config))

    def evaluate(self, sinkage_m, slip, slip_angle_deg=0.0):
        """The wheel at a given sinkage (no load balance), per row."""
        return self._table(_wtim.RowMode.AT_SINKAGE, _SINKAGE_INPUTS, (sinkage_m, slip, slip_angle_deg))

    def solve(self, load_N, slip, slip_angle_deg=0.0):
        """The wheel at the sinkage that carries load_N (F_z = W), per row."""
        return self._table(_wtim.RowMode.AT_LOAD, _LOAD_INPUTS, (load_N, slip, slip_angle_deg))

    def _table(self, mode, names, values):
        cols = _columns(names, values)
        out, codes, failed = self._core.evaluate(mode, *cols)
        table = {name: col for name, col in zip(names, cols)}
        for k, field in enumerate(_wtim.RECORD_FIELDS):
            if field not in table:
                table[field] = out[:, k]
        n = len(cols[0])
        status = np.asarray(_wtim.STATUS_NAMES, dtype=object)[codes]
        message = np.full(n, None, dtype=object)
        field = np.full(n, None, dtype=object)
        value = np.full(n, None, dtype=object)
        for i, f, v, m in failed:
            message[i], field[i], value[i] = m, f, v
        table.update(status=status, message=message, field=field, value=value)
        return pd.DataFrame(table)

    def __repr__(self):
        return f"wtim.Model({self.source!r})"
