#include "support/new_via_malloc.hpp"

#include <cstdlib>
#include <new>

namespace hexmpc::test {
bool count_operator_new = false;
int operator_new_calls = 0;
}  // namespace hexmpc::test

void* operator new(std::size_t n) {
  if (hexmpc::test::count_operator_new) ++hexmpc::test::operator_new_calls;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return ::operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  if (hexmpc::test::count_operator_new) ++hexmpc::test::operator_new_calls;
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return ::operator new(n, t); }
// GCC 12 at -O1 and above (the sanitizer build of scripts/ci-sanitize.sh) inlines these and warns
// that free() releases what operator new returned; here operator new is malloc, so they match.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
#pragma GCC diagnostic pop
