#include "daemon/logging/event_queue.hpp"

#include <time.h>

#include <algorithm>
#include <cstring>

namespace saloam::logging {

void Event::set_text(std::string_view message) {
  const std::size_t n = std::min(message.size(), text.size() - 1);
  if (n > 0) std::memcpy(text.data(), message.data(), n);  // an empty view may have a null data()
  text[n] = '\0';
}

std::string_view Event::text_view() const { return std::string_view(text.data()); }

EventQueue::EventQueue(std::size_t capacity, std::string_view thread)
    : ring_(capacity, ring::FullPolicy::kDropNewest), thread_(thread) {}

bool EventQueue::push(EventCode code, std::int64_t a, std::int64_t b, std::string_view text) {
  timespec now{};
  ::clock_gettime(CLOCK_REALTIME, &now);  // vDSO: no system call
  Event event;
  event.stamp_ns = std::int64_t{now.tv_sec} * 1'000'000'000 + now.tv_nsec;
  event.code = code;
  event.a = a;
  event.b = b;
  event.set_text(text);
  return ring_.try_push(event) != ring::PushResult::kRefused;
}

}  // namespace saloam::logging
