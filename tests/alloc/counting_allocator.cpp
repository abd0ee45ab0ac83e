// Replaces every replaceable global operator new and delete of the program with a malloc-backed
// pair that counts calls per thread, so that a test can assert that code allocates nothing. All
// variants are replaced, the nothrow and aligned ones included: a variant left out would come
// from the runtime (or ASan) and be freed by this file's delete, which ASan reports as a
// mismatch, and an allocation through it would go uncounted.

#include "counting_allocator.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace {

thread_local bool t_counting = false;
thread_local std::uint64_t t_allocations = 0;

void count() {
  if (t_counting) ++t_allocations;
}

void* allocate(std::size_t size) noexcept {
  count();
  return std::malloc(size == 0 ? 1 : size);
}

void* allocate_aligned(std::size_t size, std::align_val_t align) noexcept {
  count();
  const auto a = std::max(static_cast<std::size_t>(align), sizeof(void*));
  // aligned_alloc wants a size that is a multiple of the alignment.
  return std::aligned_alloc(a, (std::max<std::size_t>(size, 1) + a - 1) / a * a);
}

void* or_throw(void* p) {
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

}  // namespace

namespace snake::testing {

CountAllocations::CountAllocations() : before_(t_allocations) {
  t_counting = true;
}
CountAllocations::~CountAllocations() {
  t_counting = false;
}
std::uint64_t CountAllocations::count() const {
  return t_allocations - before_;
}
PauseCounting::PauseCounting() : was_counting_(t_counting) {
  t_counting = false;
}
PauseCounting::~PauseCounting() {
  t_counting = was_counting_;
}
std::uint64_t counted_allocations() {
  return t_allocations;
}

}  // namespace snake::testing

void* operator new(std::size_t size) {
  return or_throw(allocate(size));
}
void* operator new[](std::size_t size) {
  return or_throw(allocate(size));
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  return allocate(size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  return allocate(size);
}
void* operator new(std::size_t size, std::align_val_t a) {
  return or_throw(allocate_aligned(size, a));
}
void* operator new[](std::size_t size, std::align_val_t a) {
  return or_throw(allocate_aligned(size, a));
}
void* operator new(std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocate_aligned(size, a);
}
void* operator new[](std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocate_aligned(size, a);
}

void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  std::free(p);
}
