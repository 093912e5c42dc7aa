// Move blocking (problem/move_blocking.hpp): the applied inputs repeat the last free one, the
// derivative in the free inputs is the applied one's with the held columns summed, and the
// receding shift keeps the held input held.
#include <string>

#include <gtest/gtest.h>

#include <vpc/problem/move_blocking.hpp>

#include "support/matrix_compare.hpp"
#include "support/num_diff.hpp"
#include "support/random.hpp"

namespace {

TEST(MoveBlocking, AppliedInputsRepeatTheLastFreeOne) {
  const vpc::MoveBlocking mb(5, 2);
  EXPECT_TRUE(mb.blocked());
  EXPECT_EQ(mb.block_of(0), 0);
  EXPECT_EQ(mb.block_of(1), 1);
  EXPECT_EQ(mb.block_of(4), 1);
  vpc::VecX free(6), applied(15);
  free << 1, 2, 3, 4, 5, 6;  // 3 joints, 2 free inputs
  mb.expand(free, 3, applied);
  EXPECT_EQ(applied.head(3), free.head(3));
  for (vpc::Index j = 1; j < 5; ++j) EXPECT_EQ(applied.segment(3 * j, 3), free.tail(3)) << j;
  // uses(b, j): how many of the inputs 0 .. j apply free input b.
  EXPECT_EQ(mb.uses(0, 0), 1);
  EXPECT_EQ(mb.uses(0, 4), 1);
  EXPECT_EQ(mb.uses(1, 0), 0);
  EXPECT_EQ(mb.uses(1, 4), 4);
  const vpc::MoveBlocking none(5, 5);
  EXPECT_FALSE(none.blocked());
  for (vpc::Index j = 0; j < 5; ++j) EXPECT_EQ(none.uses(2, j), j >= 2 ? 1 : 0);
}

// The derivative of any function of the applied inputs, taken in the free inputs, is the
// applied one with the columns of each free input summed: checked on a nonlinear map by
// central differences through expand().
TEST(MoveBlocking, CompressedColumnsAreTheDerivativeInTheFreeInputs) {
  vpc::test::Random rng;
  for (const int nc : {1, 2, 4}) {
    SCOPED_TRACE("Nc " + std::to_string(nc));
    const vpc::MoveBlocking mb(4, nc);
    const vpc::Index dof = 2;
    const auto f = [](const vpc::VecX& u) {  // 3 outputs of the 8 applied inputs
      vpc::VecX y(3);
      y << std::sin(u(0)) * u(7), u.squaredNorm(), std::exp(0.1 * (u(3) - u(4)));
      return y;
    };
    const vpc::VecX free = rng.vector(nc * dof, -1, 1);
    vpc::VecX applied(4 * dof);
    mb.expand(free, dof, applied);
    const vpc::MatX J_applied = vpc::test::numerical_jacobian(f, applied, 1e-6);
    vpc::MatX J_free(3, nc * dof);
    mb.compress_columns(J_applied, dof, J_free);
    const vpc::MatX J_num = vpc::test::numerical_jacobian(
        [&](const vpc::VecX& v) {
          vpc::VecX a(4 * dof);
          mb.expand(v, dof, a);
          return vpc::VecX(f(a));
        },
        free, 1e-6);
    EXPECT_MATRIX_NEAR(J_free, J_num, 1e-8);
  }
}

TEST(MoveBlocking, TheShiftMovesEachFreeInputOnAndKeepsTheHeldOne) {
  const vpc::MoveBlocking mb(5, 3);
  vpc::VecX free(3), shifted(3);
  free << 1, 2, 3;
  mb.shift(free, 1, shifted);
  EXPECT_EQ(shifted, (vpc::VecX(3) << 2, 3, 3).finished());
  const vpc::MoveBlocking one(5, 1);
  const vpc::VecX single = vpc::VecX::LinSpaced(7, -1.0, 1.0);
  vpc::VecX out = vpc::VecX::Zero(7);
  one.shift(single, 7, out);
  EXPECT_EQ(out, single);
}

TEST(MoveBlocking, AControlHorizonOutsideOneToTheHorizonIsRefused) {
  EXPECT_THROW(vpc::MoveBlocking(5, 0), vpc::InvalidArgument);
  EXPECT_THROW(vpc::MoveBlocking(5, 6), vpc::InvalidArgument);
  EXPECT_THROW(vpc::MoveBlocking(0, 0), vpc::InvalidArgument);
  EXPECT_NO_THROW(vpc::MoveBlocking(5, 5));
}

}  // namespace
