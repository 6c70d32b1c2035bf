#pragma once
// Wakes a consumer thread that sleeps on an empty queue, without a lock: the consumer announces
// that it is about to sleep, re-checks its queue, then waits on an eventfd with a timeout; the
// producer writes the eventfd only when the consumer announced sleep. A push therefore costs
// one atomic load unless the consumer is idle, and a wake-up is never lost (both sides use
// sequentially consistent operations on `sleeping_` around their queue access).

#include <atomic>
#include <chrono>
#include <functional>

namespace saloam::app {

class Doorbell {
 public:
  Doorbell();
  ~Doorbell();
  Doorbell(const Doorbell&) = delete;
  Doorbell& operator=(const Doorbell&) = delete;

  /// Producer, after pushing. Never blocks (a non-blocking eventfd write).
  void ring();
  /// Consumer: returns at once if `has_work()` is true, else waits for a ring or `timeout`.
  template <typename HasWork>
  void wait(std::chrono::milliseconds timeout, HasWork&& has_work) {
    sleeping_.store(true, std::memory_order_seq_cst);
    if (!has_work()) wait_fd(timeout);
    sleeping_.store(false, std::memory_order_seq_cst);
  }

 private:
  void wait_fd(std::chrono::milliseconds timeout);
  int fd_ = -1;
  std::atomic<bool> sleeping_{false};
};

}  // namespace saloam::app
