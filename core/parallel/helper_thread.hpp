#pragma once
// Fork-join inside one stage: a persistent thread that runs one task while the calling thread
// runs another, for the parts of a stage that read the same inputs and write disjoint outputs
// (so the result does not depend on which finishes first: deterministic).
//
//   HelperThread helper("saloam-labels2");
//   fork_join(&helper, [&] { a(); }, [&] { b(); });  // a here, b on the helper (here if it is late); both done after
//   for_halves(&helper, n, [&](std::size_t begin, std::size_t end) { ... });  // a loop in two halves
//
// A stage hands its helper tasks in bursts (the ground segmenter one per concentric ring, a
// few hundred microseconds each), and a wake-up through the kernel costs 20-25 us a fork-join on
// the 2-core vehicle computer. So both sides of a helper on the pose's path (not a background
// one) first poll for a while (kSpin) before they sleep on a condition variable: within a
// burst a task is handed over and joined in about a microsecond. The polling is bounded:
// between bursts the helper sleeps, and leaves the core to the other stages. A background
// helper (mapping's) never polls: there the cycles matter more than the microseconds.
//
// A task the helper has not taken when the caller has finished its own half and polled as long
// is taken back and run by the caller (HelperThread::wait): the helper is late, its CPU busy
// with another thread or taken by the hypervisor, and waiting for it would leave the caller's
// CPU idle for as long. Either way each task runs once, on outputs no other task writes: the
// same result.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <mutex>
#include <pthread.h>
#include <string>
#include <thread>
#include <utility>

namespace saloam::parallel {

class HelperThread {
 public:
  /// `name`: the thread's name in top and /proc (at most 15 characters). A `background` helper
  /// enters background scheduling (background.hpp), as the thread it helps should, and never polls.
  explicit HelperThread(std::string name, bool background = false);
  ~HelperThread();  ///< waits for a running task, then stops the thread
  HelperThread(const HelperThread&) = delete;
  HelperThread& operator=(const HelperThread&) = delete;

  /// Hands `task` to the helper and returns at once; `task` must outlive the matching wait().
  /// One task at a time: call wait() before the next run() (a second one throws std::logic_error).
  template <typename F>
  void run(F& task) {
    start(&task, [](void* f) { (*static_cast<F*>(f))(); });
  }
  /// Returns once the task has finished; rethrows what it threw. A task the helper has not
  /// taken within the polling is run here, on the calling thread.
  void wait();
  /// Drops the task if the helper has not taken it, else waits for it to finish; what it threw
  /// is dropped too. For a caller that fails before its wait().
  void cancel();
  /// Tasks that wait() ran on the calling thread because the helper had not taken them.
  std::uint64_t taken_back() const { return taken_back_.load(std::memory_order_relaxed); }

  /// How long each side polls before it sleeps, the helper for the next task, the caller for
  /// the helper's end: long enough for the gaps within a burst, short enough not to take much
  /// of a core the other stages need when the pipeline runs flat out. The default; see
  /// set_other_cpus_idle().
  static constexpr std::chrono::microseconds kSpin{20};
  /// The polling for a process whose other CPU is mostly idle when a stage forks (saloamd in
  /// real time): there a helper that fell asleep in the gaps between a stage's forks (the
  /// labeller's serial steps take 0.1-0.6 ms) cost a wake-up each, and the cycles it would
  /// have polled for are idle anyway. In saloamd at 1x the labels thread took about 0.5-1 ms
  /// a scan less (BENCHMARK.md, ## Daemon).
  static constexpr std::chrono::microseconds kRealTimeSpin{200};

 private:
  void start(void* task, void (*call)(void*));
  std::chrono::microseconds spin() const;  ///< how long to poll now
  void loop();
  /// Runs the task on the calling thread; returns what it threw.
  std::exception_ptr call_task() const;
  /// Lets the helper run on every CPU of the process again (mutex_ held).
  void release_cpus(pthread_t helper);

  std::string name_;
  bool background_;
  bool polls_;  // not a background helper, and there is another CPU to poll on
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  void* task_ = nullptr;  // guarded by mutex_; non-null while a task is pending or running
  void (*call_)(void*) = nullptr;
  // Mirror task_ != nullptr for polling without the mutex (set and cleared under it).
  std::atomic<bool> busy_{false};
  // Handed over and taken by neither side yet: set under mutex_ by start(), cleared by the one
  // side (helper or caller) whose exchange finds it set.
  std::atomic<bool> pending_{false};
  std::atomic<std::uint64_t> taken_back_{0};
  std::exception_ptr error_;
  bool stop_ = false;
  bool sleeping_ = false;  // guarded by mutex_: the helper waits on wake_ (not polling)
  bool steered_ = false;   // guarded by mutex_: start() kept the sleeping helper off the caller's CPU
  std::thread thread_;     // last: started once the members above exist
};

/// Process-wide, off by default: the other CPUs are mostly idle when a stage forks (saloamd in
/// real time, saloam-label). Then a sleeping helper handed a task is woken off the caller's CPU
/// (see HelperThread::start; the labeller's split stages ran 60 % longer without it in saloamd),
/// and both sides poll kRealTimeSpin instead of kSpin before they sleep. Both cost throughput
/// when every CPU is busy (an offline run flat out: a steered helper then waits for a busy CPU
/// while the caller's sits idle, and polling takes cycles a stage needs). Set once, before the
/// stages run (the polling follows at each helper's next poll).
void set_other_cpus_idle(bool idle);
bool other_cpus_idle();
/// How long the helpers that poll do so before they sleep, as other_cpus_idle() says.
std::chrono::microseconds helper_spin();
/// The CPUs this process may run on (a unit's CPUAffinity= or taskset sets them), read once.
int process_cpu_count();

/// Runs `on_helper` on `helper` and `here` on the calling thread, and returns when both are
/// done (rethrowing the first failure, the caller's own first). Without a helper (nullptr), or
/// when the helper has not taken it within the polling after `here`, `on_helper` runs after
/// `here` on the calling thread; if `here` throws, it runs only if the helper had taken it.
template <typename Here, typename OnHelper>
void fork_join(HelperThread* helper, Here&& here, OnHelper&& on_helper) {
  if (helper == nullptr) {
    here();
    on_helper();
    return;
  }
  helper->run(on_helper);
  try {
    here();
  } catch (...) {
    helper->cancel();  // a running on_helper uses state the caller owns: let it finish first
    throw;
  }
  helper->wait();
}

/// Runs body(begin, end) over [0, n) in two halves: [0, n / 2) here, [n / 2, n) on `helper`
/// (all here without one). For loops whose iterations read shared inputs and write disjoint
/// outputs: the result is the one a single thread gives.
template <typename Body>
void for_halves(HelperThread* helper, std::size_t n, Body&& body) {
  if (helper == nullptr) {
    body(std::size_t{0}, n);
    return;
  }
  const std::size_t mid = n / 2;
  fork_join(helper, [&] { body(std::size_t{0}, mid); }, [&] { body(mid, n); });
}

}  // namespace saloam::parallel
