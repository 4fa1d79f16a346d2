#include "flatflight/core/validation.h"

#include <gtest/gtest.h>

#include <cmath>

namespace flatflight {
namespace {

TEST(Validation, RulesAndMessages) {
  EXPECT_EQ(check_positive("mass_kg", 1.0), "");
  EXPECT_EQ(check_positive("mass_kg", 0.0), "mass_kg = 0 is not allowed: must be > 0");
  EXPECT_NE(check_positive("mass_kg", std::nan("")), "");
  EXPECT_NE(check_nonnegative("x", INFINITY), "");
  EXPECT_EQ(check_nonnegative("x", 0.0), "");
  EXPECT_EQ(check_range("r", 1.0, 0.0, 1.0, "in [0, 1]"), "");
  EXPECT_EQ(check_range("r", 1.5, 0.0, 1.0, "in [0, 1]"), "r = 1.5 is not allowed: in [0, 1]");
  EXPECT_EQ(check_positive("q", Vec3(1, 0, 1)), "q[1] = 0 is not allowed: must be > 0");
  EXPECT_EQ(first_error({"", "second", "third"}), "second");
  EXPECT_EQ(first_error({"", ""}), "");
}

}  // namespace
}  // namespace flatflight
