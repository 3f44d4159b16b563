// The one definition of the test binary's operator new / delete (see allocation_guard.h), and
// tests that the guard does what the hostile-size tests rely on.
#include "test_support/allocation_guard.h"

#include <algorithm>
#include <cstdlib>
#include <new>
#include <vector>

#include <gtest/gtest.h>

namespace pbvs {
namespace test {
namespace {
thread_local AllocationGuard* current_guard = nullptr;
}  // namespace

AllocationGuard::AllocationGuard(std::size_t max_bytes)
    : max_bytes_(max_bytes), previous_(current_guard) {
  current_guard = this;
}

AllocationGuard::~AllocationGuard() { current_guard = previous_; }

AllocationGuard* AllocationGuard::Current() { return current_guard; }

void AllocationGuard::Record(std::size_t bytes) {
  for (AllocationGuard* guard = this; guard != nullptr; guard = guard->previous_) {
    guard->largest_ = std::max(guard->largest_, bytes);
  }
  if (bytes > max_bytes_) {
    ++refused_;
    throw std::bad_alloc();
  }
}

}  // namespace test
}  // namespace pbvs

// Replacements of the global allocation functions (the array and nothrow forms of libstdc++
// call these). Without a guard they behave as the default ones.
void* operator new(std::size_t bytes) {
  if (pbvs::test::AllocationGuard* guard = pbvs::test::AllocationGuard::Current()) {
    guard->Record(bytes);
  }
  if (bytes == 0) bytes = 1;
  for (;;) {
    if (void* p = std::malloc(bytes)) return p;
    const std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) throw std::bad_alloc();
    handler();
  }
}

void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t /*bytes*/) noexcept { std::free(p); }

namespace pbvs {
namespace test {
namespace {

// An explicit call, which the compiler may not elide as it may a new-expression.
void AllocateAndFree(std::size_t bytes) { ::operator delete(::operator new(bytes)); }

TEST(AllocationGuardTest, RefusesRequestsAboveItsCapAndRecordsTheLargest) {
  AllocationGuard guard(1024);
  void* small = ::operator new(1000);
  ::operator delete(small);
  EXPECT_EQ(guard.largest(), 1000u);
  EXPECT_EQ(guard.refused(), 0);
  EXPECT_THROW(AllocateAndFree(1025), std::bad_alloc);
  EXPECT_EQ(guard.refused(), 1);
  EXPECT_EQ(guard.largest(), 1025u);
}

TEST(AllocationGuardTest, StopsTheHugeResizeABadDecoderWouldMake) {
  std::vector<double> joints;
  {
    AllocationGuard guard;
    // 2^28 doubles: the 2 GB a 44-byte message could make an unchecked decoder allocate.
    EXPECT_THROW(joints.resize(std::size_t{1} << 28), std::bad_alloc);
    EXPECT_EQ(guard.refused(), 1);
  }
  EXPECT_TRUE(joints.empty());
}

TEST(AllocationGuardTest, NestedGuardsReportToTheOuterAndTheCapEndsWithTheGuard) {
  AllocationGuard outer(std::size_t{1} << 30);
  {
    AllocationGuard inner(100);
    EXPECT_THROW(AllocateAndFree(200), std::bad_alloc);
    EXPECT_EQ(inner.refused(), 1);
  }
  EXPECT_EQ(outer.largest(), 200u);
  EXPECT_EQ(outer.refused(), 0);
  // The inner cap is gone: the same request now succeeds.
  void* p = ::operator new(200);
  ::operator delete(p);
  EXPECT_EQ(outer.refused(), 0);
}

}  // namespace
}  // namespace test
}  // namespace pbvs
