#pragma once

// A counting global allocator for the allocation tests: every replaceable operator new (plain,
// array, nothrow, aligned, aligned nothrow) counts the calls made by a thread that has counting
// on, and every operator delete frees what they gave. Defined in counting_allocator.cpp; linking
// that file into an executable replaces the allocator of the whole program.

#include <cstdint>

namespace snake::testing {

/// Counts the operator new calls the current thread makes while alive (nesting is not
/// supported). Catch's own assertions allocate: check the count after the scope ends.
class CountAllocations {
 public:
  CountAllocations();
  ~CountAllocations();
  CountAllocations(const CountAllocations&) = delete;
  CountAllocations& operator=(const CountAllocations&) = delete;

  /// Calls so far in this scope.
  std::uint64_t count() const;

 private:
  std::uint64_t before_;
};

/// Stops counting on this thread while alive and restores what was before: for code inside a
/// counted scope that is not under test (the simulated servos behind the bus).
class PauseCounting {
 public:
  PauseCounting();
  ~PauseCounting();
  PauseCounting(const PauseCounting&) = delete;
  PauseCounting& operator=(const PauseCounting&) = delete;

 private:
  bool was_counting_;
};

/// Every counted call of this thread since the program started.
std::uint64_t counted_allocations();

}  // namespace snake::testing
