// The allocation counter of support/allocation_counter.hpp: this file defines the C allocator's
// entry points, so that the dynamic linker binds every call of the program and of its shared
// libraries to them (symbol interposition); each forwards to glibc's own allocator (__libc_*),
// so a block is freed by glibc's free as usual. Only for a test executable without a sanitizer,
// whose runtime interposes the same functions (tests/CMakeLists.txt).
#include "support/allocation_counter.hpp"

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include <dlfcn.h>
#include <link.h>

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* block, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
}

namespace {

std::atomic<bool> g_counting{false};  ///< count allocations while true.
std::atomic<long> g_counted{0};       ///< allocations counted, NLopt's apart.
std::atomic<long> g_nlopt{0};         ///< allocations made by NLopt's code while counting.

/// The executable segment of NLopt's shared library, [begin, end): a return address in it is a
/// call of NLopt's own code. Found once, before the first count.
struct CodeRange {
  std::uintptr_t begin = 0, end = 0;
};
CodeRange g_nlopt_code;

/// dl_iterate_phdr()'s callback: if an executable segment of this object holds the address in
/// data->begin, writes that segment into *data and ends the walk (1; -1 for the executable itself).
int find_segment(dl_phdr_info* info, std::size_t, void* data) {
  auto* range = static_cast<CodeRange*>(data);
  const auto target = range->begin;  // the address looked for, on entry
  for (int i = 0; i < info->dlpi_phnum; ++i) {
    const ElfW(Phdr)& ph = info->dlpi_phdr[i];
    if (ph.p_type != PT_LOAD || (ph.p_flags & PF_X) == 0) continue;
    const std::uintptr_t begin = info->dlpi_addr + ph.p_vaddr;
    if (target >= begin && target < begin + ph.p_memsz) {
      range->end = begin + ph.p_memsz;
      range->begin = begin;
      return info->dlpi_name == nullptr || info->dlpi_name[0] == '\0' ? -1 : 1;
    }
  }
  return 0;
}

/// NLopt's executable segment, from the address of one of its functions. Aborts if NLopt is not
/// a shared library of its own (linked into the executable, its calls could not be told apart).
CodeRange nlopt_code() {
  void* symbol = dlsym(RTLD_DEFAULT, "nlopt_optimize");
  CodeRange range;
  range.begin = reinterpret_cast<std::uintptr_t>(symbol);
  if (symbol == nullptr || dl_iterate_phdr(find_segment, &range) != 1) {
    std::fprintf(stderr, "allocation_counter: NLopt is not a shared library of its own\n");
    std::abort();
  }
  return range;
}

void note(void* caller) {
  if (!g_counting.load(std::memory_order_relaxed)) return;
  const auto address = reinterpret_cast<std::uintptr_t>(caller);
  if (address >= g_nlopt_code.begin && address < g_nlopt_code.end) {
    g_nlopt.fetch_add(1, std::memory_order_relaxed);
  } else {
    g_counted.fetch_add(1, std::memory_order_relaxed);
  }
}

}  // namespace

namespace vpc::test {

void start_counting_allocations() {
  if (g_nlopt_code.end == 0) g_nlopt_code = nlopt_code();
  g_counted = 0;
  g_nlopt = 0;
  g_counting = true;
}

long stop_counting_allocations() {
  g_counting = false;
  return g_counted.load();
}

long nlopt_allocations() { return g_nlopt.load(); }

}  // namespace vpc::test

// The interposed entry points. noinline keeps each one's return address that of its caller.
extern "C" {

__attribute__((noinline)) void* malloc(std::size_t size) noexcept {
  note(__builtin_return_address(0));
  return __libc_malloc(size);
}

__attribute__((noinline)) void* calloc(std::size_t count, std::size_t size) noexcept {
  note(__builtin_return_address(0));
  return __libc_calloc(count, size);
}

__attribute__((noinline)) void* realloc(void* block, std::size_t size) noexcept {
  note(__builtin_return_address(0));
  return __libc_realloc(block, size);
}

__attribute__((noinline)) void* memalign(std::size_t alignment, std::size_t size) noexcept {
  note(__builtin_return_address(0));
  return __libc_memalign(alignment, size);
}

__attribute__((noinline)) void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  note(__builtin_return_address(0));
  return __libc_memalign(alignment, size);
}

__attribute__((noinline)) int posix_memalign(void** block,
                                             std::size_t alignment,
                                             std::size_t size) noexcept {
  note(__builtin_return_address(0));
  if (alignment == 0 || alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0)
    return EINVAL;
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *block = p;
  return 0;
}

}  // extern "C"
