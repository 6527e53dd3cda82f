#pragma once
// Global operator new is replaced in allocation_counter.cpp to count heap allocations, so a
// test can prove that a real-time path allocates nothing.
namespace scara::test {
long allocation_count() noexcept;
}
