// Private to io/: the typed field readers every gait-file reader uses, each failing with a message
// that names the field, and the rechecks of stored numbers against their recomputation.
#ifndef GAITOPT_IO_JSON_FIELDS_H_
#define GAITOPT_IO_JSON_FIELDS_H_

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "model/problem.h"

namespace gaitopt::json_fields {

// Stored knots must match the trajectory recomputed from z to this (absolute) tolerance.
constexpr double kKnotTolerance = 1e-9;

nlohmann::json OptionalNumber(const std::optional<double>& v);
nlohmann::json StateJson(const MassState& s);
// Throws std::runtime_error("gait file: " + what).
[[noreturn]] void Fail(const std::string& what);
const nlohmann::json& Field(const nlohmann::json& object, const char* key, const std::string& where);
double Number(const nlohmann::json& object, const char* key, const std::string& where = "");
std::optional<double> OptionalNumberField(const nlohmann::json& object, const char* key);
std::string String(const nlohmann::json& object, const char* key, const std::string& where = "");
std::vector<double> Numbers(const nlohmann::json& object, const char* key, const std::string& where,
                            size_t size);
// %.17g: every digit of a double, for messages.
std::string Printed(double v);
// Refuses a stored number that differs from its recomputation (docs/gait-file.md).
void CheckRecomputed(const std::string& field, double stored, double recomputed);
void CheckRecomputed(const std::string& field, const std::optional<double>& stored,
                     const std::optional<double>& recomputed);

}  // namespace gaitopt::json_fields

#endif  // GAITOPT_IO_JSON_FIELDS_H_
