// Counts every heap allocation of the process while armed: the global operator new/delete
// and the C allocator are replaced (this header's .cpp defines them), so an allocation from
// the firmware, the plant, Eigen or the standard library is seen whatever path it takes.
#pragma once

#include <cstdint>

namespace windhover::test {

void arm_allocation_counter() noexcept;
void disarm_allocation_counter() noexcept;
/// Allocations (new, new[], malloc, calloc, realloc, aligned) while armed.
std::uint64_t counted_allocations() noexcept;

}  // namespace windhover::test
