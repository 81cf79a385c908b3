// The names of the gait labels, as the gait file and the CLI write them.
#include "model/gait_label.h"

namespace gaitopt {

const char* GaitLabelName(GaitLabel label) {
  switch (label) {
    case GaitLabel::kWalking: return "walking";
    case GaitLabel::kImpulsiveRunning: return "impulsive_running";
    case GaitLabel::kPendularRunning: return "pendular_running";
    case GaitLabel::kOther: return "other";
    case GaitLabel::kSpringMassRunning: return "spring_mass_running";
    case GaitLabel::kGroundedRunning: return "grounded_running";
  }
  return "other";
}

std::optional<GaitLabel> ParseGaitLabel(const std::string& name) {
  for (GaitLabel l : {GaitLabel::kWalking, GaitLabel::kImpulsiveRunning, GaitLabel::kPendularRunning,
                      GaitLabel::kOther, GaitLabel::kSpringMassRunning, GaitLabel::kGroundedRunning}) {
    if (name == GaitLabelName(l)) return l;
  }
  return std::nullopt;
}

}  // namespace gaitopt
