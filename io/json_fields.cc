// The typed field readers of the gait file and the rechecks of stored numbers.
#include "io/json_fields.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace gaitopt::json_fields {

using nlohmann::json;

// Stored numbers that are functions of z (cost, work, stance time, features, the extrapolations
// of the grids' costs) must match their recomputation to this relative tolerance: the
// integration runs at 1e-12 per interval, so a rebuild moves them by far less, and an edit of a
// printed digit (the 6 digits of the CLI) by far more.
namespace {
constexpr double kRecomputedTolerance = 1e-9;

}  // namespace

json OptionalNumber(const std::optional<double>& v) {
  return v ? json(*v) : json(nullptr);
}

[[noreturn]] void Fail(const std::string& what) {
  throw std::runtime_error("gait file: " + what);
}

const json& Field(const json& object, const char* key, const std::string& where) {
  if (!object.is_object() || !object.contains(key)) Fail("missing field '" + where + key + "'");
  return object.at(key);
}

double Number(const json& object, const char* key, const std::string& where) {
  const json& v = Field(object, key, where);
  if (!v.is_number()) Fail("field '" + where + key + "' is not a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) Fail("field '" + where + key + "' is not finite");
  return d;
}

std::optional<double> OptionalNumberField(const json& object, const char* key) {
  const json& v = Field(object, key, "");
  if (v.is_null()) return std::nullopt;
  return Number(object, key);
}

std::string String(const json& object, const char* key, const std::string& where) {
  const json& v = Field(object, key, where);
  if (!v.is_string()) Fail("field '" + where + key + "' is not a string");
  return v.get<std::string>();
}

std::vector<double> Numbers(const json& object, const char* key, const std::string& where, size_t size) {
  const json& v = Field(object, key, where);
  if (!v.is_array() || v.size() != size) {
    Fail("field '" + where + key + "' is not an array of " + std::to_string(size) + " numbers");
  }
  std::vector<double> out;
  for (const json& e : v) {
    if (!e.is_number() || !std::isfinite(e.get<double>()))
      Fail("field '" + where + key + "' has a non-finite entry");
    out.push_back(e.get<double>());
  }
  return out;
}

std::string Printed(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// Refuses a stored number that differs from its recomputation by more than kRecomputedTolerance
// relative to the larger of the two, or by more than kRecomputedFloor where both are near zero
// (a walk's flight fraction, an arc-free pendular fraction), which a rebuild moves by rounding.
constexpr double kRecomputedFloor = 1e-12;
void CheckRecomputed(const std::string& field, double stored, double recomputed) {
  if (std::abs(stored - recomputed) >
      std::max(kRecomputedFloor, kRecomputedTolerance * std::max(std::abs(stored), std::abs(recomputed)))) {
    Fail("field '" + field + "' = " + Printed(stored) + " does not match " + Printed(recomputed) +
         " recomputed from 'decision' (relative tolerance 1e-9)");
  }
}
void CheckRecomputed(const std::string& field, const std::optional<double>& stored,
                     const std::optional<double>& recomputed) {
  if (stored.has_value() != recomputed.has_value()) {
    Fail("field '" + field + "' = " + (stored ? Printed(*stored) : "null") + " does not match " +
         (recomputed ? Printed(*recomputed) : "null") + " recomputed from 'grid_solutions'");
  }
  if (stored) CheckRecomputed(field, *stored, *recomputed);
}

json StateJson(const MassState& s) {
  return {{"x", s.x}, {"y", s.y}, {"xdot", s.xdot}, {"ydot", s.ydot}};
}

}  // namespace gaitopt::json_fields
