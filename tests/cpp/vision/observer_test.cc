// The observation pipeline: a good view gives the truth within tolerance; a missing fiducial,
// clutter beside a fiducial, an end partly out of view, all-dark and saturated images and a wrong
// baseline give "not visible" (with a reason) or a clear error — never a pose beyond tolerance.
#include "rcc/vision/observer.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "rcc/vision/camera_model.h"
#include "vision_test_scene.h"

namespace rcc::vision {
namespace {

using testing::ContainsRegex;

constexpr double kPositionTolM = 0.01;     // the paper's alignment tolerance (§3.2.1)
constexpr double kHeadingTolRad = 0.5 * M_PI / 180.0;  // at 1.5 m (p95 there is ~0.3°)

class ObserverTest : public ::testing::Test {
 protected:
  void SetUp() override {
    camera = core::srr_camera_defaults();
    scene.beams = testing::structure(3);
    chassis = testing::place_rover(scene.beams[0], 1.5, 0.02, 10.0 * M_PI / 180.0);
  }

  Observation observe(const Eigen::Isometry3d& at, const Scene& s, std::uint64_t seed,
                      const core::StereoCameraConfig& believed, EndSelection end = EndSelection::kLeft) {
    StereoRenderer renderer(camera, config.render, seed);
    const StereoImages pair = renderer.render(at, s);
    StereoObserver dut(believed, config);
    return dut.observe(pair.left, pair.right, end);
  }

