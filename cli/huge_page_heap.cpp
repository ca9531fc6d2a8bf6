// Transparent huge pages for the process's heap, set up at the start of main().
//
// Why: on the paravirtual VMs of a render farm minor page faults of fresh 4 KB pages were most of a
// warm skeletal task's setup (docs/PERFORMANCE.md, "Farm tasks").
// glibc can back its heap with huge pages itself (GLIBC_TUNABLES=glibc.malloc.hugetlb=1), but
// only when the variable is set before the process starts; a farm wrapper cannot be relied on.
// So main() does the same for the main heap: blocks up to 32 MB come from the brk heap (not from
// one mmap each), the heap is grown once by a reserve that is only address space until touched,
// and the reserve is advised MADV_HUGEPAGE (THP "madvise" mode, Debian's default). A touched 2 MB
// region then costs one fault instead of 512. Where THP is "never" or absent the advice is a
// no-op (or fails and is ignored): the heap behaves as before with 4 KB pages. Values and outputs
// do not depend on it; only where malloc takes its pages from.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "cli/commands.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace deform::cli {

void use_huge_page_heap() {
#if defined(__GLIBC__) && defined(MADV_HUGEPAGE)
  constexpr std::size_t kMiB = std::size_t(1) << 20;
  constexpr std::size_t kHugePage = 2 * kMiB;     // x86-64 and arm64 (4 KB base pages) PMD size
  constexpr std::size_t kBlock = 16 * kMiB;       // below the mmap threshold: served by the heap
  constexpr std::size_t kReserve = 256 * kMiB;    // address space only; pages come when touched
  // 32 MB is the largest threshold glibc accepts (HEAP_MAX_SIZE / 2 on 64-bit); setting it also
  // stops glibc's dynamic threshold, so the heap keeps serving large blocks after frees.
  if (mallopt(M_MMAP_THRESHOLD, static_cast<int>(32 * kMiB)) == 0) return;
  // Never hand the reserve back on free (trimming would drop the advised region).
  mallopt(M_TRIM_THRESHOLD, static_cast<int>(2 * kReserve));
  mallopt(M_TOP_PAD, static_cast<int>(kBlock));
  const auto begin = reinterpret_cast<std::uintptr_t>(sbrk(0));
  std::vector<void*> blocks;
  blocks.reserve(kReserve / kBlock);
  for (std::size_t got = 0; got < kReserve; got += kBlock) {
    void* p = std::malloc(kBlock);  // only its header is written: no page of the body is touched
    if (!p) break;
    blocks.push_back(p);
  }
  for (void* p : blocks) std::free(p);  // they merge into the heap's top chunk, kept (trim threshold)
  const auto end = reinterpret_cast<std::uintptr_t>(sbrk(0));
  const std::uintptr_t first = (begin + kHugePage - 1) & ~(kHugePage - 1), last = end & ~(kHugePage - 1);
  // brk may have failed (then malloc used mmap and nothing was reserved): advise only what is ours.
  if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);  // error: 4 KB pages
#endif
}

}  // namespace deform::cli
