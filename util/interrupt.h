// The interrupt flag: how a Ctrl-C handler or a Python caller stops long work from another thread.
// Thread safety: the flag is an atomic, read with relaxed order; set it from any thread.
#ifndef GAITOPT_UTIL_INTERRUPT_H_
#define GAITOPT_UTIL_INTERRUPT_H_

#include <atomic>
#include <exception>

namespace gaitopt {

// Thrown where SolveOptions::stop was set: the work was abandoned, not failed, so nothing of it is
// reported as a result (a sweep records no cell for it). Not a std::runtime_error, so that no
// handler of runtime errors (a failed solve, a file that cannot be read) takes it for one.
struct Interrupted : std::exception {
  const char* what() const noexcept override { return "interrupted"; }
};
inline bool StopRequested(const std::atomic<bool>* stop) {
  return stop && stop->load(std::memory_order_relaxed);
}

}  // namespace gaitopt

#endif  // GAITOPT_UTIL_INTERRUPT_H_