  /// Not visible, or within tolerance of the top beam's left end.
  ::testing::AssertionResult not_visible_or_true(const Observation& o, const Eigen::Isometry3d& at) {
    if (!o.valid) return ::testing::AssertionSuccess();
    const Observation t = truth_observation(at, scene.beams[0].world_from_beam, scene.beams[0].geometry, true);
    if (std::abs(o.range_x_m - t.range_x_m) <= kPositionTolM &&
        std::abs(o.lateral_y_m - t.lateral_y_m) <= kPositionTolM &&
        std::abs(o.heading_rad - t.heading_rad) <= kHeadingTolRad) {
      return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure()
           << "wrong pose accepted: X " << o.range_x_m << " vs " << t.range_x_m << ", Y "
           << o.lateral_y_m << " vs " << t.lateral_y_m << ", heading " << o.heading_rad << " vs "
           << t.heading_rad;
  }

  core::StereoCameraConfig camera;
  core::VisionConfig config;
  Scene scene;
  Eigen::Isometry3d chassis;
};

TEST_F(ObserverTest, GoodViewGivesTheTruthWithinTolerance) {
  int valid = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const Observation o = observe(chassis, scene, seed, camera);
    if (!o.valid) continue;
    ++valid;
    EXPECT_TRUE(not_visible_or_true(o, chassis));
    EXPECT_TRUE(o.left_end);
    EXPECT_EQ(o.points_m.size(), 3u);
    EXPECT_NEAR(o.delta_y_t_m, 0.10, 1e-12);  // one end: outer to inner disc
    EXPECT_NEAR(o.delta_x_t_m, o.range_left_m - o.range_right_m, 1e-12);
    EXPECT_GT(o.heading_rad, 0.0);  // left group farther: positive heading
    EXPECT_GT(o.delta_x_t_m, 0.0);
    EXPECT_LT(o.residual_m, config.model.residual_max_m * 2.25);
  }
  EXPECT_GE(valid, 6) << "a clear view of the top beam is seen most of the time";
}

TEST_F(ObserverTest, MissingFiducialGivesNotVisible) {
  for (int i = 0; i < 3; ++i) {
    Scene s = scene;
    s.beams[0].hidden_fiducials = 1U << i;  // top beam, left end, disc i
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const Observation o = observe(chassis, s, seed, camera);
      EXPECT_FALSE(o.valid) << "disc " << i << " missing, seed " << seed << ": " << o.reason;
      EXPECT_FALSE(o.reason.empty());
    }
  }
}

TEST_F(ObserverTest, ClutterSpotBesideAFiducialNeverGivesAWrongPose) {
  const BeamInstance& top = scene.beams[0];
  int rejected = 0;
  int cases = 0;
  for (int i = 0; i < 3; ++i) {
    for (double distance_m : {0.012, 0.02, 0.03}) {
      for (int k = 0; k < 8; ++k) {
        const double a = 2.0 * M_PI * k / 8.0;
        Scene s = scene;
        ClutterSpot spot;
        // On the face plane (a reflective bolt), beside disc i.
        spot.world_position_m = fiducial_world(top, true, i) +
                                top.world_from_beam.linear() *
                                    Eigen::Vector3d(-0.001, distance_m * std::cos(a), distance_m * std::sin(a));
        spot.radius_m = 0.008;
        s.clutter.push_back(spot);
        const Observation o = observe(chassis, s, 100 + cases, camera);
        EXPECT_TRUE(not_visible_or_true(o, chassis)) << "disc " << i << " d " << distance_m << " a " << a;
        rejected += o.valid ? 0 : 1;
        ++cases;
      }
    }
  }
  EXPECT_GT(rejected, 0) << "some of these spots must be caught";
}

TEST_F(ObserverTest, EndPartlyOutOfViewGivesNotVisible) {
  Scene single;
  single.beams = testing::structure(1);
  const Eigen::Isometry3d cam_from_chassis = camera.chassis_from_camera(core::StereoSide::kLeft).inverse();
  int partly = 0;
  for (double lateral = 0.3; lateral <= 1.3; lateral += 0.02) {
    const Eigen::Isometry3d at = testing::place_rover(single.beams[0], 1.5, lateral, 0.0);
    int inside = 0;
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector2d uv;
      const Eigen::Vector3d p = cam_from_chassis * (at.inverse() * fiducial_world(single.beams[0], true, i));
      if (project(camera, p, &uv) && uv.x() > 3 && uv.x() < camera.width_px - 4) ++inside;
    }
    if (inside == 0 || inside == 3) continue;
    ++partly;
    const Observation o = observe(at, single, 7, camera);
    EXPECT_FALSE(o.valid) << "lateral " << lateral << ": " << inside << " of 3 discs in view";
    EXPECT_TRUE(o.reason_code == ReasonCode::kOutOfView || o.reason_code == ReasonCode::kModelMismatch)
        << o.reason;
  }
  EXPECT_GT(partly, 0) << "the sweep must cross the image border";
}

TEST_F(ObserverTest, AllDarkImagesAreBadImages) {
  StereoObserver dut(camera, config);
  const cv::Mat dark(camera.height_px, camera.width_px, CV_8U, cv::Scalar(0));
  const Observation o = dut.observe(dark, dark);
  EXPECT_FALSE(o.valid);
  EXPECT_EQ(o.reason_code, ReasonCode::kBadImage);
  EXPECT_TRUE(ContainsRegex(o.reason, "all dark"));
  EXPECT_TRUE(std::isnan(o.range_x_m));
}

TEST_F(ObserverTest, SaturatedImagesAreBadImages) {
  StereoObserver dut(camera, config);
  StereoRenderer renderer(camera, config.render, 3);
  const StereoImages good = renderer.render(chassis, scene);
  const cv::Mat white(camera.height_px, camera.width_px, CV_8U, cv::Scalar(255));
  cv::Mat half = good.left.clone();
  half.rowRange(0, camera.height_px / 2).setTo(255);  // the sun in the upper half
  for (const cv::Mat* left : std::vector<const cv::Mat*>{&white, &half}) {
    const Observation o = dut.observe(*left, good.right);
    EXPECT_FALSE(o.valid);
    EXPECT_EQ(o.reason_code, ReasonCode::kBadImage);
    EXPECT_TRUE(ContainsRegex(o.reason, "left image (saturated|washed out)")) << o.reason;
  }
}

