// Counting allocation functions for the allocation tests: include in exactly one file of a
// test program (it replaces the global allocation functions).
//
// A replaced global operator new (every overload) counts what the library and the standard
// library allocate through new; on glibc, replaced malloc/calloc/realloc/posix_memalign/
// aligned_alloc also count what Eigen allocates: its aligned_malloc calls std::malloc, inlined
// into the compiled library, where operator new does not see it. EIGEN_RUNTIME_NO_MALLOC
// (defined before any include, NDEBUG undefined) adds Eigen's own check of the code compiled
// in the test file. Under AddressSanitizer, which owns malloc, the C functions are not replaced:
// its allocation hook counts every allocation instead (operator new's included).
#pragma once

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "define EIGEN_RUNTIME_NO_MALLOC (and undefine NDEBUG) before including any header"
#endif

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <new>
#include <string>

#include <Eigen/Core>

#include "check.hpp"

namespace {

long news = 0;     // operator new calls
long mallocs = 0;  // C allocation calls (glibc only)

void* counted_new(std::size_t size) {
  ++news;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

void* counted_new_aligned(std::size_t size, std::align_val_t align) {
  ++news;
  void* p = nullptr;
  const std::size_t a = std::max(static_cast<std::size_t>(align), sizeof(void*));
  if (posix_memalign(&p, a, size == 0 ? 1 : size) == 0) return p;
  throw std::bad_alloc();
}

}  // namespace

void* operator new(std::size_t size) { return counted_new(size); }
void* operator new[](std::size_t size) { return counted_new(size); }
void* operator new(std::size_t size, std::align_val_t align) { return counted_new_aligned(size, align); }
void* operator new[](std::size_t size, std::align_val_t align) { return counted_new_aligned(size, align); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return counted_new(size);
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept { return operator new(size, tag); }
void* operator new(std::size_t size, std::align_val_t align, const std::nothrow_t&) noexcept {
  try {
    return counted_new_aligned(size, align);
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, std::align_val_t align, const std::nothrow_t& tag) noexcept {
  return operator new(size, align, tag);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

#if defined(__SANITIZE_ADDRESS__)
#define ROBODYN_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ROBODYN_TEST_ASAN 1
#endif
#endif

#if defined(ROBODYN_TEST_ASAN)
// from <sanitizer/allocator_interface.h> (not installed with every compiler)
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));

namespace {
void count_malloc(const volatile void*, std::size_t) { ++mallocs; }
void ignore_free(const volatile void*) {}
[[maybe_unused]] const int malloc_hook_installed = __sanitizer_install_malloc_and_free_hooks(count_malloc, ignore_free);
}  // namespace
#elif defined(__GLIBC__)
// glibc lets a program replace malloc; these forward to glibc's own allocator
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);

void* malloc(std::size_t size) noexcept {
  ++mallocs;
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  ++mallocs;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  ++mallocs;
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t align, std::size_t size) noexcept {
  ++mallocs;
  return __libc_memalign(align, size);
}
int posix_memalign(void** p, std::size_t align, std::size_t size) noexcept {
  ++mallocs;
  *p = __libc_memalign(align, size);
  return *p ? 0 : ENOMEM;
}
}
#endif

namespace {

struct Allocations {
  long news, mallocs;
};

// Runs `call` with every allocation counter watching and Eigen's allocations forbidden.
template <typename Call>
Allocations allocations_in(Call&& call) {
  const Allocations before{news, mallocs};
  Eigen::internal::set_is_malloc_allowed(false);
  call();
  Eigen::internal::set_is_malloc_allowed(true);
  return {news - before.news, mallocs - before.mallocs};
}

}  // namespace

#define CHECK_NO_ALLOCATION(call)                                                                \
  do {                                                                                           \
    const Allocations n_ = allocations_in([&] { call; });                                        \
    if (n_.news != 0 || n_.mallocs != 0)                                                         \
      robodyn_test::fail(__FILE__, __LINE__,                                                     \
                         #call ": " + std::to_string(n_.news) + " operator new, " +              \
                             std::to_string(n_.mallocs) + " malloc");                            \
  } while (0)
