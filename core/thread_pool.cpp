// Fork-join pool. A parallel_for publishes the job, opens it, bumps a generation counter and
// wakes the workers; everyone (the caller too) takes chunks from an atomic counter until none
// is left. The caller returns once every chunk is done: a worker that wakes late finds the job
// closed and goes back to waiting, so a descheduled worker never stalls a dispatch.
// Workers spin for a short while on the generation counter before sleeping, so the solver's
// back-to-back level dispatches (tens of microseconds apart) do not pay for a futex wake.
#include "core/thread_pool.h"

#include <algorithm>

namespace boneless {

namespace {
constexpr int kSpinIterations = 8000;  // roughly 50-300 us (pause latency varies by CPU) of spinning before sleeping

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}
}  // namespace

ThreadPool::ThreadPool(unsigned threads)
    : stripe_claimed_(kStripes * (threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : threads)) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  workers_.reserve(threads - 1);
  for (unsigned i = 1; i < threads; ++i) workers_.emplace_back([this, i] { worker_loop(i); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_.store(true);
    generation_.fetch_add(1);
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ThreadPool::run_stripes(std::size_t self) {
  const std::size_t total = stripe_claimed_.size();
  auto run = [&](std::size_t c) {
    if (stripe_claimed_[c].exchange(1, std::memory_order_acq_rel) != 0) return;
    try {
      (*job_)(job_n_ * c / total, job_n_ * (c + 1) / total);
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex_);
      if (!error_) error_ = std::current_exception();
    }
    chunks_done_.fetch_add(1, std::memory_order_release);
  };
  for (std::size_t c = self * kStripes; c < (self + 1) * kStripes; ++c) run(c);
  for (std::size_t c = total; c-- > 0;)
    if (c / kStripes != self) run(c);
}

void ThreadPool::run_chunks() {
  const std::size_t chunks = (job_n_ + job_grain_ - 1) / job_grain_;
  for (;;) {
    std::size_t c = next_chunk_.fetch_add(1, std::memory_order_relaxed);
    if (c >= chunks) break;
    std::size_t begin = c * job_grain_;
    std::size_t end = std::min(job_n_, begin + job_grain_);
    try {
      (*job_)(begin, end);
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex_);
      if (!error_) error_ = std::current_exception();
    }
    chunks_done_.fetch_add(1, std::memory_order_release);
  }
}

void ThreadPool::worker_loop(unsigned index) {
  std::uint64_t seen = 0;
  for (;;) {
    std::uint64_t g = generation_.load(std::memory_order_acquire);
    for (int i = 0; g == seen && i < kSpinIterations; ++i) {
      cpu_relax();
      g = generation_.load(std::memory_order_acquire);
    }
    if (g == seen) {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return generation_.load(std::memory_order_acquire) != seen; });
      g = generation_.load(std::memory_order_acquire);
    }
    seen = g;
    if (stop_.load()) return;
    // seq_cst pairs with the caller's close: either the caller sees this entry and waits for
    // it, or this worker sees the job closed and leaves it alone.
    entered_.fetch_add(1);
    if (open_.load()) {
      if (affine_)
        run_stripes(index);
      else
        run_chunks();
    }
    entered_.fetch_sub(1);
  }
}

void ThreadPool::parallel_for_affine(std::size_t n, const std::function<void(std::size_t, std::size_t)>& fn) {
  if (n == 0) return;
  bool expected = false;
  if (thread_count() == 1 || n < stripe_claimed_.size() || !busy_.compare_exchange_strong(expected, true)) {
    fn(0, n);
    return;
  }
  job_ = &fn;
  job_n_ = n;
  affine_ = true;
  error_ = nullptr;
  for (auto& c : stripe_claimed_) c.store(0, std::memory_order_relaxed);
  chunks_done_.store(0, std::memory_order_relaxed);
  open_.store(true);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    generation_.fetch_add(1, std::memory_order_acq_rel);
  }
  wake_.notify_all();
  run_stripes(0);
  for (int spins = 0; chunks_done_.load(std::memory_order_acquire) != stripe_claimed_.size(); ++spins) {
    if (spins < 2000) cpu_relax(); else std::this_thread::yield();
  }
  open_.store(false);
  for (int spins = 0; entered_.load() != 0; ++spins) {
    if (spins < 2000) cpu_relax(); else std::this_thread::yield();
  }
  affine_ = false;
  job_ = nullptr;
  std::exception_ptr error = error_;
  busy_.store(false);
  if (error) std::rethrow_exception(error);
}

void ThreadPool::parallel_for(std::size_t n, std::size_t grain,
                              const std::function<void(std::size_t, std::size_t)>& fn) {
  if (n == 0) return;
  const std::size_t threads = thread_count();
  if (grain == 0) grain = std::max<std::size_t>(1, n / (4 * threads));
  // Inline when there is one thread, one chunk, or when called from inside a running job.
  bool expected = false;
  if (threads == 1 || n <= grain || !busy_.compare_exchange_strong(expected, true)) {
    for (std::size_t b = 0; b < n; b += grain) fn(b, std::min(n, b + grain));
    return;
  }
  job_ = &fn;
  job_n_ = n;
  job_grain_ = grain;
  error_ = nullptr;
  const std::size_t chunks = (n + grain - 1) / grain;
  next_chunk_.store(0, std::memory_order_relaxed);
  chunks_done_.store(0, std::memory_order_relaxed);
  open_.store(true);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    generation_.fetch_add(1, std::memory_order_acq_rel);
  }
  wake_.notify_all();
  run_chunks();
  // Chunks taken by workers may still be running; a worker preempted mid-chunk must be waited
  // for, so yield the core to it after a short spin.
  for (int spins = 0; chunks_done_.load(std::memory_order_acquire) != chunks; ++spins) {
    if (spins < 2000) cpu_relax(); else std::this_thread::yield();
  }
  open_.store(false);
  for (int spins = 0; entered_.load() != 0; ++spins) {
    if (spins < 2000) cpu_relax(); else std::this_thread::yield();
  }
  job_ = nullptr;
  std::exception_ptr error = error_;
  busy_.store(false);
  if (error) std::rethrow_exception(error);
}

}  // namespace boneless
