"""The seed-000 speed sweep and the s = 0.33 chaos diagnostics, from Python.

    python examples/python/speed_sweep.py [OUT_DIR]

Reproduces the reduced-resolution speed sweep of examples/quick-speed-sweep.toml (121 speed
ratios, 200 + 50 revolutions; about a minute on 2 cores) as a bifurcation diagram, then the
diagnostics at s = 0.33: Poincaré section, amplitude spectrum, correlation dimension D2 and the
largest Lyapunov exponent. Figures go to OUT_DIR (default gearwhirl-out/python-speed-sweep).
GEARWHIRL_EXAMPLE_QUICK=1 shrinks everything for a check in a few seconds.
"""

import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402

import gearwhirl as gw  # noqa: E402

QUICK = os.environ.get("GEARWHIRL_EXAMPLE_QUICK") == "1"
out = sys.argv[1] if len(sys.argv) > 1 else os.path.join("gearwhirl-out", "python-speed-sweep")
os.makedirs(out, exist_ok=True)

revs = (
    {"integration.transient_revolutions": 20, "integration.recorded_revolutions": 8}
    if QUICK
    else {"integration.transient_revolutions": 200, "integration.recorded_revolutions": 50}
)
steps = 13 if QUICK else 121

# 1. The speed sweep: one fresh start per speed ratio, sampled once per revolution.
sweep = gw.bifurcation(
    "water-gear-rotor", param="s", from_=0.10, to=6.10, steps=steps, set=revs,
    out=os.path.join(out, "sweep"), progress=True,
)
d = sweep["diagram"]
fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
for ax, name in zip(axes, ["x_b", "x_g", "x_r"]):
    ax.plot(d["value"], d[name], ",k" if not QUICK else ".k", markersize=2)
    ax.set_ylabel(f"{name} / C")
axes[-1].set_xlabel(sweep["parameter_label"])
axes[0].set_title(f"seed 000 speed sweep ({steps} values, {sweep['failures']} not ok)")
fig.tight_layout()
fig.savefig(os.path.join(out, "bifurcation-s.png"), dpi=120)
classes = {}
for p in sweep["points"]:
    classes[p["class"]] = classes.get(p["class"], 0) + 1
print("sweep:", classes)

# 2. Diagnostics at s = 0.33.
at = {**revs, "model.speed_ratio": 0.33}
if not QUICK:
    at = {"integration.transient_revolutions": 800, "integration.recorded_revolutions": 100,
          "model.speed_ratio": 0.33}
sim = gw.simulate(set=at)
sec, series = sim["poincare"], sim["series"]
tau, x_b = series["tau"], series["x_b"]
dt = tau[1] - tau[0]
revolution = len(tau) * dt / at["integration.recorded_revolutions"]  # in units of tau
amp = np.abs(np.fft.rfft((x_b - x_b.mean()) * np.hanning(len(x_b)))) * 2 / len(x_b)
freq = np.fft.rfftfreq(len(x_b), dt) * revolution  # in multiples of the rotor speed

dim = gw.dimension(set=at)
lyap = gw.lyapunov(set=at)

fig, ax = plt.subplots(2, 2, figsize=(10, 8))
ax[0, 0].plot(sec["x_b"], sec["y_b"], ".k", markersize=3)
ax[0, 0].set(title="Poincaré section (bearing)", xlabel="x_b / C", ylabel="y_b / C")
ax[0, 1].semilogy(freq, amp + 1e-16)
ax[0, 1].set(title="spectrum of x_b", xlabel="frequency / rotor speed", xlim=(0, 3),
             ylim=(amp.max() * 1e-5, amp.max() * 2))
for s in dim["signals"]:
    ax[1, 0].loglog(s["radii"], s["correlation_sum"], label=s["signal"])
    slopes = s["local_slopes"]
    ax[1, 1].semilogx(slopes[:, 0], slopes[:, 1], label=f"{s['signal']} D2={s['d2']}")
ax[1, 0].set(title="correlation sum C(r)", xlabel="r", ylabel="C(r)")
ax[1, 1].set(title="local slopes d log C / d log r", xlabel="r")
ax[1, 1].xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
ax[1, 0].legend()
ax[1, 1].legend(fontsize=7)
fig.suptitle(f"s = 0.33: MLE = {lyap['mle_per_revolution']:.4g} per revolution")
fig.tight_layout()
fig.savefig(os.path.join(out, "diagnostics-s033.png"), dpi=120)
print(f"s = 0.33: status {sim['status']}, MLE {lyap['mle_per_revolution']:.4g} per revolution, "
      f"D2 {[s['d2'] for s in dim['signals']]}")
print("figures in", out)
