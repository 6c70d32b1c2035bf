#include "core/parallel/helper_thread.hpp"

#include "core/parallel/background.hpp"

#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <stdexcept>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace saloam::parallel {
namespace {

void relax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#endif
}

// Polls `until` for at most `spin`; true as soon as it holds.
template <typename Until>
bool poll(std::chrono::microseconds spin, Until until) {
  if (spin.count() == 0) return until();
  const auto deadline = std::chrono::steady_clock::now() + spin;
  for (;;) {
    for (int i = 0; i < 64; ++i) {
      if (until()) return true;
      relax();
    }
    if (std::chrono::steady_clock::now() >= deadline) return until();
  }
}

std::atomic<bool> cpus_idle{false};

// The CPUs this process may run on, read once (a unit's CPUAffinity= or taskset sets them).
const cpu_set_t& process_cpus() {
  static const cpu_set_t cpus = [] {
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof set, &set) != 0) CPU_ZERO(&set);
    return set;
  }();
  return cpus;
}

}  // namespace

void set_other_cpus_idle(bool idle) { cpus_idle.store(idle, std::memory_order_relaxed); }
bool other_cpus_idle() { return cpus_idle.load(std::memory_order_relaxed); }
std::chrono::microseconds helper_spin() { return other_cpus_idle() ? HelperThread::kRealTimeSpin : HelperThread::kSpin; }
int process_cpu_count() { return CPU_COUNT(&process_cpus()); }

void HelperThread::release_cpus(pthread_t helper) {
  steered_ = false;
  const cpu_set_t& all = process_cpus();
  if (CPU_COUNT(&all) > 0) pthread_setaffinity_np(helper, sizeof all, &all);
}

HelperThread::HelperThread(std::string name, bool background)
    : name_(std::move(name)),
      background_(background),
      // Polling on one CPU would only keep the other side from running.
      polls_(!background && process_cpu_count() >= 2),
      thread_([this] { loop(); }) {}

std::chrono::microseconds HelperThread::spin() const { return polls_ ? helper_spin() : std::chrono::microseconds{0}; }

HelperThread::~HelperThread() {
  {
    std::unique_lock lock(mutex_);
    done_.wait(lock, [this] { return task_ == nullptr; });
    stop_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

void HelperThread::start(void* task, void (*call)(void*)) {
  {
    const std::lock_guard lock(mutex_);
    // A second task while one runs (a fork-join nested in another on the same helper) would
    // overwrite the first: refuse it in every build.
    if (task_ != nullptr) throw std::logic_error("HelperThread " + name_ + ": a task is already handed over");
    // A sleeping helper is woken by the kernel on a CPU of its choosing, and where the CPUs
    // share no cache it may well choose the caller's own: the helper's half then waits for the
    // caller to block in wait(), and the fork-join runs in series (measured in saloamd at 1x:
    // the labeller's split stages took 60 % longer than in saloam-label). So the sleeping helper
    // may wake only on the other CPUs; once it runs, it lifts that limit itself. Only when
    // switched on (set_other_cpus_idle): flat out, it costs more than it gains.
    if (sleeping_ && !steered_ && other_cpus_idle()) {
      cpu_set_t others = process_cpus();
      const int here = sched_getcpu();
      if (here >= 0 && CPU_ISSET(here, &others)) CPU_CLR(here, &others);
      if (CPU_COUNT(&others) > 0 && pthread_setaffinity_np(thread_.native_handle(), sizeof others, &others) == 0) {
        steered_ = true;
      }
    }
    task_ = task;
    call_ = call;
    error_ = nullptr;
    busy_.store(true, std::memory_order_release);
    pending_.store(true, std::memory_order_release);
  }
  wake_.notify_one();  // a system call only if the helper already sleeps
}

std::exception_ptr HelperThread::call_task() const {
  try {
    call_(task_);
  } catch (...) {
    return std::current_exception();
  }
  return nullptr;
}

void HelperThread::wait() {
  // A helper being woken takes its task within the polling (30-70 us); one that has not by then
  // waits for a CPU (or was never woken: one CPU, a background helper that does not poll).
  poll(spin(), [this] { return !pending_.load(std::memory_order_acquire); });
  if (pending_.exchange(false, std::memory_order_acq_rel)) {
    // Not taken: run it here rather than wait for the helper to be scheduled.
    taken_back_.fetch_add(1, std::memory_order_relaxed);
    std::exception_ptr error = call_task();
    {
      const std::lock_guard lock(mutex_);
      task_ = nullptr;
      busy_.store(false, std::memory_order_release);
    }
    if (error) std::rethrow_exception(error);
    return;
  }
  poll(spin(), [this] { return !busy_.load(std::memory_order_acquire); });
  std::unique_lock lock(mutex_);
  done_.wait(lock, [this] { return task_ == nullptr; });
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

void HelperThread::cancel() {
  std::unique_lock lock(mutex_);
  if (!pending_.exchange(false, std::memory_order_acq_rel)) done_.wait(lock, [this] { return task_ == nullptr; });
  task_ = nullptr;
  error_ = nullptr;
  busy_.store(false, std::memory_order_release);
}

void HelperThread::loop() {
  pthread_setname_np(pthread_self(), name_.substr(0, 15).c_str());
  if (background_) enter_background();
  std::unique_lock lock(mutex_);
  for (;;) {
    if (!pending_.load(std::memory_order_acquire) && !stop_) {
      lock.unlock();
      poll(spin(), [this] { return pending_.load(std::memory_order_acquire); });
      lock.lock();
    }
    sleeping_ = true;
    wake_.wait(lock, [this] { return pending_.load(std::memory_order_acquire) || stop_; });
    sleeping_ = false;
    if (steered_) release_cpus(pthread_self());
    // The caller may have taken the task back since; then look for the next one.
    if (!pending_.exchange(false, std::memory_order_acq_rel)) {
      if (stop_) return;
      continue;
    }
    lock.unlock();
    const std::exception_ptr error = call_task();
    lock.lock();
    error_ = error;
    task_ = nullptr;
    busy_.store(false, std::memory_order_release);
    done_.notify_all();
  }
}

}  // namespace saloam::parallel
