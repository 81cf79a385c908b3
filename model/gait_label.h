// The gait labels of the paper: inverted-pendulum walking, impulsive running, pendular running; and
// with a series tendon the spring-mass gaits, with a flight or without (docs/tendon.md).
// Thread safety: constants and pure functions.
#ifndef GAITOPT_MODEL_GAIT_LABEL_H_
#define GAITOPT_MODEL_GAIT_LABEL_H_

#include <optional>
#include <string>

namespace gaitopt {

// Gait labels, in the paper's terms; the last two only with a series tendon, where the spring does
// most of the leg's work.
enum class GaitLabel {
  kWalking,
  kImpulsiveRunning,
  kPendularRunning,
  kOther,
  kSpringMassRunning,
  kGroundedRunning
};
const char* GaitLabelName(GaitLabel label);
std::optional<GaitLabel> ParseGaitLabel(const std::string& name);

}  // namespace gaitopt

#endif  // GAITOPT_MODEL_GAIT_LABEL_H_
