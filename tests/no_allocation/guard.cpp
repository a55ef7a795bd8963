// The counting global operator new of the no-allocation executable, and a test that the nets
// can fail. This executable is its own: the replaced operator new and eigen_assert apply to it alone.
#include "checks.hpp"

#include <cstdlib>
#include <new>
#include <vector>

namespace spart::test {
std::atomic<int> eigen_assert_failures{0};
std::atomic<bool> counting_allocations{false};
std::atomic<int> allocations{0};
}  // namespace spart::test

using spart::test::allocations;
using spart::test::counting_allocations;

namespace {

void* counted_alloc(std::size_t n) {
  if (counting_allocations) ++allocations;
  void* p = std::malloc(n ? n : 1);
  if (!p) std::abort();
  return p;
}
void* counted_aligned_alloc(std::size_t n, std::align_val_t a) {
  if (counting_allocations) ++allocations;
  const std::size_t al = static_cast<std::size_t>(a);
  void* p = std::aligned_alloc(al, (n + al - 1) / al * al);
  if (!p) std::abort();
  return p;
}
}  // namespace

void* operator new(std::size_t n) { return counted_alloc(n); }
void* operator new[](std::size_t n) { return counted_alloc(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted_alloc(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted_alloc(n); }
void* operator new(std::size_t n, std::align_val_t a) { return counted_aligned_alloc(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_aligned_alloc(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace spart::test {
namespace {

TEST(NoAllocation, GuardSeesHeapUse) {  // the net itself can fail
  NoAllocation guard;
  auto* v = new std::vector<double>(100);
  Eigen::MatrixXd m(20, 20);
  m.setZero();
  guard.stop();
  delete v;
  EXPECT_GE(guard.heap_uses(), 3);  // two news and one Eigen malloc
}

}  // namespace
}  // namespace spart::test
