#include "hquad/mesh/huge_pages.h"

#include <gtest/gtest.h>
#include <sys/mman.h>

#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace hquad;

namespace {

constexpr std::size_t kHugePage = std::size_t(2) << 20;

bool thp_available() { return std::ifstream("/sys/kernel/mm/transparent_hugepage/enabled").good(); }

// The VmFlags of the mapping that holds address p (/proc/self/smaps); "hg"
// is the flag madvise(MADV_HUGEPAGE) sets. Empty if p is in no mapping.
std::string vm_flags_at(const void* p) {
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    std::uintptr_t lo = 0, hi = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> lo >> dash >> hi && dash == '-' && line.find(' ') != std::string::npos &&
        line.find(':') > line.find(' ')) {
      inside = a >= lo && a < hi;
      continue;
    }
    if (inside && line.rfind("VmFlags:", 0) == 0) return line;
  }
  return {};
}

bool advised(const void* p) { return vm_flags_at(p).find(" hg") != std::string::npos; }

}  // namespace

TEST(HugePages, LargeBlocksAreAlignedAndAdvised) {
  detail::LargeVector<double> small(16, 1.0), large(kHugePage / sizeof(double) + 1, 2.0);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(large.data()) % kHugePage, 0u);
  EXPECT_EQ(large.back(), 2.0);
  EXPECT_EQ(small.front(), 1.0);
  if (!thp_available()) GTEST_SKIP() << "no transparent huge pages on this kernel: nothing to advise";
  EXPECT_TRUE(advised(large.data())) << vm_flags_at(large.data());
}

TEST(HugePages, AdviceCoversTheWholePagesOfABuffer) {
  if (!thp_available()) GTEST_SKIP() << "no transparent huge pages on this kernel: nothing to advise";
  const std::size_t bytes = 4 * kHugePage;
  char* advised_block =
      static_cast<char*>(mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0));
  char* plain =
      static_cast<char*>(mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0));
  ASSERT_NE(advised_block, MAP_FAILED);
  ASSERT_NE(plain, MAP_FAILED);
  // Not page-aligned at either end: the whole pages inside are advised.
  detail::advise_huge_pages(advised_block + 100, bytes - 200);
  EXPECT_TRUE(advised(advised_block + bytes / 2)) << vm_flags_at(advised_block + bytes / 2);
  // The check itself tells the two apart: a fresh mapping nobody advised.
  EXPECT_FALSE(advised(plain + bytes / 2)) << vm_flags_at(plain + bytes / 2);
  // Below one huge page nothing is advised.
  detail::advise_huge_pages(plain + bytes / 2, kHugePage - 4096);
  EXPECT_FALSE(advised(plain + bytes / 2)) << vm_flags_at(plain + bytes / 2);
  munmap(advised_block, bytes);
  munmap(plain, bytes);
}
