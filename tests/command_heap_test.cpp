// The command heap (app/common/command_heap.h): what a command allocates
// after setting it up lies in the range advised for huge pages, and the
// kernel has that range marked so. Each test runs in its own process
// (ctest), as a command does.

#include "app/common/command_heap.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace cot {
namespace {

// The VmFlags of the mapping of /proc/self/smaps that holds `address`.
std::string vm_flags_at(std::uintptr_t address) {
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    std::uintptr_t begin = 0, end = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> begin >> dash >> end && dash == '-') {
      inside = begin <= address && address < end;
      continue;
    }
    if (inside && line.rfind("VmFlags:", 0) == 0) return line;
  }
  return "";
}

TEST(CommandHeap, WhatFollowsIsAllocatedInTheRangeAdvisedForHugePages) {
  if (!std::filesystem::exists("/sys/kernel/mm/transparent_hugepage/enabled"))
    GTEST_SKIP() << "this kernel has no transparent huge pages";
  const HeapRange range = set_up_command_heap();
  ASSERT_FALSE(range.empty());
  EXPECT_GE(range.end - range.begin, kHugeHeapBytes - 4096);
  // A block of a run's frames' size comes from the range, which the kernel
  // has marked "hg" (advised MADV_HUGEPAGE).
  constexpr std::size_t kBytes = std::size_t{8} << 20;
  void* block = std::malloc(kBytes);
  const auto address = reinterpret_cast<std::uintptr_t>(block);
  EXPECT_TRUE(range.begin <= address && address + kBytes <= range.end)
      << block << " not in " << std::hex << range.begin << "-" << range.end;
  const std::string flags = vm_flags_at(address);
  EXPECT_NE(flags.find(" hg"), std::string::npos) << flags;
  EXPECT_EQ(vm_flags_at(address + kBytes - 1), flags);
  std::free(block);
}

}  // namespace
}  // namespace cot
