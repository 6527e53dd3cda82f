#pragma once
// Global operator new is replaced in allocation_counter.cpp (its own translation unit, so the
// compiler cannot pair the inlined replacement with free()) to count heap allocations, so a test
// or a benchmark (bench/controller_bench.cpp) can prove that a real-time path allocates nothing.
// The one copy: tests and bench compile this file.
namespace scara::test {
long allocation_count() noexcept;
}
