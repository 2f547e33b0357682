// The renderer: repeatable from its seed, discs drawn where the camera model projects them,
// nothing drawn that the camera cannot see (behind, too far, too oblique, occluded), and
// brightness falling with distance.
#include "rcc/vision/renderer.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "rcc/vision/camera_model.h"
#include "rcc/vision/detector.h"
#include "vision_test_scene.h"

namespace rcc::vision {
namespace {

class RendererTest : public ::testing::Test {
 protected:
  void SetUp() override {
    camera = core::srr_camera_defaults();
    quiet.noise_sigma = 0.0;
    quiet.shot_noise_gain = 0.0;
    quiet.clutter_image_spots = 0;
    quiet.clutter_world_spots = 0;
    quiet.face_level = 0.0;
    scene.beams = testing::structure(1);
    chassis = testing::place_rover(scene.beams[0], 1.5, 0.0, 0.0);
  }

  /// Pixels that differ from the background.
  int lit_pixels(const cv::Mat& image) const {
    return cv::countNonZero(image != static_cast<int>(quiet.background_level));
  }

  core::StereoCameraConfig camera;
  core::RenderConfig quiet;
  Scene scene;
  Eigen::Isometry3d chassis;
};

TEST_F(RendererTest, SameSeedGivesTheSameImagesAndFramesDiffer) {
  core::RenderConfig noisy;  // defaults: noise and clutter on
  StereoRenderer a(camera, noisy, 42);
  StereoRenderer b(camera, noisy, 42);
  const StereoImages first_a = a.render(chassis, scene);
  const StereoImages first_b = b.render(chassis, scene);
  EXPECT_EQ(cv::norm(first_a.left, first_b.left, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(first_a.right, first_b.right, cv::NORM_INF), 0.0);
  const StereoImages second_a = a.render(chassis, scene);
  EXPECT_GT(cv::norm(first_a.left, second_a.left, cv::NORM_L1), 0.0);
}

TEST_F(RendererTest, DiscCentroidsLieWhereTheCameraModelProjectsTheDiscCentres) {
  StereoRenderer dut(camera, quiet, 1);
  const StereoImages pair = dut.render(chassis, scene);
  core::DetectConfig detect;
  ImageStats stats;
  std::string bad;
  const std::vector<Candidate> found = find_candidates(pair.left, detect, &stats, &bad);
  ASSERT_TRUE(bad.empty()) << bad;
  const Eigen::Isometry3d cam_from_world =
      (chassis * camera.chassis_from_camera(core::StereoSide::kLeft)).inverse();
  int matched = 0;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector2d uv;
    ASSERT_TRUE(project(camera, cam_from_world * fiducial_world(scene.beams[0], true, i), &uv));
    for (const Candidate& c : found) {
      if (std::hypot(c.u_px - uv.x(), c.v_px - uv.y()) < 2.0) {
        ++matched;
        // The image of a tilted disc's centre is not the centroid of its image (perspective
        // bias, ~0.03 px for these 6 px discs seen 40° from their normal).
        EXPECT_NEAR(c.u_px, uv.x(), 0.05);
        EXPECT_NEAR(c.v_px, uv.y(), 0.05);
      }
    }
  }
  EXPECT_EQ(matched, 3);
}

TEST_F(RendererTest, SquarelyViewedDiscIsDrawnExactlyAtItsProjection) {
  // A disc facing the camera squarely images as a circle about its projected centre (up to the
  // distortion's curvature): anti-aliased rendering must put the centroid there to ~0.005 px.
  StereoRenderer dut(camera, quiet, 1);
  const Eigen::Isometry3d world_from_cam = chassis * camera.chassis_from_camera(core::StereoSide::kLeft);
  for (const Eigen::Vector3d& p_cam : {Eigen::Vector3d(0.0, 0.0, 1.0), Eigen::Vector3d(0.0123, -0.0071, 1.2),
                                       Eigen::Vector3d(0.2, 0.15, 1.1)}) {
    Scene square;
    BeamInstance beam;
    Eigen::Matrix3d r;  // beam axes in the camera frame: x along the optical axis (face toward it)
    r.col(0) = Eigen::Vector3d::UnitZ();
    r.col(1) = -Eigen::Vector3d::UnitX();
    r.col(2) = -Eigen::Vector3d::UnitY();
    beam.world_from_beam.linear() = world_from_cam.linear() * r;
    beam.world_from_beam.translation() =
        world_from_cam * p_cam - beam.world_from_beam.linear() * beam.geometry.fiducial_position(true, 0);
    square.beams.push_back(beam);
    const StereoImages pair = dut.render(chassis, square);
    ImageStats stats;
    std::string bad;
    const std::vector<Candidate> found = find_candidates(pair.left, core::DetectConfig{}, &stats, &bad);
    Eigen::Vector2d uv;
    ASSERT_TRUE(project(camera, p_cam, &uv));
    const Candidate* nearest = nullptr;
    for (const Candidate& c : found) {
      if (nearest == nullptr || std::hypot(c.u_px - uv.x(), c.v_px - uv.y()) <
                                    std::hypot(nearest->u_px - uv.x(), nearest->v_px - uv.y())) {
        nearest = &c;
      }
    }
    ASSERT_NE(nearest, nullptr) << bad;
    const double tol = p_cam.x() > 0.1 ? 0.01 : 0.005;  // off axis: distortion bends the circle
    EXPECT_NEAR(nearest->u_px, uv.x(), tol) << p_cam.transpose();
    EXPECT_NEAR(nearest->v_px, uv.y(), tol) << p_cam.transpose();
  }
}

TEST_F(RendererTest, FiducialsTheCameraCannotSeeAreNotDrawn) {
  StereoRenderer dut(camera, quiet, 1);
  const Eigen::Isometry3d turned_away =
      chassis * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ());  // structure behind the rover
  EXPECT_EQ(lit_pixels(dut.render(turned_away, scene).left), 0) << "behind the camera";

