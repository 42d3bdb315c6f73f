// The depth renderer's threads (sim/render.h): a persistent pool running one job per
// thread, and the denormal mode every tracing thread runs in. Internal to the
// renderer, not public API.
#ifndef HANDLOOP_SIM_INTERNAL_RENDER_THREADS_H_
#define HANDLOOP_SIM_INTERNAL_RENDER_THREADS_H_

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace handloop::sim::internal {

// Embree traverses much slower on denormals, so every tracing thread flushes them
// (FTZ and DAZ). This sets the calling thread's mode for one scope, then restores it.
class ScopedFlushDenormals {
 public:
  ScopedFlushDenormals();
  ~ScopedFlushDenormals();
  ScopedFlushDenormals(const ScopedFlushDenormals&) = delete;
  ScopedFlushDenormals& operator=(const ScopedFlushDenormals&) = delete;

 private:
  unsigned saved_csr_;
};

// Persistent render threads, started once. Run() calls job(k) for every k in
// [0, size), job(0) on the calling thread, and returns when all have finished; the
// first exception a job threw is rethrown by Run(). The worker threads flush
// denormals for their whole life.
class RenderThreadPool {
 public:
  RenderThreadPool(int size, std::function<void(int)> job);
  ~RenderThreadPool();
  RenderThreadPool(const RenderThreadPool&) = delete;
  RenderThreadPool& operator=(const RenderThreadPool&) = delete;

  void Run();

 private:
  void WorkerLoop(int worker);
  void Stop();

  std::function<void(int)> job_;
  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable start_;
  std::condition_variable done_;
  std::uint64_t generation_ = 0;  // bumped by every Run
  int running_ = 0;               // workers still busy with this generation
  bool stopping_ = false;
  std::exception_ptr worker_error_;
};

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_RENDER_THREADS_H_
