"""The paper's Fig. 4a: cost against speed at D = 0.5, the optimiser's points on the analytic curves.

    PYTHONPATH=build/python python3 examples/fig4a.py [fig4a.png]
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import gaitopt

cells = gaitopt.map(speeds="0.1:2.0:20", steps=[0.5])  # one chain in V, each cell refined as `map`'s
speeds = np.linspace(0.1, 2.0, 200)
analytic = [gaitopt.collisional(v, 0.5) for v in speeds]
for gait, style in [("walking", "-"), ("pendular_running", "--"), ("impulsive_running", ":")]:
    plt.plot(speeds, [a[gait]["cost"] for a in analytic], style, label=f"collisional {gait}")
found = cells["gait"]
for gait, marker in [("walking", "o"), ("pendular_running", "s"), ("impulsive_running", "^")]:
    plt.plot(cells["speed"][found == gait], cells["cost_extrapolated"][found == gait], marker, label=gait)
plt.ylim(0, 0.6)
plt.xlabel("speed V")
plt.ylabel("cost C = W+/D")
plt.title("Fig. 4a: D = 0.5")
plt.legend(fontsize=7)
plt.savefig(sys.argv[1] if len(sys.argv) > 1 else "fig4a.png", dpi=120)
