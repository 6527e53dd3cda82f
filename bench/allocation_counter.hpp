#pragma once
// Global operator new is replaced in allocation_counter.cpp (its own translation unit, so the
// compiler cannot pair the inlined replacement with free()) to count heap allocations.
namespace scara::bench {
long allocation_count() noexcept;
}