TEST_F(ObserverTest, WrongBaselineIsRejectedOrHarmless) {
  for (double factor : {0.75, 0.9, 0.95, 0.98, 0.995, 1.005, 1.02, 1.05, 1.1, 1.3}) {
    core::StereoCameraConfig believed = camera;
    believed.baseline_m *= factor;
    for (std::uint64_t seed = 1; seed <= 2; ++seed) {
      const Observation o = observe(chassis, scene, seed, believed);
      EXPECT_TRUE(not_visible_or_true(o, chassis)) << "baseline x " << factor;
      if (std::abs(factor - 1.0) >= 0.02) {
        EXPECT_FALSE(o.valid) << "baseline x " << factor;
        if (!o.valid && o.reason_code == ReasonCode::kResidualTooLarge) {
          EXPECT_TRUE(ContainsRegex(o.reason, "span off the model"));
        }
      }
    }
  }
}

TEST_F(ObserverTest, ImagesOfTheWrongSizeThrow) {
  StereoObserver dut(camera, config);
  const cv::Mat small(100, 100, CV_8U, cv::Scalar(10));
  EXPECT_THROW(dut.observe(small, small), std::invalid_argument);
}

TEST_F(ObserverTest, CarriedBeamAloneIsNotTheStructure) {
  Scene carried;
  carried.beams = testing::structure(1);
  BeamInstance held = carried.beams[0];
  // 0.5 m ahead of the chassis centre, 0.40 m above the ground, left end at the rover.
  held.world_from_beam = chassis * Eigen::Translation3d(0.53, -0.85, 0.40 - testing::kChassisHeightM);
  carried.beams = {held};
  const Observation o = observe(chassis, carried, 1, camera, EndSelection::kNearest);
  EXPECT_FALSE(o.valid) << o.reason;
}

TEST_F(ObserverTest, RequestedEndNotInViewIsOutOfView) {
  const Observation o = observe(chassis, scene, 2, camera, EndSelection::kRight);
  EXPECT_FALSE(o.valid);
  EXPECT_EQ(o.reason_code, ReasonCode::kOutOfView);
}

TEST_F(ObserverTest, RepeatedObservationStopsAtTheFirstValidOrAfterMaxAttempts) {
  StereoObserver dut(camera, config);
  const cv::Mat dark(camera.height_px, camera.width_px, CV_8U, cv::Scalar(0));
  int calls = 0;
  const Observation none = observe_repeated(dut, [&] { ++calls; return StereoImages{dark, dark}; },
                                            EndSelection::kLeft, 3);
  EXPECT_FALSE(none.valid);
  EXPECT_EQ(none.attempts, 3);
  EXPECT_EQ(calls, 3);

  StereoRenderer renderer(camera, config.render, 11);
  calls = 0;
  const Observation first = observe_repeated(dut, [&] {
    ++calls;
    return calls == 1 ? StereoImages{dark, dark} : renderer.render(chassis, scene);
  }, EndSelection::kLeft, 5);
  EXPECT_TRUE(first.valid) << first.reason;
  EXPECT_EQ(first.attempts, calls);
  EXPECT_LE(first.attempts, 5);
}

TEST_F(ObserverTest, InvalidVisionConfigNamesTheKeys) {
  core::VisionConfig bad = config;
  bad.detect.min_range_m = 6.0;
  try {
    StereoObserver dut(camera, bad);
    FAIL() << "expected ConfigError";
  } catch (const core::ConfigError& e) {
    EXPECT_TRUE(ContainsRegex(e.what(), R"(vision\.detect\.min_range_m = 6 must be below)"));
  }
  core::BeamGeometry symmetric;
  symmetric.fiducial_inset_m = {0.03, 0.08, 0.13};
  EXPECT_THROW(StereoObserver(camera, config, symmetric), core::ConfigError);
}

}  // namespace
}  // namespace rcc::vision
