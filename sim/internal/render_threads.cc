#include "sim/internal/render_threads.h"

#include <pmmintrin.h>
#include <xmmintrin.h>

#include <utility>

namespace handloop::sim::internal {

ScopedFlushDenormals::ScopedFlushDenormals() : saved_csr_(_mm_getcsr()) {
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
}

ScopedFlushDenormals::~ScopedFlushDenormals() { _mm_setcsr(saved_csr_); }

RenderThreadPool::RenderThreadPool(int size, std::function<void(int)> job) : job_(std::move(job)) {
  try {
    for (int worker = 1; worker < size; ++worker) {
      threads_.emplace_back([this, worker] { WorkerLoop(worker); });
    }
  } catch (...) {
    Stop();
    throw;
  }
}

RenderThreadPool::~RenderThreadPool() { Stop(); }

void RenderThreadPool::Run() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++generation_;
    running_ = static_cast<int>(threads_.size());
    worker_error_ = nullptr;
  }
  start_.notify_all();
  std::exception_ptr caller_error;
  try {
    job_(0);
  } catch (...) {
    caller_error = std::current_exception();
  }
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return running_ == 0; });
  if (caller_error) std::rethrow_exception(caller_error);
  if (worker_error_) std::rethrow_exception(worker_error_);
}

void RenderThreadPool::WorkerLoop(int worker) {
  const ScopedFlushDenormals flush_denormals;  // our own thread: for its lifetime
  std::uint64_t seen_generation = 0;
  while (true) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stopping_ || generation_ != seen_generation; });
      if (stopping_) return;
      seen_generation = generation_;
    }
    std::exception_ptr error;
    try {
      job_(worker);
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (error && !worker_error_) worker_error_ = error;
    if (--running_ == 0) done_.notify_one();
  }
}

void RenderThreadPool::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  start_.notify_all();
  for (std::thread& thread : threads_) thread.join();
  threads_.clear();
}

}  // namespace handloop::sim::internal
