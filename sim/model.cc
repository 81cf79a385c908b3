// Loading and checking the MJCF model (docs/mujoco.md, "The model").
#include "sim/model.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "sim/layout.h"
#include "sim/workspace.h"

namespace gaitopt::sim {

void Model::ModelDeleter::operator()(mjModel_* m) const {
  mj_deleteModel(m);
}

Model::Model(const std::string& path) {
  InstallHandlers();
  char error[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  if (!m) {
    // MuJoCo's parser messages span several lines; keep the error to one.
    std::string message = error[0] ? error : "unknown error";
    std::replace(message.begin(), message.end(), '\n', ' ');
    while (!message.empty() && message.back() == ' ') message.pop_back();
    throw std::runtime_error(path + ": cannot load MJCF: " + message);
  }
  model_.reset(m);
  try {
    CheckModel(m);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

Model::~Model() = default;

std::string Model::DefaultPath() {
  return GAITOPT_MODEL_DIR "/point_mass_leg.xml";
}

std::string MujocoVersion() {
  return mj_versionString();
}

}  // namespace gaitopt::sim
