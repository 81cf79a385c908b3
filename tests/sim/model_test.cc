// Loading the MJCF: files that are missing or malformed, and models that load but are not the one
// the replay assumes, are refused at load time with one line naming the problem.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "sim/sim.h"

namespace gaitopt::sim {
namespace {

// The shipped model's text with `from` replaced by `to` (which must occur), written to the test's
// temporary directory as `name`; its path.
std::string EditedModel(const std::string& name, const std::string& from, const std::string& to) {
  std::ifstream in(Model::DefaultPath());
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  const size_t at = xml.find(from);
  if (at == std::string::npos) throw std::logic_error("'" + from + "' is not in the shipped model");
  xml.replace(at, from.size(), to);
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << xml;
  return path;
}

// The message with which Model refuses `path` ("" if it loads).
std::string Refusal(const std::string& path) {
  try {
    const Model model(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(ModelTest, RefusesMissingAndMalformedModels) {
  EXPECT_THROW(Model("/nonexistent/model.xml"), std::runtime_error);
  const std::string bad = ::testing::TempDir() + "malformed.xml";
  std::ofstream(bad) << "<mujoco><worldbody><body></mujoco>";
  EXPECT_THROW(Model{bad}, std::runtime_error);
  const std::string wrong = ::testing::TempDir() + "no_leg.xml";
  std::ofstream(wrong) << "<mujoco><worldbody><body><joint name='x' type='slide'/><geom size='0.1'/></body>"
                          "</worldbody></mujoco>";
  EXPECT_NE(Refusal(wrong).find("no joint named 'y'"), std::string::npos) << Refusal(wrong);
}

TEST(ModelTest, TheShippedModelAndAnUnchangedCopyLoad) {
  EXPECT_EQ(Refusal(Model::DefaultPath()), "");
  EXPECT_EQ(Refusal(EditedModel("copy.xml", "gaitopt_point_mass_leg", "copy")), "");
}

// A copy with another mass loads in MuJoCo but is other physics than eq. (1) with m = 1: refused
// when it loads, in one line naming the file and the mass, not replayed with a misleading warning.
TEST(ModelTest, RefusesACopyWithAnotherMassNamingIt) {
  const std::string path = EditedModel("heavy.xml", "size=\"0.08\" mass=\"1\"", "size=\"0.08\" mass=\"2\"");
  const std::string message = Refusal(path);
  EXPECT_NE(message.find(path + ": body 'mass' has mass 2; the replay assumes 1"), std::string::npos)
      << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

// Each of the replay's other assumptions, broken one at a time, is named.
TEST(ModelTest, RefusesEachOtherMismatchNamingIt) {
  const struct {
    const char* name;
    const char* from;
    const char* to;
    const char* message;
  } cases[] = {
      {"gravity.xml", "gravity=\"0 0 -1\"", "gravity=\"0 0 -9.81\"", "model gravity is (0, 0, -9.81)"},
      {"euler.xml", "integrator=\"RK4\"", "integrator=\"Euler\"", "integrator must be RK4"},
      {"damped.xml", "axis=\"1 0 0\" damping=\"0\"", "axis=\"1 0 0\" damping=\"0.1\"",
       "joint 'x' must have no stiffness, damping or armature"},
      {"tilted.xml", "axis=\"0 0 1\"", "axis=\"0 1 1\"", "joint 'y' must slide along (0, 0, 1)"},
      {"hip.xml", "<site name=\"hip\" size=\"0.01\"/>", "<site name=\"hip\" pos=\"0 0 0.1\" size=\"0.01\"/>",
       "site 'hip' must be at the origin of body 'mass'"},
      {"gain.xml", "gaintype=\"fixed\" gainprm=\"1\"", "gaintype=\"fixed\" gainprm=\"2\"",
       "actuator 'leg' must have a fixed gain of 1"},
      {"work_gain.xml", "dyntype=\"user\" gainprm=\"0\"", "dyntype=\"user\" gainprm=\"1\"",
       "actuator 'leg_work' must have a fixed gain of 0"},
      {"gear.xml", "tendon=\"leg\" dyntype=\"integrator\"",
       "tendon=\"leg\" gear=\"2\" dyntype=\"integrator\"", "actuator 'leg' must have gear 1"},
      {"offset.xml", "<body name=\"mass\" pos=\"0 0 0\">", "<body name=\"mass\" pos=\"0 0 0.5\">",
       "body 'mass' must be a child of the world at its origin"},
  };
  for (const auto& c : cases) {
    const std::string message = Refusal(EditedModel(c.name, c.from, c.to));
    EXPECT_NE(message.find(c.message), std::string::npos) << c.name << ": " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace gaitopt::sim
