// A progress line on stderr for long sweeps (the map, the slopes).
#ifndef GAITOPT_APP_PROGRESS_H_
#define GAITOPT_APP_PROGRESS_H_

#include <string>

#include "map/sweep.h"

namespace gaitopt::cli {

// Draws SweepProgress as a bar redrawn in place when stderr is a terminal, otherwise as a plain
// line every 10 %. `what` names the sweep, `unit` its items ("cells", "slopes").
class ProgressPrinter {
 public:
  explicit ProgressPrinter(std::string what, std::string unit = "cells");
  void operator()(const SweepProgress& p);

 private:
  std::string what_, unit_;
  bool tty_;
  int last_decile_ = -1;
};

}  // namespace gaitopt::cli

#endif  // GAITOPT_APP_PROGRESS_H_
