// Counts heap allocations of this test binary (operator new is replaced in allocation_counter.cc), so tests can
// pin that a hot path does not allocate.
#pragma once

#include <cstddef>

namespace hmpc {
namespace test {

/// Number of calls to operator new since the program started.
size_t AllocationCount();

}  // namespace test
}  // namespace hmpc
