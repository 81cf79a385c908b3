#include "app/ranges.h"

#include <cmath>
#include <cstdlib>

#include "app/commands.h"

namespace gaitopt::cli {
namespace {

std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> parts(1);
  for (char c : text) {
    if (c == separator) {
      parts.emplace_back();
    } else {
      parts.back() += c;
    }
  }
  return parts;
}

double Number(const std::string& name, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v)) {
    throw UsageError(name + ": '" + text + "' is not a finite number");
  }
  return v;
}

}  // namespace

std::vector<double> ParseValues(const std::string& name, const std::string& text) {
  if (text.find(':') != std::string::npos) {
    const std::vector<std::string> parts = Split(text, ':');
    if (parts.size() != 3) throw UsageError(name + ": '" + text + "' is not start:stop:count");
    const double start = Number(name, parts[0]), stop = Number(name, parts[1]),
                 count = Number(name, parts[2]);
    if (count != std::floor(count) || count < 1) {
      throw UsageError(name + ": count '" + parts[2] + "' must be a whole number >= 1 (zero cells)");
    }
    if (count > 100000) throw UsageError(name + ": count " + parts[2] + " is above 100000");
    if (stop < start) throw UsageError(name + ": stop " + parts[1] + " is below start " + parts[0]);
    if (count == 1 && stop != start) throw UsageError(name + ": a count of 1 needs start = stop");
    std::vector<double> values;
    const int n = static_cast<int>(count);
    for (int i = 0; i < n; ++i) values.push_back(n == 1 ? start : start + (stop - start) * i / (n - 1));
    return values;
  }
  std::vector<double> values;
  for (const std::string& part : Split(text, ',')) values.push_back(Number(name, part));
  return values;
}

std::vector<double> ParseIncreasing(const std::string& name, const std::string& text) {
  std::vector<double> values = ParseValues(name, text);
  // A list's values as written; a range's (start = stop with a count above 1) as the start.
  const bool list = text.find(':') == std::string::npos;
  const std::vector<std::string> parts = list ? Split(text, ',') : std::vector<std::string>{};
  for (size_t i = 1; i < values.size(); ++i) {
    const std::string value = list ? parts[i] : Split(text, ':')[0];
    if (values[i] == values[i - 1])
      throw UsageError(name + ": " + value + " is repeated; the values must be increasing, each once");
    if (values[i] < values[i - 1]) {
      throw UsageError(name + ": " + value + " follows " + (list ? parts[i - 1] : value) +
                       "; the values must be increasing, each once");
    }
  }
  return values;
}

std::pair<double, double> ParseStepRange(const std::string& name, const std::string& text) {
  const std::vector<std::string> parts = Split(text, ':');
  if (parts.size() != 2) throw UsageError(name + ": '" + text + "' is not A:B");
  const double lo = Number(name, parts[0]), hi = Number(name, parts[1]);
  if (!(lo > 0 && lo < hi && hi < 2))
    throw UsageError(name + ": '" + text +
                     "' must satisfy 0 < A < B < 2 (a leg of length 1 spans at most 2)");
  return {lo, hi};
}

}  // namespace gaitopt::cli
