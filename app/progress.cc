#include "app/progress.h"

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <utility>

namespace gaitopt::cli {

ProgressPrinter::ProgressPrinter(std::string what, std::string unit)
    : what_(std::move(what)), unit_(std::move(unit)), tty_(::isatty(STDERR_FILENO)) {}

void ProgressPrinter::operator()(const SweepProgress& p) {
  // The ETA from this run's own pace: items read back from a resumed file took no time.
  const int fresh = p.done - p.resumed, left = p.total - p.done;
  const double eta = fresh > 0 ? p.seconds / fresh * left : 0.0;
  char line[200];
  if (tty_) {
    const int width = 30, filled = p.total ? width * p.done / p.total : width;
    std::snprintf(line, sizeof line, "\r%s [%-*s] %d/%d %s, %d not converged, ETA %.0f s ", what_.c_str(),
                  width, std::string(filled, '#').c_str(), p.done, p.total, unit_.c_str(), p.failed, eta);
    std::cerr << line << (p.done == p.total ? "\n" : "") << std::flush;
  } else if (p.done == p.total || p.done * 10 / p.total != last_decile_) {
    last_decile_ = p.done * 10 / p.total;
    std::snprintf(line, sizeof line, "%s: %d/%d %s, %d not converged, %.0f s elapsed, ETA %.0f s",
                  what_.c_str(), p.done, p.total, unit_.c_str(), p.failed, p.seconds, eta);
    std::cerr << line << "\n";
  }
}

}  // namespace gaitopt::cli
