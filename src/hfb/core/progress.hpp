// How far a long stage has got, for a progress bar: a stage sets the total and adds work done
// as it goes, from any thread; a display reads it from another thread.
#pragma once

#include <atomic>
#include <cstdint>

namespace hfb {

class WorkCounter {
 public:
  /// Starts counting `total` items called `unit` ("faces covered"; a string literal).
  void start(std::int64_t total, const char* unit) {
    unit_.store(unit);
    done_.store(0);
    total_.store(total);
  }
  void add(std::int64_t items = 1) { done_.fetch_add(items, std::memory_order_relaxed); }
  void set(std::int64_t done) { done_.store(done, std::memory_order_relaxed); }
  /// Back to "not counted" (total 0), at the start of every stage.
  void reset() { start(0, ""); }

  [[nodiscard]] std::int64_t done() const { return done_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::int64_t total() const { return total_.load(); }
  [[nodiscard]] const char* unit() const { return unit_.load(); }

 private:
  std::atomic<std::int64_t> done_{0};
  std::atomic<std::int64_t> total_{0};
  std::atomic<const char*> unit_{""};
};

/// Counts on `counter` when there is one; stages take a nullable pointer.
inline void count_start(WorkCounter* counter, std::int64_t total, const char* unit) {
  if (counter) counter->start(total, unit);
}
inline void count_add(WorkCounter* counter, std::int64_t items = 1) {
  if (counter) counter->add(items);
}

}  // namespace hfb
