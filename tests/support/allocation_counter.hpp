#pragma once
// Counts heap allocations in a test binary that links esm_test_allocation_counter. It interposes
// glibc's allocator entry points (malloc, calloc, realloc, posix_memalign, aligned_alloc), where both
// operator new and Eigen's allocator end, so nothing that allocates goes unseen.

namespace esm::testing {

// Allocations since the program started, on every thread.
long allocation_count();

}  // namespace esm::testing
