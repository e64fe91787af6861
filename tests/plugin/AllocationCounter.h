#pragma once

#include <cstddef>

namespace ictus::test
{

/** Counts heap allocations made on the calling thread while alive (global operator new is replaced in the
    test executable). */
class ScopedAllocationCounter
{
public:
    ScopedAllocationCounter();
    ~ScopedAllocationCounter();

    /** Allocations on this thread since construction. */
    std::size_t count() const;

private:
    std::size_t start;
};

} // namespace ictus::test
