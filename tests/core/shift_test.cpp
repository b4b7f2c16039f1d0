#include "core/shift.hpp"

#include <gtest/gtest.h>

namespace hst {
namespace {

TEST(Shifted, MovesEachHalfForwardAndRepeatsItsLastInput) {
  Eigen::VectorXd u(6);
  u << 0.4, 0.5, 0.6, -0.1, 0.2, 0.3;
  Eigen::VectorXd expected(6);
  expected << 0.5, 0.6, 0.6, 0.2, 0.3, 0.3;
  EXPECT_EQ(shifted(u), expected);
}

TEST(Shifted, DropLastFillsTheTailWithThePenultimateInput) {
  Eigen::VectorXd u(8);
  u << 0.4, 0.5, 0.6, 0.9, -0.1, 0.2, 0.3, 0.0;
  Eigen::VectorXd expected(8);
  expected << 0.5, 0.6, 0.6, 0.6, 0.2, 0.3, 0.3, 0.3;
  EXPECT_EQ(shifted(u, Shift::kDropLast), expected);
  const Eigen::Vector4d two(0.4, 0.5, -0.1, 0.2);
  EXPECT_EQ(shifted(two, Shift::kDropLast), Eigen::Vector4d(0.4, 0.4, -0.1, -0.1));
}

TEST(Shifted, HorizonOneIsUnchanged) {
  const Eigen::Vector2d u(0.7, -0.2);
  EXPECT_EQ(shifted(u), Eigen::VectorXd(u));
}

}  // namespace
}  // namespace hst
