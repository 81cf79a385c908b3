// Private to sim/: the MuJoCo state of one replay, which no other replay shares, and MuJoCo's
// process-wide handlers.
#ifndef GAITOPT_SIM_WORKSPACE_H_
#define GAITOPT_SIM_WORKSPACE_H_

#include <mujoco/mujoco.h>

#include <memory>

#include "model/problem.h"
#include "sim/layout.h"
#include "sim/model.h"

namespace gaitopt::sim {

// Sets MuJoCo's process-wide hooks once per process, whichever thread calls first (a function-local
// static; later calls only read): errors become exceptions, warnings are left to the counters of
// each mjData (MujocoWarnings), and mjcb_act_dyn integrates the leg's power. Each hook is a pure
// function of its arguments, with no state of its own, so it is safe on every thread at once and
// for every model in the process (docs/mujoco.md, "The model").
void InstallHandlers();

// One replay's own copy of the shared model, with the gait's gravity, and its own mjData: the
// replay writes the copy's time step and the data freely. Owned by the replay that made it and used
// on one thread only; the shared model is only read (mj_copyModel).
class Workspace {
 public:
  // On a slope the replay stays in the ground's frame, as the optimizer does: MuJoCo's x along the
  // ground, z normal to it, gravity (-sin G, 0, -cos G) (docs/mujoco.md, "On a slope"); on level
  // ground that is the model's own (0, 0, -1).
  Workspace(const Model& model, const GaitProblem& problem);

  mjModel* m() const { return m_.get(); }
  mjData* d() const { return d_.get(); }
  const Layout& layout() const { return layout_; }

 private:
  struct ModelDeleter {
    void operator()(mjModel* m) const { mj_deleteModel(m); }
  };
  struct DataDeleter {
    void operator()(mjData* d) const { mj_deleteData(d); }
  };
  std::unique_ptr<mjModel, ModelDeleter> m_;
  std::unique_ptr<mjData, DataDeleter> d_;
  Layout layout_;
};

// MuJoCo's warnings raised on `d` since its last mj_resetData (which clears the counters): each
// mj_warning counts in d->warning[...] whether or not it reaches the handler.
int MujocoWarnings(const mjData* d);

}  // namespace gaitopt::sim

#endif  // GAITOPT_SIM_WORKSPACE_H_