  core::RenderConfig near_only = quiet;
  near_only.max_range_m = 1.0;
  StereoRenderer short_sighted(camera, near_only, 1);
  EXPECT_EQ(lit_pixels(short_sighted.render(chassis, scene).left), 0) << "too far";

  const Eigen::Isometry3d edge_on = testing::place_rover(scene.beams[0], 1.5, 0.0, 1.45);
  EXPECT_EQ(lit_pixels(dut.render(edge_on, scene).left), 0) << "too oblique (83°)";

  Scene blocked = scene;
  BeamInstance wall = scene.beams[0];  // a beam standing between rover and structure
  wall.world_from_beam.translation() += Eigen::Vector3d(-0.5, 0.0, 0.2);
  wall.geometry.height_m = 0.5;
  blocked.beams.push_back(wall);
  const StereoImages with_wall = dut.render(chassis, blocked);
  Scene wall_only;
  wall_only.beams = {wall};
  EXPECT_EQ(cv::norm(with_wall.left, dut.render(chassis, wall_only).left, cv::NORM_INF), 0.0)
      << "occluded discs must not show through the nearer beam";

  EXPECT_GT(lit_pixels(dut.render(chassis, scene).left), 100) << "in view: drawn";
}

TEST_F(RendererTest, BrightnessFallsWithDistance) {
  StereoRenderer dut(camera, quiet, 1);
  double max_near = 0, max_far = 0;
  cv::minMaxLoc(dut.render(testing::place_rover(scene.beams[0], 1.5, 0, 0), scene).left, nullptr, &max_near);
  cv::minMaxLoc(dut.render(testing::place_rover(scene.beams[0], 3.0, 0, 0), scene).left, nullptr, &max_far);
  EXPECT_LT(max_far - quiet.background_level, 0.5 * (max_near - quiet.background_level));
  EXPECT_GT(max_far - quiet.background_level, 20.0);  // still well above the 12-level threshold
}

TEST_F(RendererTest, SceneFromThePlantsBeamsKeepsTheirPoses) {
  core::BeamState state;
  state.pose.position_m = Eigen::Vector3d(1.0, 2.0, 0.09);
  state.pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  const Scene from_plant = scene_from_beams({state, state}, core::BeamGeometry{});
  ASSERT_EQ(from_plant.beams.size(), 2u);
  const Eigen::Vector3d p(0.1, 0.2, 0.3);
  EXPECT_LT((from_plant.beams[0].world_from_beam * p -
             (state.pose.position_m + state.pose.orientation * p)).norm(), 1e-12);
}

TEST_F(RendererTest, InvalidConfigIsRefused) {
  core::RenderConfig bad = quiet;
  bad.supersample = 0;
  EXPECT_THROW(StereoRenderer(camera, bad, 1), core::ConfigError);
}

}  // namespace
}  // namespace rcc::vision
