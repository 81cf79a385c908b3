// The gait labels of the paper: inverted-pendulum walking, impulsive running, pendular running.
// Thread safety: constants and pure functions.
#ifndef GAITOPT_MODEL_GAIT_LABEL_H_
#define GAITOPT_MODEL_GAIT_LABEL_H_

#include <optional>
#include <string>

namespace gaitopt {

// Gait labels, in the paper's terms.
enum class GaitLabel { kWalking, kImpulsiveRunning, kPendularRunning, kOther };
const char* GaitLabelName(GaitLabel label);
std::optional<GaitLabel> ParseGaitLabel(const std::string& name);

}  // namespace gaitopt

#endif  // GAITOPT_MODEL_GAIT_LABEL_H_
