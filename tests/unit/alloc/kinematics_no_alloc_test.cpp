// Proves that fk, fk_link, jacobian and ik with a ChainWorkspace allocate nothing: the global
// operator new is replaced by a counting one for this binary only, and so is malloc (Eigen's
// dynamic vectors and matrices allocate with malloc, not operator new).

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <string>

#include "core/robot/kinematics.hpp"

#include "tests/lib/counting_operator_new.hpp"

namespace {
std::atomic<long> g_mallocs{0};
}  // namespace

// glibc's own allocator behind a counting malloc: every malloc of this process, Eigen's
// included, passes here (free, calloc and realloc stay glibc's, which match __libc_malloc).
// Not under a sanitizer, whose runtime owns malloc: there only operator new is counted.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kCountsMalloc = false;
#else
constexpr bool kCountsMalloc = true;
extern "C" void* __libc_malloc(std::size_t n);
extern "C" void* malloc(std::size_t n) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
#endif

namespace hrcscan {
namespace {

long allocations() { return testing_support::g_operator_new_calls.load() + g_mallocs.load(); }

TEST(RealTime, TheMallocCounterSeesEigen) {
  if (!kCountsMalloc) GTEST_SKIP() << "under a sanitizer: malloc is its runtime's";
  const long before = g_mallocs.load();
  Eigen::VectorXd v(64);
  v.setZero();
  volatile double* kept = v.data();  // the vector is not optimised away
  EXPECT_NE(kept, nullptr);
  EXPECT_GE(g_mallocs.load() - before, 1);
}

TEST(RealTime, KinematicsWithAWorkspaceAllocatesNothing) {
  const SerialChain chain = SerialChain::from_urdf_file(std::string(HRCSCAN_DATA_DIR) + "/robots/elite_ec66.urdf");
  ChainWorkspace ws(chain);  // allocation is allowed here
  const std::string sensor = "ft_sensor";
  Eigen::VectorXd q = chain.home_q(), seed = chain.home_q(), out(chain.dof());
  double sink = 0.0;
  const long before = allocations();
  for (int k = 0; k < 200; ++k) {
    q[0] = chain.home_q()[0] + 1e-3 * k;
    const Pose target = chain.fk(ws, q);
    sink += chain.fk_link(ws, q, sensor).p.x();
    sink += chain.jacobian(ws, q)(0, 0);
    sink += chain.ik(ws, target, seed, out) ? out[0] : 0.0;
    seed = out;  // same size: no resize
  }
  EXPECT_EQ(allocations() - before, 0);
  EXPECT_NE(sink, 0.0);
  // The single-threaded helper likewise.
  ChainKinematics kin(chain);
  const long before_kin = allocations();
  for (int k = 0; k < 50; ++k) sink += kin.ik(kin.fk(q), seed, out) ? kin.jacobian(out)(1, 1) : 0.0;
  EXPECT_EQ(allocations() - before_kin, 0);
}

}  // namespace
}  // namespace hrcscan
