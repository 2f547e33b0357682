// The camera model: projection agrees with OpenCV's, undistortion inverts distortion, the frames
// put the left camera on the left, and invalid cameras are refused with the key in the message.
#include "rcc/vision/camera_model.h"

#include <random>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "vision_test_scene.h"

namespace rcc::vision {
namespace {

using testing::ContainsRegex;

class CameraModelTest : public ::testing::Test {
 protected:
  void SetUp() override { dut = core::srr_camera_defaults(); }
  core::StereoCameraConfig dut;
};

TEST_F(CameraModelTest, ProjectionMatchesOpenCvProjectPoints) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> xy(-0.6, 0.6), z(0.3, 4.0);
  const cv::Mat k = (cv::Mat_<double>(3, 3) << dut.fx_px, 0, dut.cx_px, 0, dut.fy_px, dut.cy_px, 0, 0, 1);
  const cv::Mat d = (cv::Mat_<double>(1, 4) << dut.k1, dut.k2, 0, 0);
  for (int i = 0; i < 200; ++i) {
    const double zz = z(rng);
    const Eigen::Vector3d p(xy(rng) * zz, xy(rng) * zz * 0.75, zz);
    Eigen::Vector2d uv;
    ASSERT_TRUE(project(dut, p, &uv));
    std::vector<cv::Point3d> object{{p.x(), p.y(), p.z()}};
    std::vector<cv::Point2d> image;
    cv::projectPoints(object, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), k, d, image);
    EXPECT_NEAR(uv.x(), image[0].x, 1e-9);
    EXPECT_NEAR(uv.y(), image[0].y, 1e-9);
  }
}

TEST_F(CameraModelTest, UndistortInvertsDistortOverTheImage) {
  for (double x = -0.7; x <= 0.7; x += 0.05) {
    for (double y = -0.5; y <= 0.5; y += 0.05) {
      const Eigen::Vector2d q(x, y);
      EXPECT_LT((undistort(dut, distort(dut, q)) - q).norm(), 1e-12) << x << ", " << y;
    }
  }
}

TEST_F(CameraModelTest, PointBehindTheCameraDoesNotProject) {
  Eigen::Vector2d uv(-1, -1);
  EXPECT_FALSE(project(dut, Eigen::Vector3d(0.1, 0.0, -1.0), &uv));
  EXPECT_EQ(uv.x(), -1.0);
}

TEST_F(CameraModelTest, LeftCameraIsLeftAndLooksAlongTheRigAxis) {
  const Eigen::Isometry3d left = dut.chassis_from_camera(core::StereoSide::kLeft);
  const Eigen::Isometry3d right = dut.chassis_from_camera(core::StereoSide::kRight);
  EXPECT_NEAR(left.translation().y() - right.translation().y(), dut.baseline_m, 1e-12);
  // Optical axis (camera z) in the chassis frame: forward and, with the pitch, down.
  const Eigen::Vector3d axis = left.linear() * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(axis.x(), std::cos(dut.mount_pitch_rad), 1e-12);
  EXPECT_NEAR(axis.z(), -std::sin(dut.mount_pitch_rad), 1e-12);
  // Camera x (image right) points to the rover's right.
  EXPECT_NEAR((left.linear() * Eigen::Vector3d::UnitX()).y(), -1.0, 1e-12);
}

TEST_F(CameraModelTest, FoldingDistortionIsRefusedNamingTheKey) {
  dut.k1 = -0.5;
  try {
    dut.validate("cameras.srr");
    FAIL() << "expected ConfigError";
  } catch (const core::ConfigError& e) {
    EXPECT_TRUE(ContainsRegex(e.what(), R"(cameras\.srr\.k1/k2 = \(-0\.5, 0\.01\).*not monotonic)"));
  }
}

TEST_F(CameraModelTest, OutOfRangeBaselineIsRefusedNamingKeyAndRange) {
  dut.baseline_m = 0.0;
  try {
    dut.validate("cameras.srr");
    FAIL() << "expected ConfigError";
  } catch (const core::ConfigError& e) {
    EXPECT_TRUE(ContainsRegex(e.what(), R"(cameras\.srr\.baseline_m = 0.*\[0\.01, 2\])"));
  }
}

TEST_F(CameraModelTest, PrincipalPointOutsideTheImageIsRefused) {
  dut.cx_px = 2000.0;
  EXPECT_THROW(dut.validate(), core::ConfigError);
}

}  // namespace
}  // namespace rcc::vision
