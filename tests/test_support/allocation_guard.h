#pragma once
// A scoped cap on single heap allocations (operator new) on the calling thread, for tests
// that feed hostile sizes (an array count of 2^31 - 1, an event length of 2 GB) to code that
// must refuse them before allocating anything. While an AllocationGuard is alive, a request
// above its cap throws std::bad_alloc instead of reserving (and zeroing) gigabytes, and is
// counted: a regression then fails the test instead of ballooning the test machine's memory.
//
// allocation_guard_test.cpp replaces the global operator new / delete (malloc and free, as
// the default ones; without a guard nothing changes) and tests the guard itself.

#include <cstddef>

namespace pbvs {
namespace test {

class AllocationGuard {
 public:
  // Requests of more than max_bytes throw std::bad_alloc while this guard is alive.
  explicit AllocationGuard(std::size_t max_bytes = std::size_t{1} << 20);
  ~AllocationGuard();
  AllocationGuard(const AllocationGuard&) = delete;
  AllocationGuard& operator=(const AllocationGuard&) = delete;

  // The largest single request on this thread while this guard was alive (0 if none).
  std::size_t largest() const { return largest_; }
  // Requests above the cap, refused with std::bad_alloc.
  int refused() const { return refused_; }
  std::size_t max_bytes() const { return max_bytes_; }

  // For the replaced operator new only.
  static AllocationGuard* Current();
  void Record(std::size_t bytes);

 private:
  std::size_t max_bytes_;
  std::size_t largest_ = 0;
  int refused_ = 0;
  AllocationGuard* previous_;
};

}  // namespace test
}  // namespace pbvs
