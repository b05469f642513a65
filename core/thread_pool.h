// A fixed pool of worker threads for fork-join loops. The solver dispatches one hierarchy
// level (a few hundred vertices) at a time, so dispatch must cost microseconds: workers spin
// briefly on a generation counter before sleeping, and the calling thread takes chunks too.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace boneless {

class ThreadPool {
 public:
  // threads = total threads that run a parallel_for, the caller included; 0 picks
  // std::thread::hardware_concurrency(). threads == 1 runs everything inline.
  explicit ThreadPool(unsigned threads = 0);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  unsigned thread_count() const { return static_cast<unsigned>(workers_.size()) + 1; }

  // Calls fn(begin, end) over disjoint chunks covering [0, n), each at most `grain` items
  // (grain 0 = n / (4 * threads)), and returns when every chunk is done. The first exception
  // thrown by fn is rethrown here after all chunks finish. Not reentrant: fn must not call
  // parallel_for on the same pool (it would run inline, serially, which is still correct).
  void parallel_for(std::size_t n, std::size_t grain, const std::function<void(std::size_t, std::size_t)>& fn);

  // Like parallel_for, but chunk ownership follows the index: [0, n) is cut into kStripes
  // stripes per thread, thread p (the caller is 0) runs its own p-th share of the range first,
  // in order, and then takes the stripes others have not started, from the far end. A loop that
  // is run again and again over the same index space then keeps each stretch of memory in one
  // core's cache (the solver's level replays write positions that the other core would
  // otherwise hold, and writing another core's cache line costs far more than the arithmetic),
  // while a late or descheduled worker only loses its stripes to the caller.
  void parallel_for_affine(std::size_t n, const std::function<void(std::size_t, std::size_t)>& fn);
  static constexpr std::size_t kStripes = 4;

 private:
  void worker_loop(unsigned index);
  void run_chunks();
  void run_stripes(std::size_t self);  // parallel_for_affine's share of thread `self`

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<bool> stop_{false};
  std::atomic<bool> busy_{false};

  // The job being run.
  const std::function<void(std::size_t, std::size_t)>* job_ = nullptr;
  std::size_t job_n_ = 0, job_grain_ = 1;
  std::atomic<std::size_t> next_chunk_{0};
  // parallel_for_affine: one claim flag per stripe.
  bool affine_ = false;
  std::vector<std::atomic<std::uint8_t>> stripe_claimed_;
  std::atomic<std::size_t> chunks_done_{0};
  // A worker takes part only while the job is open; the caller closes it once every chunk is
  // done and then waits only for workers inside their entry check (never for a worker that
  // the OS has not scheduled yet, which on a loaded machine can take milliseconds).
  std::atomic<bool> open_{false};
  std::atomic<unsigned> entered_{0};
  std::exception_ptr error_;
  std::mutex error_mutex_;
};

}  // namespace boneless
