// The action tick of a running motion (see action_tick.h).
#include "rcc/executive/action_tick.h"

#include <cmath>

#include "rcc/core/formation_error.h"

namespace rcc::executive {

ActionTick::ActionTick(const config::RccConfig& config)
    : clock_offset_s_(config.link.clock_offset_s),
      clock_drift_ppm_(config.link.clock_drift_ppm),
      lever_arm_m_(config.control.lateral_force_lever_arm_m),
      publish_statuses_(config.motion.telemetry) {}

double ActionTick::follower_clock_s(double now_s) const noexcept {
  return now_s + clock_offset_s_ + clock_drift_ppm_ * 1e-6 * now_s;
}

void ActionTick::run(Team& team, TeamRadio& radio, core::FaultSchedule& faults, core::RoverId leader,
                     double now_s, int64_t tick, WrenchStatistics& statistics,
                     MotionState& motion) const noexcept {
  Heard heard{nullptr, follower_clock_s(now_s)};
  exchange(team, radio, faults, leader, now_s, motion.action, heard);
  for (auto& stack : team.stacks) rover_tick(team, radio, stack, now_s, tick, heard, statistics, motion);
  const RoverStack& lead = team.stack(leader);
  motion.action.leader_done = lead.finished() && !lead.tripped();
  if (lead.decelerating() && motion.leader_decel_s < 0.0) motion.leader_decel_s = lead.decel_start_s();
  judge_done(team, motion);
}

void ActionTick::exchange(Team& team, TeamRadio& radio, core::FaultSchedule& faults,
                          core::RoverId leader, double now_s, TeamAction& action,
                          Heard& heard) const noexcept {
  const RoverStack& lead = team.stack(leader);
  const RoverStack& follow = team.stack(partner_of(leader));
  action.sent_s = now_s;
  action.leader_stopped = lead.tripped();
  action.leader_drive_error_nm = core::drive_error_nm(lead.mean(), lead.reference(), lever_arm_m_);
  action.leader_speed = lead.commanded_speed();
  const FollowerNotice notice{action.motion_id, follow.tripped(), heard.follower_clock_s, follow.rolling()};
  if (faults.link_drops(now_s)) {  // injected link fault: the radio is down both ways
    radio.to_follower.lose();
    radio.to_leader.lose();
  } else {
    radio.to_follower.send(action, now_s);  // the leader repeats its action every tick
    radio.to_leader.send(notice, now_s);    // the follower says every tick whether it stopped
  }
  const FollowerNotice* received = radio.to_leader.receive(now_s);
  heard.notice = received != nullptr && received->motion_id == action.motion_id ? received : nullptr;
  if (heard.notice != nullptr && heard.notice->rolling && std::isnan(action.follower_rolling_s)) {
    action.follower_rolling_s = now_s;
  }
}

void ActionTick::rover_tick(Team& team, TeamRadio& radio, RoverStack& stack, double now_s,
                            int64_t tick, const Heard& heard, WrenchStatistics& statistics,
                            MotionState& motion) const noexcept {
  const TeamAction& action = motion.action;
  const core::WheelOdometry odometry = team.plant.odometry(stack.id());
  const bool leads = stack.role() == Role::kLeader;
  const TeamAction* seen = leads ? &action : radio.to_follower.receive(now_s);
  const double local = leads ? now_s : heard.follower_clock_s;
  // The partner's stop, told over the link: stop too (§3.2.2, "stop both rovers upon
  // failure"); the leader also stops when the follower falls silent.
  const bool partner_stopped =
      leads ? heard.notice != nullptr && heard.notice->stopped
            : seen != nullptr && seen->motion_id == action.motion_id && seen->leader_stopped;
  const double partner_sent_s = heard.notice != nullptr ? heard.notice->sent_s : action.sync_time_s;
  const char* partner = core::rover_name(partner_of(stack.id()));
  if (stack.on_partner(partner_stopped, partner, partner_sent_s, local)) {
    stop_on_trip(team, stack, now_s, tick, motion.outcome);
  }
  RoverStatusRecord status{};
  status.utime = to_utime(now_s);
  const bool was_tripped = stack.tripped();
  const core::BodyVelocityCommand command = stack.on_action_tick(local, odometry, seen, &status);
  if (!was_tripped && stack.tripped()) stop_on_trip(team, stack, now_s, tick, motion.outcome);  // link silence
  if (!stack.tripped()) team.plant.command_body_velocity(stack.id(), command);
  if (publish_statuses_) team.telemetry.statuses.try_push(status);
  statistics.close_tick(stack.id(), now_s, stack.mean(), stack.reference(), lever_arm_m_);
  int& rest = motion.rest_ticks[static_cast<std::size_t>(stack.id())];
  rest = std::abs(status.actual_velocity_mps) < kRestSpeedMps ? rest + 1 : 0;
}

void ActionTick::judge_done(const Team& team, MotionState& motion) noexcept {
  const bool any_tripped = team.stacks[0].tripped() || team.stacks[1].tripped();
  for (std::size_t r = 0; r < team.stacks.size(); ++r) {
    motion.done[r] = team.stacks[r].finished() || (any_tripped && motion.rest_ticks[r] >= kRestTicks);
  }
}

}  // namespace rcc::executive
