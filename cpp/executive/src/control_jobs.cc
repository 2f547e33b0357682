// The control thread of the executive: one job at a time, each by its kind's handler
// (command_kinds.h), its outcome handed to the I/O thread as a JobResult (see executive_node.h).
#include <chrono>
#include <exception>
#include <string>
#include <thread>

#include "rcc/executive/executive_node.h"
#include "node_common.h"

namespace rcc::executive {
namespace {

using Cmd = rcc::command_t;

/// KIND_CAPTURE_REFERENCES: the wheels stop and the world settles this long (10 action ticks)
/// before the averaged wrench becomes the formation reference; ours (the paper zeroes the forces
/// "in formation with minimal forces" and sets the references to the initial values, §4.1).
constexpr double kReferenceSettleS = 1.0;

void fail(MotionOutcome& outcome, MotionFailure failure, const std::string& reason) {
  outcome.status = MotionStatus::kFailed;
  outcome.failure = failure;
  set_reason(outcome, reason);
}

}  // namespace

void ExecutiveNode::control_main() {
  while (true) {
    Job job;
    {
      std::unique_lock<std::mutex> lock(job_mutex_);
      job_ready_.wait(lock, [this] { return quit_ || pending_job_.has_value(); });
      if (!pending_job_.has_value()) return;  // quit with nothing pending
      job = *pending_job_;
      pending_job_.reset();
    }
    const double wall_start = steady_now_s();
    const int64_t steps_before = loop_->steps();
    const double sim_start = plant_->time_s();
    JobResult result = execute(job);
    result.wall_duration_s = steady_now_s() - wall_start;
    result.steps = loop_->steps() - steps_before;
    const double sim_elapsed = plant_->time_s() - sim_start;
    if (result.wall_duration_s > 0.0 && sim_elapsed > 0.0) {
      last_real_time_factor_ = sim_elapsed / result.wall_duration_s;
    }
    publish_job_counters();
    while (!results_.try_push(result)) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    io_wakeup_.notify();  // the result (and the observations before it) go out at once
    if (interrupts_.shutdown.load()) {
      std::lock_guard<std::mutex> lock(job_mutex_);
      if (quit_) return;
    }
  }
}


void ExecutiveNode::publish_job_counters() {
  sim_utime_ = loop_->utime();
  lockstep_.set_world(loop_->utime());
  physics_steps_ = loop_->steps();
  action_ticks_ = loop_->stack(core::RoverId::kSrr).ticks();
  link_sent_ = loop_->link().sent();
  link_lost_ = loop_->link().lost();
  if (pacer_) {
    std::lock_guard<std::mutex> lock(pacing_mutex_);
    pacing_ = pacer_->stats();
  }
}

JobResult ExecutiveNode::execute(const Job& job) {
  const rcc::command_t& c = job.command;
  JobResult result;
  result.session_id = c.session_id;
  result.seq = c.seq;
  result.kind = c.kind;
  MotionOutcome& o = result.outcome;
  o.start_time_s = plant_->time_s();
  try {
    const KindSpec* spec = find_kind(c.kind);
    if (spec != nullptr && spec->handler == Handler::kJobMotion) {
      o = loop_->run(job.request, interrupts_, pacer_.get(), lockstep_);
      return result;  // the loop's outcome, its end time included
    }
    const JobHandler handler = spec != nullptr ? job_handler(spec->handler) : nullptr;
    if (handler != nullptr) {
      (this->*handler)(job, o);
    } else {
      fail(o, MotionFailure::kPlantFault, "no executor for this kind");
    }
  } catch (const std::exception& error) {
    fail(o, MotionFailure::kPlantFault, std::string("plant fault: ") + error.what());
  }
  o.end_time_s = plant_->time_s();
  return result;
}

ExecutiveNode::JobHandler ExecutiveNode::job_handler(Handler handler) {
  switch (handler) {
    case Handler::kJobGripOrRelease: return &ExecutiveNode::grip_or_release;
    case Handler::kJobObserve: return &ExecutiveNode::observe;
    case Handler::kJobInjectFault: return &ExecutiveNode::inject_fault;
    case Handler::kJobSetRoles: return &ExecutiveNode::set_roles;
    case Handler::kJobResetWorld: return &ExecutiveNode::reset_world;
    case Handler::kJobCaptureReferences: return &ExecutiveNode::capture_references;
    default: return nullptr;  // the I/O thread's answers; motions run in the loop
  }
}

void ExecutiveNode::grip_or_release(const Job& job, MotionOutcome& o) {
  const rcc::command_t& c = job.command;
  std::string missed;
  for (int r = 0; r < core::kRoverCount; ++r) {
    const auto id = static_cast<core::RoverId>(r);
    if (!job.request.rovers.has(id)) continue;
    const int bit = 1 << r;
    if (c.kind == Cmd::KIND_RELEASE) {
      plant_->release(id);
      holding_mask_ &= ~bit;
    } else if (!plant_->grip(id)) {
      missed += (missed.empty() ? "" : ", ") + std::string(core::rover_name(id));
    } else {
      holding_mask_ |= bit;
    }
  }
  if (!missed.empty()) {
    fail(o, MotionFailure::kNoBeam, "grip: no beam end within reach of " + missed);
  } else {
    set_reason(o, c.kind == Cmd::KIND_GRIP ? "gripped" : "released");
  }
}

void ExecutiveNode::observe(const Job& job, MotionOutcome& o) {
  const rcc::command_t& c = job.command;
  const int downscale = c.observe_images == Cmd::IMAGES_FULL         ? 1
                        : c.observe_images == Cmd::IMAGES_DOWNSCALED ? 4
                                                                     : 0;
  const auto target = c.observe_target == Cmd::TARGET_STORAGE ? vision::ObserveTarget::kStorage
                                                              : vision::ObserveTarget::kStructure;
  std::string not_visible;
  for (int r = 0; r < core::kRoverCount; ++r) {
    const auto id = static_cast<core::RoverId>(r);
    if (!job.request.rovers.has(id)) continue;
    RoverObservation seen = observation_->observe(*plant_, id, c.observe_repeats, downscale, target,
                                                  &loop_->faults());
    if (!seen.observation.valid) {
      not_visible += (not_visible.empty() ? "" : "; ") + std::string(core::rover_name(id)) + ": " +
                     seen.observation.reason;
    }
    std::lock_guard<std::mutex> lock(observations_mutex_);
    observations_out_.push_back(PendingObservation{c.session_id, c.seq, std::move(seen)});
  }
  if (!not_visible.empty()) {
    fail(o, MotionFailure::kNotVisible, "not visible: " + not_visible);
  } else {
    set_reason(o, "observed");
  }
}

void ExecutiveNode::inject_fault(const Job& job, MotionOutcome& o) {
  const rcc::command_t& c = job.command;
  core::FaultSpec spec;
  const std::string why = core::check_fault(c.fault, c.rover, c.fault_start_s, c.fault_duration_s,
                                            c.fault_magnitude, plant_->time_s(), &spec);
  if (!why.empty() || !loop_->faults().add(spec)) {
    fail(o, MotionFailure::kPlantFault,
         why.empty() ? "fault schedule full (" + std::to_string(core::FaultSchedule::kCapacity) + " faults)"
                     : why);
  } else {
    set_reason(o, "fault scheduled: " + core::describe(spec));
  }
}

void ExecutiveNode::set_roles(const Job& job, MotionOutcome& o) {
  const rcc::command_t& c = job.command;
  loop_->set_leader(c.leader == "srr2k" ? core::RoverId::kSrr2k : core::RoverId::kSrr);
  set_reason(o, "leader = " + c.leader);
}

void ExecutiveNode::reset_world(const Job& job, MotionOutcome& o) {
  const rcc::command_t& c = job.command;
  rebuild_world(c);
  o.start_time_s = 0.0;  // the rebuilt world's clock: its duration is the new world's settling
  set_reason(o, "world rebuilt with seed " + std::to_string(c.world_seed) +
                    (c.set_start ? ", team at (" + std::to_string(c.start_x_m) + ", " +
                                       std::to_string(c.start_y_m) + ") m heading " +
                                       std::to_string(c.start_yaw_rad) + " rad" +
                                       (c.start_grasped ? " holding a beam" : " without a beam")
                                 : std::string()) +
                    ", follower repositioned by (" + std::to_string(c.formation_error_x_m) + ", " +
                    std::to_string(c.formation_error_y_m) + ") m; formation references kept");
}

void ExecutiveNode::capture_references(const Job&, MotionOutcome& o) {
  loop_->settle_and_capture(kReferenceSettleS);
  const core::FormationReference srr = loop_->stack(core::RoverId::kSrr).reference();
  const core::FormationReference srr2k = loop_->stack(core::RoverId::kSrr2k).reference();
  set_reason(o, "formation references captured after " + std::to_string(kReferenceSettleS) +
                    " s at rest: srr T_Z0 " + std::to_string(srr.torque_z0_nm) + " N·m, F_Y0 " +
                    std::to_string(srr.force_y0_n) + " N; srr2k T_Z0 " +
                    std::to_string(srr2k.torque_z0_nm) + " N·m, F_Y0 " +
                    std::to_string(srr2k.force_y0_n) + " N");
}

void ExecutiveNode::rebuild_world(const rcc::command_t& c) {
  PlantRequest request;
  request.seed = c.world_seed;
  if (c.set_start) {
    request.start = TeamStart{c.start_x_m, c.start_y_m, c.start_yaw_rad, c.start_grasped != 0};
  }
  const double error_x_m = c.formation_error_x_m;
  const double error_y_m = c.formation_error_y_m;
  std::unique_ptr<core::Plant> rebuilt = plant_setup_.make_plant(request);
  const bool grasped = request.start ? request.start->grasped : plant_setup_.start_grasped;
  holding_mask_ = grasped ? kBothRovers : 0;
  loop_->rebind_plant(*rebuilt, static_cast<uint64_t>(c.world_seed));
  observation_->reseed(static_cast<uint64_t>(c.world_seed));
  plant_ = std::move(rebuilt);
  lockstep_.restart(loop_->utime(), steady_now_ns());  // the rebuilt world's clock starts again
  loop_->reposition(partner_of(loop_->leader()), error_x_m, error_y_m);
}

}  // namespace rcc::executive
