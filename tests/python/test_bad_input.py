"""Random arrays, NaN and inf included, into evaluate and solve: each call
either raises ValueError naming the input, its index and value, or returns a
table in which every row that is not ok has its status and reason.  Nothing
crashes the interpreter, and no NaN comes without a reason."""
import re

import numpy as np
import pytest

import wtim

CALLS = 300
SPECIALS = np.array([np.nan, np.inf, -np.inf, 0.0, -0.0, 1e308, -1e308, 5e-324])
NAMED = re.compile(r"^(load_N|sinkage_m|slip|slip_angle_deg)\[(\d+)\] = \S+: .+")


def random_column(rng, n, scale):
    x = rng.normal(0.0, scale, n)
    mask = rng.random(n) < 0.05
    x[mask] = rng.choice(SPECIALS, mask.sum())
    return x


@pytest.mark.parametrize("method", ["solve", "evaluate"])
def test_random_inputs_raise_with_a_name_or_give_reasons(wheel_a, method):
    rng = np.random.default_rng(17)
    raised = returned = 0
    for _ in range(CALLS):
        n = int(rng.integers(1, 40))
        first = random_column(rng, n, 60.0 if method == "solve" else 0.05)
        slip, angle = random_column(rng, n, 0.6), random_column(rng, n, 40.0)
        try:
            df = getattr(wheel_a, method)(first, slip, angle)
        except ValueError as e:
            m = NAMED.match(str(e))
            assert m, str(e)
            i = int(m.group(2))
            assert i < n
            raised += 1
            continue
        returned += 1
        failed = df.status != "ok"
        assert df.loc[failed, "message"].map(bool).all()
        assert df.loc[~failed, wtim._wtim.RECORD_FIELDS[0]].notna().all()
        numbers = df.select_dtypes("number")
        assert not numbers[~failed].isna().any().any(), "a NaN in an ok row"
    assert raised > 0 and returned > 0  # both paths were exercised


def test_wrong_shapes_and_types_raise(wheel_a):
    with pytest.raises(ValueError, match="1-D"):
        wheel_a.solve(np.ones((2, 2)), 0.1)
    with pytest.raises(ValueError):
        wheel_a.solve(None, 0.1)
    assert len(wheel_a.solve(np.array([], dtype=float), 0.1)) == 0
