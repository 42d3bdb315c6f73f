// Independent jobs on a few threads, for the commands that run many scenarios (suite,
// ablation): jobs are handed out in index order; the first exception stops the
// handing out and is rethrown once every thread has finished its job in hand.
#ifndef HANDLOOP_TOOLS_CLI_PARALLEL_RUNS_H_
#define HANDLOOP_TOOLS_CLI_PARALLEL_RUNS_H_

#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace handloop::cli {

// Calls job(i) for every i in [0, count) on `workers` threads (this one included).
inline void RunInParallel(size_t count, int workers, const std::function<void(size_t)>& job) {
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::exception_ptr failure;
  const auto work = [&] {
    while (!stop) {
      const size_t i = next++;
      if (i >= count) return;
      try {
        job(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        stop = true;
      }
    }
  };
  std::vector<std::thread> threads;
  for (int i = 1; i < workers; ++i) threads.emplace_back(work);
  work();
  for (std::thread& thread : threads) thread.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace handloop::cli

#endif  // HANDLOOP_TOOLS_CLI_PARALLEL_RUNS_H_
