// Independent work items on a few threads (the map's analytic side, the boundaries, the slopes).
#ifndef GAITOPT_APP_PARALLEL_H_
#define GAITOPT_APP_PARALLEL_H_

#include <cstddef>
#include <functional>

namespace gaitopt::cli {

// Calls body(i) for every i in [0, count) on min(jobs, count) threads, handing the items out in
// order; returns when all are done. The first exception a body throws is rethrown here, after
// the remaining items have been skipped. Results must be written to per-item slots, so that they
// do not depend on the number of threads.
void ParallelFor(std::size_t count, int jobs, const std::function<void(std::size_t)>& body);

}  // namespace gaitopt::cli

#endif  // GAITOPT_APP_PARALLEL_H_
