// Private to sim/: where the replay finds the mass, the foot and the leg in the model, and the
// check, at load time, that the model is the one the replay's equations assume.
#ifndef GAITOPT_SIM_LAYOUT_H_
#define GAITOPT_SIM_LAYOUT_H_

#include <mujoco/mujoco.h>

namespace gaitopt::sim {

// Indices into a model that CheckModel accepted.
struct Layout {
  int qx, qy, vx, vy;  // qpos / qvel addresses of the slide joints
  int mocap;           // mocap index of the foot
  int force, work;     // act addresses of the leg force and the net leg work
};

// Throws std::runtime_error with a one-line message naming the first way in which `m` differs from
// models/point_mass_leg.xml as the replay reads it: the names, a mass of exactly 1 at the origin of
// the world on two slide joints (x, z) and nothing else that moves or pushes, the tendon leg from
// the foot's site to the mass's, the leg actuator an integrator of gain 1 and the work actuator a
// user one of gain 0 (docs/mujoco.md, "The model"), gravity (0, 0, -1), RK4. A model that differs
// would replay other physics than the optimizer's, and the replay would blame its timestep.
void CheckModel(const mjModel* m);

// The indices of a model CheckModel accepted. Only reads `m`.
Layout LayoutOf(const mjModel* m);

// MuJoCo 2.2 keeps activations for the last na actuators only (those with dynamics).
inline int ActAddress(const mjModel* m, int id) {
  return id - (m->nu - m->na);
}

}  // namespace gaitopt::sim

#endif  // GAITOPT_SIM_LAYOUT_H_
