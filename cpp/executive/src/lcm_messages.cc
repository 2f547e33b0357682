// Records to LCM messages (see lcm_messages.h).
#include "rcc/executive/lcm_messages.h"

#include <cmath>
#include <string>

namespace rcc::executive {
namespace {

using Result = rcc::motion_result_t;

int16_t result_reason(MotionFailure failure) {
  switch (failure) {
    case MotionFailure::kNone: return Result::REASON_NONE;
    case MotionFailure::kSafetyStop: return Result::REASON_SAFETY_STOP;
    case MotionFailure::kWatchdog: return Result::REASON_WATCHDOG;
    case MotionFailure::kStopCommand: return Result::REASON_STOP_COMMAND;
    case MotionFailure::kNotVisible: return Result::REASON_NOT_VISIBLE;
    case MotionFailure::kPlantFault: return Result::REASON_PLANT_FAULT;
    case MotionFailure::kShutdown: return Result::REASON_SHUTDOWN;
    case MotionFailure::kTimeout: return Result::REASON_TIMEOUT;
    case MotionFailure::kNoBeam: return Result::REASON_NO_BEAM;
  }
  return Result::REASON_PLANT_FAULT;
}

int8_t safety_cause(core::SafetyAxis axis) {
  switch (axis) {
    case core::SafetyAxis::kTorqueZ: return rcc::safety_event_t::CAUSE_TORQUE_Z;
    case core::SafetyAxis::kForceY: return rcc::safety_event_t::CAUSE_FORCE_Y;
    case core::SafetyAxis::kStuck: return rcc::safety_event_t::CAUSE_STUCK;
    case core::SafetyAxis::kStale: return rcc::safety_event_t::CAUSE_STALE;
    case core::SafetyAxis::kLinkSilent: return rcc::safety_event_t::CAUSE_LINK_SILENT;
    case core::SafetyAxis::kPartnerStopped: return rcc::safety_event_t::CAUSE_PARTNER_STOPPED;
    default: return rcc::safety_event_t::CAUSE_NON_FINITE;
  }
}

template <std::size_t N>
std::vector<double> vec(const std::array<double, N>& values) {
  return std::vector<double>(values.begin(), values.end());
}

}  // namespace

const char* rover_label(int rover) { return rover == 0 ? "srr" : "srr2k"; }

rcc::wrench_t to_message(const WrenchBatchRecord& batch) {
  rcc::wrench_t message{};
  const auto n = static_cast<std::size_t>(batch.n);
  message.utime = n > 0 ? batch.utime[n - 1] : 0;
  message.rover = rover_label(batch.rover);
  message.frame = std::string(rover_label(batch.rover)) + "/wrist_ft";
  message.first_sample_index = batch.first_sample_index;
  message.n_samples = batch.n;
  message.sample_utime.assign(batch.utime.begin(), batch.utime.begin() + batch.n);
  message.force_n.resize(n);
  message.torque_nm.resize(n);
  message.saturated.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    message.force_n[i] = vec(batch.wrench[i].force_n);
    message.torque_nm[i] = vec(batch.wrench[i].torque_nm);
    message.saturated[i] = batch.saturated[i];
  }
  return message;
}

rcc::rover_status_t to_message(const RoverStatusRecord& status) {
  rcc::rover_status_t message{};
  message.utime = status.utime;
  message.rover = rover_label(status.rover);
  message.role = static_cast<int8_t>(status.role);
  message.mode = static_cast<int8_t>(status.mode);
  message.tick = status.tick;
  message.base_velocity_mps = status.base_velocity_mps;
  message.commanded_velocity_mps = status.commanded_velocity_mps;
  message.actual_velocity_mps = status.actual_velocity_mps;
  message.pi_error = status.pi_error;
  message.pi_integral = status.pi_integral;
  message.pi_output_mps = status.pi_output_mps;
  for (std::size_t i = 0; i < 3; ++i) {
    message.avg_force_n[i] = status.mean.force_n[i];
    message.avg_torque_nm[i] = status.mean.torque_nm[i];
  }
  message.reference_force_y_n = status.reference_force_y_n;
  message.reference_torque_z_nm = status.reference_torque_z_nm;
  message.odometry_m = status.odometry_m;
  message.safety_state = status.tripped ? rcc::rover_status_t::SAFETY_TRIPPED
                                        : rcc::rover_status_t::SAFETY_OK;
  message.safety_reason = status.tripped ? core::describe(status.stop) : "";
  return message;
}

rcc::safety_event_t to_message(const SafetyRecord& safety, int64_t session_id, int64_t seq) {
  rcc::safety_event_t event{};
  event.utime = safety.utime;
  event.rover = rover_label(safety.rover);
  event.cause = safety_cause(safety.stop.axis);
  event.value = safety.stop.value;
  event.threshold = safety.stop.threshold;
  event.sustained_samples = safety.stop.samples;
  event.session_id = session_id;
  event.seq = seq;
  event.description = core::describe(safety.stop);
  return event;
}

