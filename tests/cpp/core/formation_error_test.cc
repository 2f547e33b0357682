// Eq. 5 and 6 against hand-computed values, T_FY = l·F_Y, and the reference capture that makes
// both errors zero in the captured formation.
#include "rcc/core/formation_error.h"

#include <gtest/gtest.h>

#include "test_numbers.h"

namespace rcc::core {
namespace {

using test_numbers::kTol;


Wrench off_axis_wrench(double f_y, double t_z) {
  Wrench w;
  w.force_n = {3.0, f_y, -20.0};   // F_X and F_Z must not matter
  w.torque_nm = {0.7, -0.4, t_z};  // nor T_X, T_Y
  return w;
}

class FormationErrorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dut.torque_z0_nm = 0.2;
    dut.force_y0_n = -1.5;
  }
  FormationReference dut;
  double lever_arm_m = 0.10;
};

TEST_F(FormationErrorTest, LateralForceTorqueIsLeverArmTimesForce) {
  EXPECT_NEAR(lateral_force_torque_nm(5.0, 0.10), 0.5, kTol);
  EXPECT_NEAR(lateral_force_torque_nm(-5.0, 0.10), -0.5, kTol);
  EXPECT_NEAR(lateral_force_torque_nm(5.0, -0.25), -1.25, kTol);  // grasp point behind the sensor
}

TEST_F(FormationErrorTest, DriveErrorIsTorqueMinusReferenceMinusLateralForceTorque) {
  // E_D = 1.5 − 0.2 − 0.1·5 = 0.8 N·m
  EXPECT_NEAR(drive_error_nm(off_axis_wrench(5.0, 1.5), dut, lever_arm_m), 0.8, kTol);
  // E_D = −1.0 − 0.2 − 0.1·(−3) = −0.9 N·m
  EXPECT_NEAR(drive_error_nm(off_axis_wrench(-3.0, -1.0), dut, lever_arm_m), -0.9, kTol);
}

TEST_F(FormationErrorTest, PureLateralForceAtTheGraspPointIsNoDriveError) {
  // A lateral force alone at the grasp point makes T_Z = l·F_Y: not a misalignment.
  dut.torque_z0_nm = 0.0;
  const double f_y = 12.0;
  EXPECT_NEAR(drive_error_nm(off_axis_wrench(f_y, lever_arm_m * f_y), dut, lever_arm_m), 0.0, kTol);
}

TEST_F(FormationErrorTest, CrabErrorIsForceMinusReference) {
  EXPECT_NEAR(crab_error_n(off_axis_wrench(5.0, 1.5), dut), 6.5, kTol);
  EXPECT_NEAR(crab_error_n(off_axis_wrench(-4.0, 1.5), dut), -2.5, kTol);
}

TEST_F(FormationErrorTest, CapturedReferenceZeroesBothErrorsInTheCapturedState) {
  const Wrench initial = off_axis_wrench(-6.0, 0.9);
  dut = reference_from(initial, lever_arm_m);
  EXPECT_NEAR(dut.torque_z0_nm, 0.9 - 0.1 * -6.0, kTol);  // misalignment part of T_Z
  EXPECT_NEAR(dut.force_y0_n, -6.0, kTol);
  EXPECT_NEAR(drive_error_nm(initial, dut, lever_arm_m), 0.0, kTol);
  EXPECT_NEAR(crab_error_n(initial, dut), 0.0, kTol);
}

}  // namespace
}  // namespace rcc::core
