# %% [markdown]
# # A soil-bin researcher's notebook, as a script in cells
#
# Loads a measurement CSV, compares the model with it, fits the soil, asks the
# lab which physical effect is missing, and plots the fitted curves over the
# data with their sigma bands.  Run it cell by cell in Jupyter or VS Code, or
# as a whole (CI does, and keeps the plots):
#
#     PYTHONPATH=build/python /usr/bin/python3 examples/notebook.py --out notebook_out
#
# The data are the CMU K10-mini smooth-wheel measurements of ../shared/data
# when they are there; otherwise a synthetic run of the paper's wheel A.

# %%
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

import wtim  # noqa: E402

REPO = pathlib.Path(__file__).resolve().parents[1]
parser = argparse.ArgumentParser(description=__doc__)
parser.add_argument("--out", default="notebook_out", help="folder for the plots and the lab report")
parser.add_argument("--draws", type=int, default=40, help="parameter draws for the sigma bands")
args, _ = parser.parse_known_args()  # Jupyter passes its own arguments
out = pathlib.Path(args.out)
out.mkdir(parents=True, exist_ok=True)

# %% [markdown]
# ## The measurements

# %%
cmu = REPO.parent / "shared" / "data" / "cmu-k10mini-smooth" / "measurements.csv"
if cmu.is_file():
    model = wtim.Model.from_toml(REPO / "lab" / "examples" / "cmu_k10mini_smooth.toml")
    df = pd.read_csv(cmu)
    free = ["c", "phi", "K"]
else:
    model = wtim.Model.from_toml(REPO / "data" / "paper" / "table4_fjs1_wheel_a.toml")
    truth = model.with_(soil={"cohesion": 1800.0, "friction_angle_deg": 35.0})
    loads, slips = np.repeat([50.0, 64.68, 80.0], 16), np.tile(np.arange(0.05, 0.81, 0.05), 3)
    t = truth.solve(loads, slips)
    rng = np.random.default_rng(1)
    df = pd.DataFrame({"slip": slips, "slip_angle_deg": 0.0, "load_N": loads,
                       "drawbar_N": t.Fx_N + rng.normal(0, 0.6, len(t)), "drawbar_std_N": 0.6,
                       "torque_Nm": t.torque_Nm + rng.normal(0, 0.07, len(t)), "torque_std_Nm": 0.07})
    free = ["c", "phi", "K"]
print(f"{len(df)} rows, slip angles {sorted(df.slip_angle_deg.unique())}")

# %% [markdown]
# ## The model at the config's parameters

# %%
before = wtim.compare(df, model)
print("R^2 (eq 44) before the fit:", {k: round(v, 3) for k, v in before["r2"].items() if v is not None})

# %% [markdown]
# ## Fit the soil

# %%
try:
    result = wtim.fit(df, model, free=free)
except wtim.FitFailed as e:  # never a result: the report says why
    raise SystemExit(f"the fit failed: {e}")
print(result.params)
print("covariance kind:", result["covariance_kind"], "| chi2/dof", round(result["chi2_per_dof"], 2))
after = wtim.compare(df, result.model)
print("R^2 after the fit:", {k: round(v, 3) for k, v in after["r2"].items() if v is not None})

# %% [markdown]
# ## Which effect is missing?  (one candidate here, to keep the script short)

# %%
diagnosis = wtim.diagnose(df, model, free=free, candidates=["trench_bulldozing"], folds=3)
print("recommended:", diagnosis.recommended, "|", diagnosis["verdict"])
note = diagnosis.report(out / "lab")
print("lab report in", out / "lab", f"({note})" if note else "")

# %% [markdown]
# ## Fitted curves over the data, with sigma bands
#
# The band is the 16-84 % range of the model over parameter draws from the
# fit's covariance (result.sample_models): the parameters' uncertainty, not
# the measurement noise.

# %%
angles = sorted(df.slip_angle_deg.unique())[:4]
columns = dict(zip(wtim._wtim.CHANNEL_COLUMNS, wtim._wtim.CHANNEL_STD_COLUMNS))
channels = [c for c in columns if c in df.columns]
draws = result.sample_models(args.draws, seed=1)
fig, axes = plt.subplots(len(channels), len(angles), figsize=(3.2 * len(angles), 2.6 * len(channels)),
                         squeeze=False, sharex=True)
for j, angle in enumerate(angles):
    rows = df[df.slip_angle_deg == angle]
    inputs = pd.DataFrame({"slip": np.linspace(rows.slip.min(), rows.slip.max(), 30), "slip_angle_deg": angle,
                           "load_N": float(rows.load_N.mean())})
    best = wtim.predict(inputs, result.model)
    band = np.array([[wtim.predict(inputs, m)[f"predicted_{c}"].to_numpy() for c in channels] for m in draws])
    for i, c in enumerate(channels):
        ax = axes[i][j]
        ax.errorbar(rows.slip, rows[c], yerr=rows.get(columns[c]), fmt=".", ms=3, color="k", alpha=0.6,
                    label="measured")
        ax.plot(inputs.slip, best[f"predicted_{c}"], color="C0", label="fitted")
        lo, hi = np.nanpercentile(band[:, i, :], [16, 84], axis=0)
        ax.fill_between(inputs.slip, lo, hi, color="C0", alpha=0.25, label="1 sigma (parameters)")
        ax.set_title(f"beta {angle:g} deg", fontsize=9)
        ax.set_ylabel(c)
        if i == len(channels) - 1:
            ax.set_xlabel("slip")
axes[0][0].legend(fontsize=7)
fig.tight_layout()
fig.savefig(out / "fitted_curves.png", dpi=110)
print("plot:", out / "fitted_curves.png")
