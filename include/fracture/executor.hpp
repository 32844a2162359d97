#pragma once
// Executor: where the fracture pipeline runs its work. FractureSystem hands each impact's
// pipeline (and body preparations) to an Executor, so they run off the simulation thread; an
// engine can give its own job system (Jolt's JobSystem, a TBB task arena, Chaos tasks) by
// implementing the two members below. ThreadPool is the default one.
//
// Contract of submit(): the task runs exactly once, on some thread, at some later time (or
// inside submit(), for an executor without threads); tasks may run concurrently and in any
// order; submit() may be called from inside a task. A task never touches the engine's world.
// Results never depend on which thread ran a task or when: every task is a pure function of its
// inputs, and FractureSystem consumes results in an order fixed by the simulation.

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>
#if defined(__linux__)
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace fracture {

class Executor {
 public:
  virtual ~Executor() = default;
  /// Runs `task` once, later or now (see the header comment). Never blocks on other tasks.
  virtual void submit(std::function<void()> task) = 0;
  /// How many tasks may run at once (>= 1): work is split into about this many chunks.
  virtual int concurrency() const = 0;
};

/// A fixed set of worker threads sharing one FIFO queue. The destructor finishes the running
/// tasks, drops the queued ones and joins.
class ThreadPool final : public Executor {
 public:
  /// `threads` workers; 0 or less: one per hardware thread (at least one). `nice` > 0 (Linux; elsewhere
  /// ignored): the workers run that much below normal scheduling priority, so that where there is
  /// no spare core the threads that own the simulation still get the CPU when they want it.
  explicit ThreadPool(int threads = 0, int nice = 0) {
    const int n = threads > 0 ? threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    workers_.reserve(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i)
      workers_.emplace_back([this, nice] {
        lower_priority(nice);
        run();
      });
  }
  ~ThreadPool() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
      queue_.clear();
    }
    wake_.notify_all();
    for (std::thread& t : workers_) t.join();
  }
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  void submit(std::function<void()> task) override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.push_back(std::move(task));
    }
    wake_.notify_one();
  }
  int concurrency() const override { return static_cast<int>(workers_.size()); }

 private:
  static void lower_priority(int nice) {
#if defined(__linux__)
    // Linux schedules threads one by one: the nice value of a thread id changes that thread only.
    if (nice > 0) (void)setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), nice);
#else
    (void)nice;
#endif
  }
  void run() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [this] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      std::function<void()> task = std::move(queue_.front());
      queue_.pop_front();
      lock.unlock();
      task();
      lock.lock();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> queue_;
  bool stop_ = false;
  std::vector<std::thread> workers_;  // last: started after the members they use
};

/// Calls f(i) for every i in [0, n), spread over the executor's workers and the calling thread;
/// returns when all calls have returned. The caller takes indices too, so it never waits on a
/// task that has not started (safe inside a task, and with a busy or thread-less executor).
/// f must not throw. nullptr or n < 2: a plain loop.
template <class F>
void parallel_for(Executor* executor, int n, F&& f) {
  const int helpers = executor ? std::min(executor->concurrency(), n - 1) : 0;
  if (helpers <= 0) {
    for (int i = 0; i < n; ++i) f(i);
    return;
  }
  struct Shared {
    std::atomic<int> next{0};
    int done = 0;  // guarded by mutex
    std::mutex mutex;
    std::condition_variable finished;
  };
  auto shared = std::make_shared<Shared>();
  // Each taker runs indices until none is left and counts them; the last count wakes the caller.
  // Late helpers find no index and only touch `shared`, which they keep alive.
  auto take = [n, shared, &f] {
    int mine = 0;
    for (int i = shared->next.fetch_add(1); i < n; i = shared->next.fetch_add(1), ++mine) f(i);
    std::lock_guard<std::mutex> lock(shared->mutex);
    shared->done += mine;
    if (shared->done == n) shared->finished.notify_all();
  };
  for (int h = 0; h < helpers; ++h)
    executor->submit([shared, n, take]() mutable {
      if (shared->next.load() < n) take();
    });
  take();
  std::unique_lock<std::mutex> lock(shared->mutex);
  shared->finished.wait(lock, [&] { return shared->done == n; });
}

}  // namespace fracture
