"""A worked example in notebook cells (`# %%`): fly Hess's 6402, plot its path, fly the
full body at eight release spin phases and show the landing cloud beside the smoothed
model's landing. Run `python examples/notebook.py` from the repository after
`pip install ./python`; it writes docs/img/python-example.png (or --out DIR).
"""

# %%
import argparse
import os
from pathlib import Path

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt
import numpy as np

import boomerang

ROOT = Path(__file__).resolve().parents[1]
parser = argparse.ArgumentParser(description=__doc__)
parser.add_argument("--out", type=Path, default=ROOT / "docs" / "img", help="folder for the figure")
args = parser.parse_args()

# %% Load a boomerang: what it is.
b = boomerang.load(ROOT / "boomerangs" / "hess-6402.toml")
i1, i2, i3 = b.inertia_principal_kg_m2
print(f"{b.name}: m = {b.mass_kg:.3f} kg, a = {b.radius_m:.3f} m, λ = {b.lambda_:.3f}, "
      f"I1 < I2 < I3 = {i1:.3e} < {i2:.3e} < {i3:.3e} kg m²")

# %% One launch in the smoothed theory and the full rigid body (Hess's default launch).
flights = boomerang.compare(b, models=["smoothed", "rigid"])
for name, f in flights.items():
    print(f"{name:9} {f.flight_time_s:6.2f} s, lands {f.distance_from_thrower_m:5.2f} m from the thrower, "
          f"highest {f.max_height_m:4.2f} m")

# %% The full body at eight release spin phases: the scatter the smoothed theory cannot see.
e = b.ensemble(8, model="rigid")
landings = e.landings_m()
print(f"{len(e.flights)} phases: landing spread {e.landing_spread_m:.2f} m about "
      f"({e.landing_centroid_m[0]:.2f}, {e.landing_centroid_m[1]:.2f}) m")

# %% The figure: path seen from above, height against time, the landing cloud.
fig, (top, side, cloud) = plt.subplots(1, 3, figsize=(15, 5), constrained_layout=True)
styles = {"smoothed": dict(color="tab:blue", ls="--"), "rigid": dict(color="tab:red", ls="-")}
for name, f in flights.items():
    top.plot(f["x_m"], f["y_m"], label=name, **styles[name])
    side.plot(f["t_s"], f["z_m"], label=name, **styles[name])
top.plot([0], [0], "k^", label="thrower")
top.set(xlabel="x (m)", ylabel="y (m)", title="Path seen from above", aspect="equal")
side.set(xlabel="time (s)", ylabel="height z (m)", title="Height")
cloud.scatter(landings[:, 0], landings[:, 1], color="tab:red", label=f"rigid, {len(landings)} release phases")
s = flights["smoothed"]
cloud.scatter([s.landing_x_m], [s.landing_y_m], color="tab:blue", marker="x", s=80, label="smoothed")
cloud.plot([0], [0], "k^", label="thrower")
cloud.set(xlabel="x (m)", ylabel="y (m)", aspect="equal",
          title=f"Landings: spread {e.landing_spread_m:.2f} m over release phase")
for ax in (top, side, cloud):
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=9, framealpha=0.9)
fig.suptitle(f"{b.name} on Hess's default launch (boomerang Python package)")

# %% Written whole, then renamed: no half-written figure.
args.out.mkdir(parents=True, exist_ok=True)
target = args.out / "python-example.png"
tmp = target.with_suffix(".tmp.png")
fig.savefig(tmp, dpi=110)
os.replace(tmp, target)
print(f"wrote {target}")
