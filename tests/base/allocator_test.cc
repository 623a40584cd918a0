// The heap policy (base/allocator.h): after it, a block of a few MiB, the size of one model's
// matrices, comes from the heap and stays there when freed, so the next simulation reuses it.
// glibc's defaults (128 KiB thresholds) would mmap it, or trim it back to the kernel when freed.
#include "base/allocator.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

namespace wt {
namespace {

// An ASan build replaces the allocator: GCC says so by __SANITIZE_ADDRESS__, Clang by
// __has_feature(address_sanitizer).
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define WT_ALLOCATOR_REPLACED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define WT_ALLOCATOR_REPLACED 1
#endif

#if defined(__GLIBC__) && !defined(WT_ALLOCATOR_REPLACED)
TEST(Allocator, FreedBlocksOfAModelStayForReuse) {
  KeepFreedMemoryForReuse();
  constexpr size_t kBlock = 8 << 20;  // 8 MiB: a 1000 x 1000 dense matrix
  char* const before = static_cast<char*>(sbrk(0));
  void* block = std::malloc(kBlock);
  ASSERT_NE(block, nullptr);
  std::memset(block, 1, kBlock);
  char* const grown = static_cast<char*>(sbrk(0));
  // From the heap (the break moved past it), not from a private mapping.
  EXPECT_GE(grown - before, static_cast<long>(kBlock));
  std::free(block);
  EXPECT_EQ(static_cast<char*>(sbrk(0)), grown) << "the heap was trimmed on free";
}
#else
TEST(Allocator, FreedBlocksOfAModelStayForReuse) {
  GTEST_SKIP() << "glibc's allocator only (an ASan build replaces it)";
}
#endif

}  // namespace
}  // namespace wt
