"""The walk at V = D = 0.5: optimised, replayed in MuJoCo, its leg force and length plotted.

    PYTHONPATH=build/python python3 examples/walk.py [walk.png]
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import gaitopt

gait = gaitopt.optimize(speed=0.5, step=0.5)  # units m = g = l_max = 1
replay = gaitopt.simulate(gait)
print(gait)
print(f"answer {gait.answer['cost']:.6f} ({gait.answer['source']}), analytic optimum "
      f"{gait.answer['optimal_collisional']['cost']:.6f}; MuJoCo C = {replay.cost_mujoco:.6f}, "
      f"periodicity residual {replay.periodicity_residual:.1e}")

figure, (force, length) = plt.subplots(2, 1, sharex=True, figsize=(6, 5))
force.plot(gait.time, gait.leg_force, "o-", label="optimiser's knots")
force.plot(replay.time[replay.stance], replay.leg_force[replay.stance], lw=0.8, label="MuJoCo")
force.set_ylabel("leg force F [mg]")
force.legend()
length.plot(gait.time, gait.leg_length, "o-")
length.set_ylabel("leg length l [l_max]")
length.set_xlabel("time in stance [sqrt(l_max/g)]")
figure.suptitle(f"{gait.gait} at V = {gait.speed:g}, D = {gait.step:g}")
figure.savefig(sys.argv[1] if len(sys.argv) > 1 else "walk.png", dpi=120)
