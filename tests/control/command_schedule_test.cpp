#include "conisim/control/command_schedule.hpp"

#include <gtest/gtest.h>

namespace conisim {
namespace {

TEST(CommandSchedule, HoldKeepsEachRowUntilTheNext) {
  CommandSchedule s{Interpolation::hold, {{0.0, 1.0}, {1.0, 2.0}, {2.0, 3.0}}};
  double u;
  s.eval(-1.0, &u, 1);
  EXPECT_EQ(u, 1.0);
  s.eval(0.999, &u, 1);
  EXPECT_EQ(u, 1.0);
  s.eval(1.0, &u, 1);
  EXPECT_EQ(u, 2.0);
  s.eval(5.0, &u, 1);
  EXPECT_EQ(u, 3.0);
}

TEST(CommandSchedule, LinearInterpolatesBetweenRows) {
  CommandSchedule s{Interpolation::linear, {{0.0, 0.0, 10.0}, {2.0, 1.0, 0.0}}};
  double u[2];
  s.eval(0.5, u, 2);
  EXPECT_DOUBLE_EQ(u[0], 0.25);
  EXPECT_DOUBLE_EQ(u[1], 7.5);
  s.eval(3.0, u, 2);
  EXPECT_EQ(u[0], 1.0);
}

TEST(CommandSchedule, ValidateRejectsMalformedTables) {
  EXPECT_THROW((CommandSchedule{Interpolation::hold, {}}.validate(1)), ValidationError);
  EXPECT_THROW((CommandSchedule{Interpolation::hold, {{0.0, 1.0, 2.0}}}.validate(1)), ValidationError);
  EXPECT_THROW((CommandSchedule{Interpolation::hold, {{1.0, 1.0}, {1.0, 2.0}}}.validate(1)), ValidationError);
  EXPECT_THROW((CommandSchedule{Interpolation::hold, {{-1.0, 1.0}}}.validate(1)), ValidationError);
  try {
    CommandSchedule{Interpolation::hold, {{0.0, 1.0}, {2.0, 1.0, 3.0}}}.validate(1);
    FAIL();
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.key, "commands[1]");
  }
  EXPECT_NO_THROW((CommandSchedule{Interpolation::hold, {{0.0, 1.0}, {2.0, 3.0}}}.validate(1)));
}

}  // namespace
}  // namespace conisim
