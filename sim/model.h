// gaitopt sim: the MJCF point mass with its tendon leg (models/point_mass_leg.xml), loaded once,
// checked against what the replay assumes, and read-only from then on.
#ifndef GAITOPT_SIM_MODEL_H_
#define GAITOPT_SIM_MODEL_H_

#include <memory>
#include <string>

struct mjModel_;

namespace gaitopt::sim {

// One loaded mjModel, owned by this object and never written after the constructor returns
// (MuJoCo's idiom: one shared mjModel, one mjData per simulation). Every const member, and
// Replay, SampleGait and the renderers given a `const Model&`, may be used from any number of
// threads at once; each replay makes its own mjData and its own copy of the model for what it
// must change (gravity on a slope, the RK4 step), so no replay sees another.
class Model {
 public:
  // Loads the MJCF at `path` and checks that it is the model the replay assumes (docs/mujoco.md,
  // "The model"): a body 'mass' of mass 1 on slide joints 'x' and 'y', a mocap 'foot', the tendon
  // 'leg' between them with the actuators 'leg' (integrator, gain 1) and 'leg_work' (user, gain 0),
  // gravity (0, 0, -1), RK4. Throws std::runtime_error with a one-line message naming the file and
  // MuJoCo's parse error or the first mismatch.
  explicit Model(const std::string& path);
  ~Model();
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;

  // Path of the model shipped with gaitopt.
  static std::string DefaultPath();

  // The shared model: read it, copy it (mj_copyModel) to change it, never cast away its const.
  const mjModel_* model() const { return model_.get(); }

 private:
  struct ModelDeleter {
    void operator()(mjModel_* m) const;
  };
  std::unique_ptr<mjModel_, ModelDeleter> model_;
};

// MuJoCo's version string, e.g. "2.2.2".
std::string MujocoVersion();

}  // namespace gaitopt::sim

#endif  // GAITOPT_SIM_MODEL_H_
