// The interrupt flag: how a Ctrl-C handler or a Python caller stops long work from another thread.
// Thread safety: the flag is an atomic, read with relaxed order; set it from any thread.
#ifndef GAITOPT_UTIL_INTERRUPT_H_
#define GAITOPT_UTIL_INTERRUPT_H_

#include <atomic>
#include <stdexcept>

namespace gaitopt {

// Thrown where SolveOptions::stop was set: the work was abandoned, not failed, so nothing of it is
// reported as a result (a sweep records no cell for it).
struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("interrupted") {}
};
inline bool StopRequested(const std::atomic<bool>* stop) {
  return stop && stop->load(std::memory_order_relaxed);
}

}  // namespace gaitopt

#endif  // GAITOPT_UTIL_INTERRUPT_H_
