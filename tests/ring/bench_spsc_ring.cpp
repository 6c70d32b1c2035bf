// Two-thread SpscRing throughput: a producer thread pushes, the benchmark thread pops.
// build/bench/bench_spsc_ring; figures in BENCHMARK.md (## Sources).

#include <benchmark/benchmark.h>

#include <atomic>
#include <thread>

#include "core/ring/spsc_ring.hpp"
#include "drivers/velodyne/raw_packet.hpp"

namespace {

using saloam::ring::FullPolicy;
using saloam::ring::PushResult;
using saloam::ring::SpscRing;

constexpr std::uint64_t kItemsPerIteration = 1 << 18;

// The producer pushes kItemsPerIteration items; under drop-newest it retries a refused push
// (lossless), under drop-oldest the ring overwrites (counter "delivered" = share received).
// Both sides yield when they find the ring full/empty, so that on a machine with more runnable
// threads than cores the other side gets to run (pure spinning measures the scheduler instead).
template <typename T>
void transfer(benchmark::State& state, FullPolicy policy) {
  const auto capacity = static_cast<std::size_t>(state.range(0));
  std::uint64_t delivered = 0;
  for (auto _ : state) {
    SpscRing<T> ring(capacity, policy);
    std::atomic<bool> done{false};
    std::thread producer([&] {
      T item{};
      for (std::uint64_t i = 0; i < kItemsPerIteration; ++i) {
        reinterpret_cast<std::uint64_t&>(item) = i;
        while (ring.try_push(item) == PushResult::kRefused) std::this_thread::yield();
      }
      done.store(true, std::memory_order_release);
    });
    T out{};
    std::uint64_t checksum = 0;
    for (;;) {
      const bool finished = done.load(std::memory_order_acquire);
      if (ring.try_pop(out)) {
        checksum += reinterpret_cast<const std::uint64_t&>(out);
        ++delivered;
      } else if (finished) {
        break;
      } else {
        std::this_thread::yield();
      }
    }
    producer.join();
    benchmark::DoNotOptimize(checksum);
  }
  const auto items = static_cast<double>(state.iterations() * kItemsPerIteration);
  state.SetItemsProcessed(static_cast<std::int64_t>(items));
  state.SetBytesProcessed(static_cast<std::int64_t>(items * sizeof(T)));
  state.counters["delivered"] = static_cast<double>(delivered) / items;
}

void BM_RingU64DropNewest(benchmark::State& state) { transfer<std::uint64_t>(state, FullPolicy::kDropNewest); }
void BM_RingU64DropOldest(benchmark::State& state) { transfer<std::uint64_t>(state, FullPolicy::kDropOldest); }
void BM_RingRawPacketDropNewest(benchmark::State& state) {
  transfer<saloam::velodyne::RawPacket>(state, FullPolicy::kDropNewest);
}

// One thread pushes and pops in bursts of 64: the cost of the operations themselves, without
// cache-line transfers between cores (stable on a loaded machine, unlike the two-thread runs).
template <typename T>
void same_thread(benchmark::State& state, FullPolicy policy) {
  SpscRing<T> ring(1024, policy);
  T item{};
  T out{};
  std::uint64_t checksum = 0;
  for (auto _ : state) {
    for (std::uint64_t i = 0; i < 64; ++i) {
      reinterpret_cast<std::uint64_t&>(item) = i;
      ring.try_push(item);
    }
    for (int i = 0; i < 64; ++i) {
      ring.try_pop(out);
      checksum += reinterpret_cast<const std::uint64_t&>(out);
    }
  }
  benchmark::DoNotOptimize(checksum);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * 64));
}
void BM_RingU64SameThreadDropNewest(benchmark::State& state) { same_thread<std::uint64_t>(state, FullPolicy::kDropNewest); }
void BM_RingU64SameThreadDropOldest(benchmark::State& state) { same_thread<std::uint64_t>(state, FullPolicy::kDropOldest); }
void BM_RingRawPacketSameThread(benchmark::State& state) {
  same_thread<saloam::velodyne::RawPacket>(state, FullPolicy::kDropNewest);
}
BENCHMARK(BM_RingU64SameThreadDropNewest);
BENCHMARK(BM_RingU64SameThreadDropOldest);
BENCHMARK(BM_RingRawPacketSameThread);

BENCHMARK(BM_RingU64DropNewest)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RingU64DropOldest)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RingRawPacketDropNewest)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
