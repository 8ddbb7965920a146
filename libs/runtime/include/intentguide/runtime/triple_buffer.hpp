#pragma once
// Lock-free single-producer / single-consumer hand-off of the latest value: the writer never
// waits for the reader and the reader always gets the newest complete value (older ones are
// dropped). Three slots; an atomic index exchange publishes. Real-time safe: no allocation,
// no exceptions, no locks.
#include <atomic>
#include <cstdint>

namespace intentguide::runtime {

template <class T>
class TripleBuffer {
 public:
  TripleBuffer() = default;
  explicit TripleBuffer(const T& initial) {
    for (auto& s : slots_) s = initial;
  }

  /// Writer: the slot to fill, then publish().
  T& writeSlot() noexcept { return slots_[write_]; }
  void publish() noexcept {
    const std::uint32_t previous = middle_.exchange(write_ | kFresh, std::memory_order_acq_rel);
    write_ = previous & kIndex;
  }
  void write(const T& value) noexcept {
    writeSlot() = value;
    publish();
  }

  /// Reader: true when a value newer than the last read was taken; `latest()` is it.
  bool update() noexcept {
    if (!(middle_.load(std::memory_order_relaxed) & kFresh)) return false;
    const std::uint32_t previous = middle_.exchange(read_, std::memory_order_acq_rel);
    read_ = previous & kIndex;
    return true;
  }
  [[nodiscard]] const T& latest() const noexcept { return slots_[read_]; }

 private:
  static constexpr std::uint32_t kFresh = 4, kIndex = 3;
  T slots_[3]{};
  std::uint32_t write_{0}, read_{1};
  std::atomic<std::uint32_t> middle_{2};
};

}  // namespace intentguide::runtime
