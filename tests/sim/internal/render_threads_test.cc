#include "sim/internal/render_threads.h"

#include <gtest/gtest.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

namespace handloop::sim::internal {
namespace {

constexpr unsigned kFlushBits = _MM_FLUSH_ZERO_ON | _MM_DENORMALS_ZERO_ON;

TEST(RenderThreads, PoolRunsEveryJobOnceWithJobZeroOnTheCaller) {
  constexpr int kSize = 4;
  std::vector<std::atomic<int>> calls(kSize);
  std::vector<std::thread::id> ran_on(kSize);
  std::vector<unsigned> flush_mode(kSize);
  RenderThreadPool pool(kSize, [&](int k) {
    ++calls[k];
    ran_on[k] = std::this_thread::get_id();
    flush_mode[k] = _mm_getcsr() & kFlushBits;
  });
  for (int run = 1; run <= 3; ++run) {
    pool.Run();  // returns only once every job has finished
    for (int k = 0; k < kSize; ++k) EXPECT_EQ(calls[k], run) << k;
  }
  EXPECT_EQ(ran_on[0], std::this_thread::get_id());
  for (int k = 1; k < kSize; ++k) {
    EXPECT_NE(ran_on[k], std::this_thread::get_id()) << k;
    EXPECT_EQ(flush_mode[k], kFlushBits) << "worker " << k << " must flush denormals";
  }
}

TEST(RenderThreads, PoolOfOneRunsOnTheCallerOnly) {
  int calls = 0;
  std::thread::id ran_on;
  RenderThreadPool pool(1, [&](int k) {
    EXPECT_EQ(k, 0);
    ++calls;
    ran_on = std::this_thread::get_id();
  });
  pool.Run();
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(ran_on, std::this_thread::get_id());
}

TEST(RenderThreads, PoolRethrowsAJobsExceptionAndStaysUsable) {
  std::atomic<int> throwing{2};  // the job index that throws; -1: none
  std::atomic<int> finished{0};
  RenderThreadPool pool(3, [&](int k) {
    if (k == throwing) throw std::runtime_error("job failed");
    ++finished;
  });
  EXPECT_THROW(pool.Run(), std::runtime_error);  // a worker's
  EXPECT_EQ(finished, 2);                        // the others still ran
  throwing = 0;
  EXPECT_THROW(pool.Run(), std::runtime_error);  // the caller's own job
  EXPECT_EQ(finished, 4);
  throwing = -1;
  EXPECT_NO_THROW(pool.Run());
  EXPECT_EQ(finished, 7);
}

TEST(RenderThreads, ScopedFlushDenormalsRestoresTheCallersMode) {
  const unsigned before = _mm_getcsr();
  _mm_setcsr(before & ~kFlushBits);  // start with both modes off
  {
    const ScopedFlushDenormals flush;
    EXPECT_EQ(_mm_getcsr() & kFlushBits, kFlushBits);
    volatile float tiny = 1e-39f;  // denormal: read as 0 under DAZ
    EXPECT_EQ(tiny * 1.f, 0.f);
  }
  EXPECT_EQ(_mm_getcsr() & kFlushBits, 0u);
  _mm_setcsr(before);
}

}  // namespace
}  // namespace handloop::sim::internal
