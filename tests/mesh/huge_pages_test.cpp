#include "hquad/mesh/huge_pages.h"

#include <gtest/gtest.h>
#include <sys/mman.h>

#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hquad/mesh/prepare.h"
#include "shapes.h"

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

TEST(HugePages, HugeVectorHoldsTheSameValuesAsAPlainOne) {
  for (std::size_t n : {std::size_t(0), std::size_t(1), std::size_t(1000), 3 * kHugePage / sizeof(int) + 7}) {
    const std::vector<int> v = detail::huge_vector<int>(n, -3);
    EXPECT_EQ(v, std::vector<int>(n, -3)) << n;
  }
  EXPECT_EQ(detail::huge_vector<double>(5), std::vector<double>(5, 0.0));
}

TEST(HugePages, ReserveKeepsSizeAndContents) {
  std::vector<std::uint32_t> v = {4, 5, 6};
  detail::reserve_huge(v, kHugePage);  // 8 MiB of room for three elements
  ASSERT_EQ(v.size(), 3u);
  EXPECT_GE(v.capacity(), kHugePage);
  EXPECT_EQ(v[0], 4u);
  EXPECT_EQ(v[2], 6u);
}

TEST(HugePages, LargeBlocksAreAlignedAndAdvised) {
  detail::LargeVector<double> small(16, 1.0), large(kHugePage / sizeof(double) + 1, 2.0);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(large.data()) % kHugePage, 0u);
  EXPECT_EQ(large.back(), 2.0);
  EXPECT_EQ(small.front(), 1.0);
  if (!thp_available()) GTEST_SKIP() << "no transparent huge pages on this kernel: nothing to advise";
  EXPECT_TRUE(advised(large.data())) << vm_flags_at(large.data());
}

TEST(HugePages, ReservedVectorIsAdvisedBeforeItsFirstWrite) {
  if (!thp_available()) GTEST_SKIP() << "no transparent huge pages on this kernel: nothing to advise";
  std::vector<double> v;
  detail::reserve_huge(v, 4 * kHugePage / sizeof(double));
  // The middle of the buffer lies in whole advised pages; nothing is written yet.
  EXPECT_TRUE(advised(v.data() + v.capacity() / 2)) << vm_flags_at(v.data() + v.capacity() / 2);
  // The check itself tells the two apart: a fresh mapping nobody advised.
  const std::size_t bytes = 4 * kHugePage;
  void* plain = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(plain, MAP_FAILED);
  EXPECT_FALSE(advised(static_cast<char*>(plain) + bytes / 2)) << vm_flags_at(static_cast<char*>(plain) + bytes / 2);
  munmap(plain, bytes);
}

// Preparation builds the mesh's per-vertex and per-halfedge arrays advised:
// a grid whose positions (24 bytes a vertex) span several huge pages.
TEST(HugePages, PreparedMeshArraysAreAdvised) {
  if (!thp_available()) GTEST_SKIP() << "no transparent huge pages on this kernel: nothing to advise";
  const shapes::Shape s = shapes::grid(500, 500);
  const PreparedMesh pm = prepare_mesh(s.poly());
  const std::vector<Vec3>& pos = pm.mesh.positions();
  ASSERT_GT(pos.size() * sizeof(Vec3), 2 * kHugePage);
  EXPECT_TRUE(advised(pos.data() + pos.size() / 2)) << vm_flags_at(pos.data() + pos.size() / 2);
  const std::vector<Triangle>& tris = pm.mesh.triangles();
  EXPECT_TRUE(advised(tris.data() + tris.size() / 2)) << vm_flags_at(tris.data() + tris.size() / 2);
}
