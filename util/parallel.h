// One parallel-for for the whole code: the independent items of a loop on a pool of threads.
// Thread safety: ParallelFor may be called from any thread; the tasks must not share unguarded state.
#ifndef GAITOPT_UTIL_PARALLEL_H_
#define GAITOPT_UTIL_PARALLEL_H_

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace gaitopt {

// Runs task(k) for k = 0..count-1 on up to `jobs` threads (0: all cores), the calling thread
// among them. Each task writes only its own slot of the caller's storage, so the results do not
// depend on the thread count or on which thread ran which task. The first exception caught is
// rethrown after all threads have stopped.
template <typename Task>
void ParallelFor(int count, int jobs, const Task& task) {
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = std::min(count, jobs > 0 ? jobs : hardware);
  if (threads <= 1) {
    for (int k = 0; k < count; ++k) task(k);
    return;
  }
  std::atomic<int> next{0};
  std::mutex mutex;
  std::exception_ptr error;
  const auto worker = [&] {
    try {
      for (int k = next++; k < count; k = next++) task(k);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
      next = count;
    }
  };
  std::vector<std::thread> pool;
  for (int j = 1; j < threads; ++j) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace gaitopt

#endif  // GAITOPT_UTIL_PARALLEL_H_
