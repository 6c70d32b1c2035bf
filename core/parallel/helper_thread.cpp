#include "core/parallel/helper_thread.hpp"

#include "core/parallel/background.hpp"

#include <pthread.h>

#include <cassert>

namespace saloam::parallel {

HelperThread::HelperThread(std::string name, bool background)
    : name_(std::move(name)), background_(background), thread_([this] { loop(); }) {}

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
    assert(task_ == nullptr && "one task at a time: wait() before the next run()");
    task_ = task;
    call_ = call;
    error_ = nullptr;
  }
  wake_.notify_one();
}

void HelperThread::wait() {
  std::unique_lock lock(mutex_);
  done_.wait(lock, [this] { return task_ == nullptr; });
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

void HelperThread::loop() {
  pthread_setname_np(pthread_self(), name_.substr(0, 15).c_str());
  if (background_) enter_background();
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return task_ != nullptr || stop_; });
    if (task_ == nullptr) return;  // stop, with nothing pending
    void* const task = task_;
    void (*const call)(void*) = call_;
    lock.unlock();
    std::exception_ptr error;
    try {
      call(task);
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    error_ = error;
    task_ = nullptr;
    done_.notify_all();
  }
}

}  // namespace saloam::parallel