rcc::sim_truth_t to_message(const TruthRecord& truth) {
  rcc::sim_truth_t message{};
  message.utime = truth.utime;
  message.step = truth.step;
  message.n_bodies = truth.n_bodies;
  const auto n = static_cast<std::size_t>(truth.n_bodies);
  message.body_names.resize(n);
  message.position_m.resize(n);
  message.quaternion_wxyz.resize(n);
  message.linear_velocity_mps.resize(n);
  message.angular_velocity_radps.resize(n);
  message.seated.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    message.body_names[i] = truth.names[i].data();
    message.position_m[i] = vec(truth.position_m[i]);
    message.quaternion_wxyz[i] = vec(truth.quaternion_wxyz[i]);
    message.linear_velocity_mps[i] = vec(truth.linear_velocity_mps[i]);
    message.angular_velocity_radps[i] = vec(truth.angular_velocity_radps[i]);
    message.seated[i] = truth.seated[i];
  }
  message.contact_episodes = truth.contact_episodes;
  message.n_contacts = truth.n_contacts;
  const auto m = static_cast<std::size_t>(truth.n_contacts);
  message.contact_pairs.resize(m);
  message.contact_start_s.resize(m);
  message.contact_peak_force_n.resize(m);
  for (std::size_t i = 0; i < m; ++i) {
    message.contact_pairs[i] = truth.contact_pairs[i].data();
    message.contact_start_s[i] = truth.contact_start_s[i];
    message.contact_peak_force_n[i] = truth.contact_peak_force_n[i];
  }
  return message;
}

rcc::motion_result_t to_message(const JobResult& job) {
  const MotionOutcome& o = job.outcome;
  rcc::motion_result_t result{};
  result.utime = to_utime(o.end_time_s);
  result.session_id = job.session_id;
  result.seq = job.seq;
  result.kind = job.kind;
  result.status = static_cast<int8_t>(o.status);
  result.reason_code = result_reason(o.failure);
  result.reason = o.reason;
  result.first_tripped_rover = o.first_tripped_rover >= 0 ? rover_label(o.first_tripped_rover) : "";
  result.first_trip_utime = o.first_tripped_rover >= 0 ? to_utime(o.first_trip_time_s) : 0;
  result.srr_achieved_m = o.achieved_m[0];
  result.srr2k_achieved_m = o.achieved_m[1];
  result.achieved_angle_rad = o.achieved_angle_rad;
  result.duration_s = o.end_time_s - o.start_time_s;
  for (int r = 0; r < core::kRoverCount; ++r) {
    const auto i = static_cast<std::size_t>(r);
    result.trip_tick[r] = o.trip_tick[i];
    result.gyro_yaw_change_rad[r] = o.gyro_yaw_change_rad[i];
    result.trip_utime[r] = 0;
    result.stats_ticks[r] = static_cast<int32_t>(o.stats[i].samples);
    result.torque_z_mean_nm[r] = o.stats[i].torque_z_mean_nm;
    result.torque_z_std_nm[r] = o.stats[i].torque_z_std_nm;
    result.force_y_mean_n[r] = o.stats[i].force_y_mean_n;
    result.force_y_std_n[r] = o.stats[i].force_y_std_n;
    result.torque_z_raw_std_nm[r] = o.stats[i].torque_z_raw_std_nm;
    result.force_y_raw_std_n[r] = o.stats[i].force_y_raw_std_n;
    result.drive_error_mean_nm[r] = o.stats[i].drive_error_mean_nm;
    result.drive_error_std_nm[r] = o.stats[i].drive_error_std_nm;
    result.peak_torque_z_nm[r] = o.stats[i].peak_torque_z_nm;
    result.peak_force_y_n[r] = o.stats[i].peak_force_y_n;
  }
  if (o.first_tripped_rover >= 0) result.trip_utime[o.first_tripped_rover] = to_utime(o.first_trip_time_s);
  result.stats_start_utime = to_utime(o.stats[0].window_start_s);
  result.stats_end_utime = to_utime(o.stats[0].window_end_s);
  return result;
}

rcc::fiducial_observation_t to_message(const RoverObservation& seen, int64_t session_id, int64_t seq) {
  const vision::Observation& o = seen.observation;
  rcc::fiducial_observation_t message{};
  message.utime = to_utime(seen.time_s);
  message.rover = rover_label(static_cast<int>(seen.rover));
  message.session_id = session_id;
  message.seq = seq;
  message.valid = o.valid;
  message.reason_code = static_cast<int16_t>(o.reason_code);
  message.reason = o.reason;
  message.attempts = o.attempts;
  message.range_x_m = o.range_x_m;
  message.lateral_y_m = o.lateral_y_m;
  message.range_left_m = o.range_left_m;
  message.range_right_m = o.range_right_m;
  message.delta_x_t_m = o.delta_x_t_m;
  message.delta_y_t_m = o.delta_y_t_m;
  message.heading_rad = o.heading_rad;
  for (int i = 0; i < 3; ++i) message.line_direction[i] = o.line_direction[i];  // NaN when not valid
  message.residual_m = o.residual_m;
  message.end = o.left_end ? rcc::fiducial_observation_t::END_LEFT : rcc::fiducial_observation_t::END_RIGHT;
  message.both_ends = o.both_ends;
  message.target = static_cast<int8_t>(seen.target);
  message.n_points = static_cast<int32_t>(o.points_m.size());
  message.points_m.resize(o.points_m.size());
  for (std::size_t i = 0; i < o.points_m.size(); ++i) {
    message.points_m[i] = {o.points_m[i].x(), o.points_m[i].y(), o.points_m[i].z()};
  }
  return message;
}

rcc::image_t to_image(const RoverObservation& seen, bool left, int64_t session_id, int64_t seq) {
  const EncodedImage& encoded = left ? seen.left : seen.right;
  rcc::image_t image{};
  image.utime = to_utime(seen.time_s);
  image.rover = rover_label(static_cast<int>(seen.rover));
  image.camera = left ? "left" : "right";
  image.session_id = session_id;
  image.seq = seq;
  image.attempt = seen.observation.attempts;
  image.width = encoded.width;
  image.height = encoded.height;
  image.downscale = encoded.downscale;
  image.format = rcc::image_t::FORMAT_PNG;
  image.size = static_cast<int32_t>(encoded.png.size());
  image.data.assign(encoded.png.begin(), encoded.png.end());
  return image;
}

}  // namespace rcc::executive
