// Bindings of rcc/vision and the camera model of rcc/core (declarations only, plus the glue that
// turns numpy arrays into cv::Mat views and 4x4 matrices into Eigen isometries).
//
// Config structs are bound through their visit() declarations: one Python property per TOML
// key, so the names, and the set of fields, cannot drift from the config files.
#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "rcc/apps/sim_run_config.h"
#include "rcc/core/beam_geometry.h"
#include "rcc/core/stereo_camera.h"
#include "rcc/vision/annotate.h"
#include "rcc/vision/camera_model.h"
#include "rcc/vision/observer.h"

namespace py = pybind11;

namespace rcc::bindings {
namespace {

using GreyArray = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>;

/// A cv::Mat view of a 2-D uint8 array (valid while the array is).
cv::Mat as_mat(const GreyArray& a) {
  if (a.ndim() != 2) throw std::invalid_argument("expected a 2-D uint8 image (rows, cols)");
  return cv::Mat(static_cast<int>(a.shape(0)), static_cast<int>(a.shape(1)), CV_8UC1,
                 const_cast<std::uint8_t*>(a.data()));
}

py::array_t<std::uint8_t> to_array(const cv::Mat& m) {
  const cv::Mat c = m.isContinuous() ? m : m.clone();
  std::vector<py::ssize_t> shape{c.rows, c.cols};
  if (c.channels() > 1) shape.push_back(c.channels());
  py::array_t<std::uint8_t> out(shape);
  std::memcpy(out.mutable_data(), c.data, c.total() * c.elemSize());
  return out;
}

Eigen::Isometry3d as_isometry(const Eigen::Matrix4d& m) {
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  if ((r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
      std::abs(r.determinant() - 1.0) > 1e-6 ||
      (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-12) {
    throw std::invalid_argument("expected a 4x4 rigid transform (orthonormal rotation, last row 0 0 0 1)");
  }
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.matrix() = m;
  return t;
}

/// Python properties from visit(): each declared field of T becomes a read-write property.
template <class T>
class FieldBinder {
 public:
  FieldBinder(py::class_<T>& cls, T& probe) : cls_(cls), base_(reinterpret_cast<char*>(&probe)) {}

  template <class F>
  void field(std::string_view key, F& value) {
    const std::ptrdiff_t offset = reinterpret_cast<char*>(&value) - base_;
    cls_.def_property(
        std::string(key).c_str(),
        [offset](const T& self) { return *reinterpret_cast<const F*>(reinterpret_cast<const char*>(&self) + offset); },
        [offset](T& self, const F& v) { *reinterpret_cast<F*>(reinterpret_cast<char*>(&self) + offset) = v; });
  }
  void real(std::string_view key, double& value, core::RealRange, std::string_view = "") { field(key, value); }
  void integer(std::string_view key, int& value, core::IntRange) { field(key, value); }
  void flag(std::string_view key, bool& value) { field(key, value); }
  void text(std::string_view key, std::string& value, std::initializer_list<std::string_view>) { field(key, value); }
  template <class Section>
  void section(std::string_view key, Section& sub) {
    const std::ptrdiff_t offset = reinterpret_cast<char*>(&sub) - base_;
    cls_.def_property(
        std::string(key).c_str(),
        py::cpp_function([offset](T& self) -> Section& { return *reinterpret_cast<Section*>(reinterpret_cast<char*>(&self) + offset); },
                         py::return_value_policy::reference_internal),
        [offset](T& self, const Section& v) { *reinterpret_cast<Section*>(reinterpret_cast<char*>(&self) + offset) = v; });
  }

 private:
  py::class_<T>& cls_;
  char* base_;
};

template <class T>
py::class_<T> bind_config(py::module_& m, const char* name, const char* doc) {
  py::class_<T> cls(m, name, doc);
  cls.def(py::init<>(), "The defaults");
  T probe;
  FieldBinder<T> binder(cls, probe);
  probe.visit(binder);
  cls.def("__copy__", [](const T& self) { return T(self); });
  return cls;
}

template <class T>
bool registered() {
  return py::detail::get_type_info(typeid(T)) != nullptr;
}

}  // namespace

void init_vision(py::module_& m) {
  using namespace rcc::vision;

  // Core types the vision needs; the world's bindings may have registered them first.
  if (!registered<core::BeamGeometry>()) {
    bind_config<core::BeamGeometry>(m, "BeamGeometry", "The beam model shared by world and vision")
        .def("grasp_spacing_m", &core::BeamGeometry::grasp_spacing_m)
        .def("fiducial_position", &core::BeamGeometry::fiducial_position, py::arg("left"), py::arg("i"),
             "Centre of fiducial i (0..2) of the left or right end, beam frame (m)");
  }
  if (!registered<core::StereoSide>()) {
    py::enum_<core::StereoSide>(m, "StereoSide")
        .value("LEFT", core::StereoSide::kLeft)
        .value("RIGHT", core::StereoSide::kRight);
  }
  if (!registered<core::StereoCameraConfig>()) {
    bind_config<core::StereoCameraConfig>(m, "StereoCameraConfig",
                                          "One rover's stereo pair (rcc/core/stereo_camera.h)")
        .def("validate", &core::StereoCameraConfig::validate, py::arg("prefix") = "cameras")
        .def("chassis_from_rig", [](const core::StereoCameraConfig& c) { return Eigen::Matrix4d(c.chassis_from_rig().matrix()); })
        .def("chassis_from_camera", [](const core::StereoCameraConfig& c, core::StereoSide side) {
               return Eigen::Matrix4d(c.chassis_from_camera(side).matrix()); }, py::arg("side"))
        .def("calibration", [](const core::StereoCameraConfig& c) { return Eigen::Matrix4d(c.calibration().matrix()); });
  }
  if (!registered<core::CamerasConfig>()) {
    bind_config<core::CamerasConfig>(m, "CamerasConfig", "[cameras.srr], [cameras.srr2k]")
        .def("of", &core::CamerasConfig::of, py::arg("rover"), py::return_value_policy::copy);
  }
  bind_config<core::RenderConfig>(m, "RenderConfig", "[vision.render]");
  bind_config<core::DetectConfig>(m, "DetectConfig", "[vision.detect]");
  bind_config<core::ModelConfig>(m, "ModelConfig", "[vision.model]");
  bind_config<core::VisionConfig>(m, "VisionConfig", "[vision]")
      .def("validate", &core::VisionConfig::validate, py::arg("prefix") = "vision");

  // RccConfig gains its [cameras] and [vision] sections here (config_py.cc binds the rest).
  {
    py::object cls = m.attr("RccConfig");
    auto rcc = py::reinterpret_borrow<py::class_<apps::SimRunConfig>>(cls);
    if (!py::hasattr(cls, "cameras")) rcc.def_readwrite("cameras", &config::RccConfig::cameras);
    if (!py::hasattr(cls, "vision")) rcc.def_readwrite("vision", &config::RccConfig::vision);
  }

  py::enum_<ReasonCode>(m, "ReasonCode", "fiducial_observation_t.REASON_*")
      .value("NONE", ReasonCode::kNone)
      .value("NO_CANDIDATES", ReasonCode::kNoCandidates)
      .value("MODEL_MISMATCH", ReasonCode::kModelMismatch)
      .value("RESIDUAL_TOO_LARGE", ReasonCode::kResidualTooLarge)
      .value("OUT_OF_VIEW", ReasonCode::kOutOfView)
      .value("BAD_IMAGE", ReasonCode::kBadImage)
      .value("NOT_AVAILABLE", ReasonCode::kNotAvailable);
  py::enum_<EndSelection>(m, "EndSelection")
      .value("NEAREST", EndSelection::kNearest)
      .value("LEFT", EndSelection::kLeft)
      .value("RIGHT", EndSelection::kRight);
  py::enum_<ObserveTarget>(m, "ObserveTarget", "Which beam an observation is about")
      .value("STRUCTURE", ObserveTarget::kStructure)
      .value("STORAGE", ObserveTarget::kStorage);

  py::class_<BeamInstance>(m, "BeamInstance", "A beam in view: pose (beam frame to world) and geometry")
      .def(py::init([](const Eigen::Matrix4d& world_from_beam, const core::BeamGeometry& geometry,
                       std::uint32_t hidden_fiducials) {
             return BeamInstance{as_isometry(world_from_beam), geometry, hidden_fiducials};
           }),
           py::arg("world_from_beam"), py::arg("geometry") = core::BeamGeometry{},
           py::arg("hidden_fiducials") = 0)
      .def_property("world_from_beam", [](const BeamInstance& b) { return Eigen::Matrix4d(b.world_from_beam.matrix()); },
                    [](BeamInstance& b, const Eigen::Matrix4d& t) { b.world_from_beam = as_isometry(t); })
      .def_readwrite("geometry", &BeamInstance::geometry)
      .def_readwrite("hidden_fiducials", &BeamInstance::hidden_fiducials,
                     "bit 3*end + i hides fiducial i of end (0 left, 1 right)");
  py::class_<ClutterSpot>(m, "ClutterSpot", "A bright spot that is not a fiducial")
      .def(py::init([](const Eigen::Vector3d& p, double radius_m, double relative_level) {
             return ClutterSpot{p, radius_m, relative_level};
           }),
           py::arg("world_position_m"), py::arg("radius_m") = 0.01, py::arg("relative_level") = 1.0)
      .def_readwrite("world_position_m", &ClutterSpot::world_position_m)
      .def_readwrite("radius_m", &ClutterSpot::radius_m)
      .def_readwrite("relative_level", &ClutterSpot::relative_level);
  py::class_<Scene>(m, "VisionScene", "Beams and clutter to render")
      .def(py::init([](std::vector<BeamInstance> beams, std::vector<ClutterSpot> clutter) {
             return Scene{std::move(beams), std::move(clutter)};
           }),
           py::arg("beams") = std::vector<BeamInstance>{}, py::arg("clutter") = std::vector<ClutterSpot>{})
      .def_readwrite("beams", &Scene::beams)
      .def_readwrite("clutter", &Scene::clutter);

  py::class_<StereoRenderer>(m, "StereoRenderer", "Synthetic stereo pairs of the fiducials (renderer.h)")
      .def(py::init<core::StereoCameraConfig, core::RenderConfig, std::uint64_t>(), py::arg("camera"),
           py::arg("config"), py::arg("seed"))
      .def("render", [](StereoRenderer& r, const Eigen::Matrix4d& world_from_chassis, const Scene& scene) {
             const StereoImages p = r.render(as_isometry(world_from_chassis), scene);
             return py::make_tuple(to_array(p.left), to_array(p.right));
           }, py::arg("world_from_chassis"), py::arg("scene"), "(left, right) uint8 images")
      .def("render_aruco", [](StereoRenderer& r, const Eigen::Matrix4d& world_from_chassis, const Scene& scene,
                              double side_m) {
             const StereoImages p = r.render_aruco(as_isometry(world_from_chassis), scene, side_m);
             return py::make_tuple(to_array(p.left), to_array(p.right));
           }, py::arg("world_from_chassis"), py::arg("scene"), py::arg("aruco_side_m") = 0.03,
           "(left, right) with ArUco markers in place of the discs (benchmark reference)")
      .def_property_readonly("frames_rendered", &StereoRenderer::frames_rendered);

  py::class_<ImageStats>(m, "ImageStats")
      .def_readonly("background", &ImageStats::background)
      .def_readonly("noise_sigma", &ImageStats::noise_sigma)
      .def_readonly("saturated_fraction", &ImageStats::saturated_fraction)
      .def_readonly("max_level", &ImageStats::max_level)
      .def_readonly("threshold", &ImageStats::threshold);
  py::class_<Candidate>(m, "Candidate")
      .def_readonly("u_px", &Candidate::u_px)
      .def_readonly("v_px", &Candidate::v_px)
      .def_readonly("x_n", &Candidate::x_n)
      .def_readonly("y_n", &Candidate::y_n)
      .def_readonly("area_px", &Candidate::area_px)
      .def_readonly("major_px", &Candidate::major_px)
      .def_readonly("minor_px", &Candidate::minor_px)
      .def_readonly("peak", &Candidate::peak)
      .def_readonly("background", &Candidate::background)
      .def_readonly("plateau_spread", &Candidate::plateau_spread)
      .def_readonly("saturated", &Candidate::saturated)
      .def_readonly("touches_border", &Candidate::touches_border)
      .def_readonly("shape_ok", &Candidate::shape_ok);
  py::class_<StereoMatch>(m, "StereoMatch")
      .def_readonly("left", &StereoMatch::left)
      .def_readonly("right", &StereoMatch::right)
      .def_readonly("depth_m", &StereoMatch::depth_m)
      .def_readonly("point_m", &StereoMatch::point_m);
  py::class_<Detection>(m, "Detection", "Candidates, matches and image statistics of one pair")
      .def_readonly("left", &Detection::left)
      .def_readonly("right", &Detection::right)
      .def_readonly("left_stats", &Detection::left_stats)
      .def_readonly("right_stats", &Detection::right_stats)
      .def_readonly("matches", &Detection::matches)
      .def_readonly("problem", &Detection::problem)
      .def_readonly("problem_text", &Detection::problem_text);

  py::class_<Observation>(m, "Observation", "fiducial_observation_t's content (observation.h)")
      .def_readonly("valid", &Observation::valid)
      .def_readonly("reason_code", &Observation::reason_code)
      .def_readonly("reason", &Observation::reason)
      .def_readonly("attempts", &Observation::attempts)
      .def_readonly("range_x_m", &Observation::range_x_m)
      .def_readonly("lateral_y_m", &Observation::lateral_y_m)
      .def_readonly("range_left_m", &Observation::range_left_m)
      .def_readonly("range_right_m", &Observation::range_right_m)
      .def_readonly("delta_x_t_m", &Observation::delta_x_t_m)
      .def_readonly("delta_y_t_m", &Observation::delta_y_t_m)
      .def_readonly("heading_rad", &Observation::heading_rad)
      .def_readonly("residual_m", &Observation::residual_m)
      .def_readonly("points_m", &Observation::points_m)
      .def_readonly("left_end", &Observation::left_end)
      .def_readonly("both_ends", &Observation::both_ends)
      .def_readonly("grasp_point_m", &Observation::grasp_point_m)
      .def_readonly("line_origin_m", &Observation::line_origin_m)
      .def_readonly("line_direction", &Observation::line_direction)
      .def_readonly("match_indices", &Observation::match_indices)
      .def_readonly("n_left_candidates", &Observation::n_left_candidates)
      .def_readonly("n_right_candidates", &Observation::n_right_candidates)
      .def_readonly("n_matches", &Observation::n_matches)
      .def_readonly("n_groups", &Observation::n_groups)
      .def_readonly("consistency", &Observation::consistency);

  py::class_<StereoObserver>(m, "StereoObserver", "Detect, match, triangulate and fit (observer.h)")
      .def(py::init<core::StereoCameraConfig, core::VisionConfig, core::BeamGeometry>(), py::arg("camera"),
           py::arg("config"), py::arg("geometry") = core::BeamGeometry{})
      .def("detect", [](const StereoObserver& o, const GreyArray& left, const GreyArray& right) {
             return o.detect(as_mat(left), as_mat(right));
           }, py::arg("left"), py::arg("right"))
      .def("estimate", &StereoObserver::estimate, py::arg("detection"),
           py::arg("end") = EndSelection::kNearest, py::arg("target") = ObserveTarget::kStructure)
      .def("observe", [](const StereoObserver& o, const GreyArray& left, const GreyArray& right,
                         EndSelection end, ObserveTarget target) {
             return o.observe(as_mat(left), as_mat(right), end, target);
           }, py::arg("left"), py::arg("right"), py::arg("end") = EndSelection::kNearest,
           py::arg("target") = ObserveTarget::kStructure)
      .def_property_readonly("camera", &StereoObserver::camera)
      .def_property_readonly("config", &StereoObserver::config);

  m.def("observe_repeated", [](const StereoObserver& o, const std::function<py::tuple()>& capture,
                               EndSelection end, int max_attempts) {
          std::vector<GreyArray> keep;
          return observe_repeated(o, [&] {
            const py::tuple pair = capture();
            keep.push_back(pair[0].cast<GreyArray>());
            keep.push_back(pair[1].cast<GreyArray>());
            return StereoImages{as_mat(keep[keep.size() - 2]), as_mat(keep.back())};
          }, end, max_attempts);
        }, py::arg("observer"), py::arg("capture"), py::arg("end"), py::arg("max_attempts"),
        "Observe capture()'s (left, right) pairs until valid or max_attempts");
  m.def("truth_observation", [](const Eigen::Matrix4d& world_from_chassis, const Eigen::Matrix4d& world_from_beam,
                                const core::BeamGeometry& geometry, bool left_end) {
          return truth_observation(as_isometry(world_from_chassis), as_isometry(world_from_beam), geometry, left_end);
        }, py::arg("world_from_chassis"), py::arg("world_from_beam"), py::arg("geometry"), py::arg("left_end"),
        "The observation a perfect sensor would make (scoring only)");
  m.def("annotate_pair", [](const GreyArray& left, const GreyArray& right, const Detection& d,
                            const Observation& o, const core::StereoCameraConfig& camera,
                            const core::BeamGeometry& geometry) {
          const AnnotatedPair a = annotate(as_mat(left), as_mat(right), d, o, camera, geometry);
          return py::make_tuple(to_array(a.left), to_array(a.right));
        }, py::arg("left"), py::arg("right"), py::arg("detection"), py::arg("observation"),
        py::arg("camera"), py::arg("geometry"), "(left, right) BGR images with detections drawn");
  m.def("downscale_image", [](const GreyArray& image, int factor) { return to_array(downscale(as_mat(image), factor)); },
        py::arg("image"), py::arg("factor"));
  m.def("aruco_detect", [](const GreyArray& image) { return aruco_detect(as_mat(image)); }, py::arg("image"),
        "Markers found by OpenCV's ArUco detector (DICT_4X4_50)");
  m.def("vision_set_num_threads", [](int n) { cv::setNumThreads(n); }, py::arg("n"),
        "Threads OpenCV (as linked into _core) may use; 1 for single-core benchmarks");
  m.def("project_point", [](const core::StereoCameraConfig& c, const Eigen::Vector3d& p) -> py::object {
          Eigen::Vector2d uv;
          if (!project(c, p, &uv)) return py::none();
          return py::cast(uv);
        }, py::arg("camera"), py::arg("point_cam"), "Pixel of a camera-frame point, or None behind");
  m.def("pixel_to_normalised", &pixel_to_normalised, py::arg("camera"), py::arg("uv"));
}

}  // namespace rcc::bindings
