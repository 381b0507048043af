#pragma once
// The heap of one short command (cotransport's main sets it up first).

#include <cstddef>
#include <cstdint>

namespace cot {

// The address range advised for transparent huge pages; empty when none was.
struct HeapRange {
  std::uintptr_t begin = 0, end = 0;
  bool empty() const { return end <= begin; }
};

// How much of the heap is advised.
inline constexpr std::size_t kHugeHeapBytes = std::size_t{64} << 20;

// Sets this process's heap up for one command that builds and frees large
// blocks: every block from the heap, and nothing given back until exit,
// so that freed pages are reused instead of unmapped and faulted in again;
// then grows the heap by kHugeHeapBytes of address space, advises it for
// transparent huge pages, and gives it back to malloc, which serves what
// follows from it. It is backed as it is touched, 2 MB at a time where
// the kernel gives huge pages.
HeapRange set_up_command_heap();

}  // namespace cot
