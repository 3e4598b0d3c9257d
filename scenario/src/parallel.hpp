#pragma once
// Runs independent tasks on a few threads (irk run's methods, irk tune's simulations).

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace irk::detail {

/// Calls body(task, job) for every task in [0, tasks), on min(jobs, tasks) threads (job in
/// [0, threads) names the thread, for its own workspace); on the calling thread alone when that is
/// one. Tasks start in order; after a task throws, no new task starts, and the first exception is
/// rethrown once every thread has stopped. `stop`, when given, is polled before each task.
inline void parallelFor(std::size_t tasks, int jobs, const std::function<void(std::size_t, std::size_t)>& body,
                        const std::function<bool()>& stop = nullptr) {
  const std::size_t threads = std::min<std::size_t>(static_cast<std::size_t>(std::max(jobs, 1)), tasks);
  if (threads <= 1) {
    for (std::size_t k = 0; k < tasks && !(stop && stop()); ++k) body(k, 0);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex mutex;
  std::vector<std::thread> pool;
  for (std::size_t j = 0; j < threads; ++j) {
    pool.emplace_back([&, j] {
      try {
        for (std::size_t k = next++; k < tasks && !failed && !(stop && stop()); k = next++) body(k, j);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
    });
  }
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace irk::detail
