#include "app/common/command_heap.h"

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdlib>

namespace cot {

HeapRange set_up_command_heap() {
  // A run builds and frees several strings and trees of megabytes (the
  // trajectory's text, its packed form). glibc would map each from fresh
  // pages and unmap it again, and the page faults cost more than the work
  // (a fifth of a 200 s run --no-video, docs/benchmarks.md); kept on the heap,
  // the pages are reused. A command is one short process, so nothing is lost
  // by returning the memory only at exit.
  constexpr int kHeapBytes = 1 << 30;
  mallopt(M_MMAP_THRESHOLD, kHeapBytes);
  mallopt(M_TRIM_THRESHOLD, kHeapBytes);
  // Even reused, a page's first touch costs microseconds on a virtual
  // machine, and a 200 s run's frames touch a thousand and more: in huge
  // pages, where the kernel gives them on request (transparent_hugepage
  // "madvise", Debian's default), a few. Where they are off, the advice
  // changes nothing.
  char* block = static_cast<char*>(std::malloc(kHugeHeapBytes));
  if (!block) return {};
  // Advised in whole pages, from the one the block starts in: the kernel
  // backs the 2 MB-aligned stretches inside with huge pages, the rest with
  // small ones.
  const auto page = static_cast<std::uintptr_t>(::sysconf(_SC_PAGESIZE));
  HeapRange range;
  range.begin = reinterpret_cast<std::uintptr_t>(block) & ~(page - 1);
  range.end = (reinterpret_cast<std::uintptr_t>(block) + kHugeHeapBytes) & ~(page - 1);
  if (range.empty() || ::madvise(reinterpret_cast<void*>(range.begin), range.end - range.begin, MADV_HUGEPAGE) != 0)
    range = {};
  std::free(block);
  return range;
}

}  // namespace cot
