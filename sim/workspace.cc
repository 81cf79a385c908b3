// The per-replay MuJoCo state and MuJoCo's process-wide handlers.
#include "sim/workspace.h"

#include <stdexcept>
#include <string>

namespace gaitopt::sim {
namespace {

// MuJoCo's default handlers write MUJOCO_LOG.TXT and wait for Enter: errors become exceptions
// (MuJoCo is built with unwind tables on Debian).
void ThrowError(const char* message) {
  throw std::runtime_error(std::string("MuJoCo: ") + message);
}

// The text is dropped: mj_warning counts every warning in the mjData it concerns, where the replay
// reads it (MujocoWarnings), and hands the handler only the first of each kind. A process-wide
// count here would mix the replays of all threads.
void IgnoreWarning(const char*) {}

// The work actuator: act' = F l', F the leg actuator's act and l' its velocity, evaluated by RK4 at
// every stage. A pure function of (m, d), so it is safe as a process-wide callback.
mjtNum WorkDynamics(const mjModel* m, const mjData* d, int) {
  return d->act[ActAddress(m, 0)] * d->actuator_velocity[0];
}

}  // namespace

void InstallHandlers() {
  static const bool installed = [] {
    mju_user_error = ThrowError;
    mju_user_warning = IgnoreWarning;
    mjcb_act_dyn = WorkDynamics;
    return true;
  }();
  (void)installed;
}

Workspace::Workspace(const Model& model, const GaitProblem& problem)
    : m_(mj_copyModel(nullptr, model.model())), layout_(LayoutOf(model.model())) {
  if (!m_) throw std::runtime_error("MuJoCo: cannot copy the model");
  m_->opt.gravity[0] = problem.gravity_x();
  m_->opt.gravity[2] = problem.gravity_y();
  d_.reset(mj_makeData(m_.get()));
  if (!d_) throw std::runtime_error("MuJoCo: cannot allocate the replay's mjData");
}

int MujocoWarnings(const mjData* d) {
  int count = 0;
  for (int i = 0; i < mjNWARNING; ++i) count += d->warning[i].number;
  return count;
}

}  // namespace gaitopt::sim
