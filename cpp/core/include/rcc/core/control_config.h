// Parameters of the rovers' real-time stacks, with the paper's values as defaults.
//
// Units. The paper gives its gains without units. We read them as velocity in cm/s (the paper's
// distances are in cm) per torque in lbf·in and per force in lbf, the US calibration of a wrist
// F/T cell of the ATI class; the reasons and the measurements are in docs/world.md, "The gains'
// unit". The config states each gain in its unit (keys end in _cmps_per_lbfin, _cmps_per_lbf;
// ΣE_MAX in lbf·in or lbf) and the controllers convert to SI (m/s per N·m or per N) once, at
// construction; everything at run time is SI. The accumulated error ΣE is a plain sum of
// per-tick errors (kept in N·m or N).
//
//   drive PI on E_D = T_Z − T_Z0 − T_FY   K_P 0.4, K_I 0.0, ΣE_MAX 0.0   (Eq. 4, 5)
//   crab  PI on E_C = F_Y − F_Y0          K_P 0.6, K_I 0.05, ΣE_MAX 6.0  (Eq. 4, 6)
//   safety: sustained |T_Z| > 4.0 N·m or |F_Y| > 44.6 N                  (§3.2.2)
//   F/T sampled at 20 × the action rate and averaged                     (§3.2.2)
//   leader starts 2 s after synchronisation                              (§3.2.2)
//
// ΔV_MAX (Eq. 7) is not given by the paper: 0.5 cm/s per action tick (5 cm/s² at 10 Hz) lets the
// follower go from rest to a few cm/s in under a second while a single noisy tick cannot jerk
// the beam.
#pragma once

#include <string>
#include <string_view>

#include "rcc/core/params.h"
#include "rcc/core/steering_config.h"

namespace rcc::core {

/// The unit of a law's error in which its gains are stated: the TOML keys' suffix, the name
/// printed in messages, and its size in the error's SI unit (N·m for drive, N for crab).
struct GainUnit {
  std::string_view key;
  std::string_view name;
  double si_per_unit = 1.0;
};
inline constexpr GainUnit kGainPerNewtonMetre{"nm", "(N·m)", 1.0};
inline constexpr GainUnit kGainPerNewton{"n", "N", 1.0};
// 1 lbf = 4.4482216152605 N and 1 in = 0.0254 m, both exact by definition.
inline constexpr GainUnit kGainPerPoundForceInch{"lbfin", "(lbf·in)", 4.4482216152605 * 0.0254};
inline constexpr GainUnit kGainPerPoundForce{"lbf", "lbf", 4.4482216152605};

/// Gains and limits of one PI velocity law (Eq. 4 and 7), K_P and K_I in (cm/s) per
/// `error_unit`, ΣE_MAX in `error_unit`. The unit names the TOML keys and sets the conversion.
struct PiGainsConfig {
  double kp_cmps_per_unit = 0.0;     // K_P, (cm/s) per unit of error
  double ki_cmps_per_unit = 0.0;     // K_I, (cm/s) per unit of accumulated error
  double integral_max = 0.0;         // ΣE_MAX, unit of error
  double max_step_cmps = 0.5;        // ΔV_MAX, cm/s per action tick
  double base_speed_cmps = 2.0;      // V_B, cm/s (the paper gives none; see config/world.toml)
  GainUnit error_unit = kGainPerNewtonMetre;

  template <class V>
  void visit(V& v) {
    const std::string u(error_unit.key);
    const std::string unit_name(error_unit.name);
    v.real("kp_cmps_per_" + u, kp_cmps_per_unit, {0.0, 100.0}, "(cm/s)/" + unit_name);
    v.real("ki_cmps_per_" + u, ki_cmps_per_unit, {0.0, 100.0}, "(cm/s)/" + unit_name);
    v.real("integral_max_" + u, integral_max, {0.0, 1.0e4}, unit_name);
    v.real("max_step_cmps", max_step_cmps, {1.0e-3, 100.0}, "cm/s per action tick");
    v.real("base_speed_cmps", base_speed_cmps, {0.01, 50.0}, "cm/s");
  }
};

inline PiGainsConfig paper_drive_gains() {
  PiGainsConfig gains;
  gains.kp_cmps_per_unit = 0.4;
  gains.ki_cmps_per_unit = 0.0;
  gains.integral_max = 0.0;
  gains.base_speed_cmps = 2.4;  // V_B of a drive, ours: fitted to Table I's delayed mean and failures (docs/world.md)
  gains.error_unit = kGainPerPoundForceInch;
  return gains;
}

inline PiGainsConfig paper_crab_gains() {
  PiGainsConfig gains;
  gains.kp_cmps_per_unit = 0.6;
  gains.ki_cmps_per_unit = 0.05;
  gains.integral_max = 6.0;
  // ΔV_MAX is ours (the paper gives none), fitted while the gains were read per N: at 0.5 cm/s
  // per tick, as for drive, the integrator wound up through the slew limit into a ±10-15 N cycle
  // in 19 of 100 controlled crabs (σ up to 8.6 N, table2 campaign seed 90210); 1.0 left none
  // above 0.16 N. Per lbf the 100 controlled crabs have σ at most 1.56 N (docs/calibration.md).
  gains.max_step_cmps = 1.0;
  // V_B of a crab, ours: fitted to Table II's delayed failures in the furrowed pit on the soft
  // side slip (docs/world.md, "Side slip").
  gains.base_speed_cmps = 1.5;
  gains.error_unit = kGainPerPoundForce;
  return gains;
}

/// [control]: the follower's velocity laws and the formation steering.
struct ControlConfig {
  /// The law that keeps the formation when a command does not choose: "paper" (Eq. 4-7 alone:
  /// the follower corrects its speed on drives and crabs, turns run open loop) or "steering"
  /// (Eq. 4-7 and the steering of formation_steering.h, turns included).
  std::string formation = "steering";
  PiGainsConfig drive = paper_drive_gains();
  PiGainsConfig crab = paper_crab_gains();
  SteeringConfig steering;
  /// Lever arm l of Eq. 5's T_FY = l · F_Y: the x distance (sensor frame) from the F/T sensor
  /// origin to the grasp point where the beam's lateral force acts. A lateral force F_Y at the
  /// grasp point makes a torque l · F_Y about the sensor's z axis that is not beam misalignment.
  double lateral_force_lever_arm_m = 0.04;

  template <class V>
  void visit(V& v) {
    v.text("formation", formation, {"paper", "steering"});
    v.section("drive", drive);
    v.section("crab", crab);
    v.section("steering", steering);
    v.real("lateral_force_lever_arm_m", lateral_force_lever_arm_m, {-1.0, 1.0}, "m");
  }
};

/// [safety]: the stop-on-threshold monitor each rover runs on every F/T sample.
struct SafetyConfig {
  double max_torque_z_nm = 4.0;   // |T_Z| limit
  double max_force_y_n = 44.6;    // |F_Y| limit
  /// Consecutive samples over a limit before the stop latches: 10 samples = 50 ms at the default
  /// 200 Hz F/T rate, half an action tick — longer than a contact spike, short enough that the
  /// beam's load cannot double before the rover stops.
  int sustain_samples = 10;
  /// Sensor health (ours; the paper is silent): this many consecutive bit-identical samples (all
  /// six components) are a frozen sensor — a live one always carries noise (world.ft_sensor) —
  /// 20 samples = 0.1 s; 0 turns the check off (a noiseless plant).
  int stuck_samples = 20;
  /// This many consecutive F/T periods without a sample are a stale sensor: 10 = 50 ms, as long
  /// as sustain_samples (a stop is never later for a missing sensor than for an overload).
  int stale_samples = 10;

  template <class V>
  void visit(V& v) {
    v.real("max_torque_z_nm", max_torque_z_nm, {0.01, 100.0}, "N·m");
    v.real("max_force_y_n", max_force_y_n, {0.01, 1000.0}, "N");
    v.integer("sustain_samples", sustain_samples, {1, 10000});
    v.integer("stuck_samples", stuck_samples, {0, 10000});
    v.integer("stale_samples", stale_samples, {1, 10000});
  }
};

/// [timing]: the fixed rates (docs/design.md §3). The physics step must divide the F/T period.
struct TimingConfig {
  double physics_dt_s = 0.005;    // 200 Hz: one ODE step per F/T sample
  double action_rate_hz = 10.0;   // action selection and PI update
  int ft_samples_per_action = 20; // F/T samples averaged per action tick (the paper's 20×)

  double ft_period_s() const { return 1.0 / (action_rate_hz * ft_samples_per_action); }

  template <class V>
  void visit(V& v) {
    v.real("physics_dt_s", physics_dt_s, {1.0e-4, 0.02}, "s");
    v.real("action_rate_hz", action_rate_hz, {0.5, 100.0}, "Hz");
    v.integer("ft_samples_per_action", ft_samples_per_action, {1, 1000});
  }

  /// Physics steps per F/T sample; throws ConfigError unless physics_dt_s divides the F/T period.
  int physics_steps_per_ft_sample() const;
};

/// [formation]: who leads and how the team starts a motion together.
struct FormationConfig {
  std::string leader = "srr";     // the other rover follows (the paper: follower on the right)
  double leader_delay_s = 2.0;    // leader waits this long after synchronisation

  template <class V>
  void visit(V& v) {
    v.text("leader", leader, {"srr", "srr2k"});
    v.real("leader_delay_s", leader_delay_s, {0.0, 60.0}, "s");
  }
};

/// [executive]: liveness, watchdog, session ownership and the --fast lockstep.
struct ExecutiveConfig {
  double heartbeat_period_s = 0.25;
  /// A motion stops when no supervisor heartbeat arrived for this long: wall clock in
  /// --realtime, simulated time (since the last acknowledged time) in --fast.
  double watchdog_timeout_s = 0.3;
  /// Another session may claim the executive once the owner has been silent this long (wall).
  double session_timeout_s = 2.0;
  /// --fast: the world runs at most this far (simulated) ahead of the time the supervisor
  /// acknowledged, then waits for it (executive/lockstep.h).
  double lockstep_lead_s = 0.3;
  /// --fast: the beacon (an executive heartbeat the supervisor echoes at once) goes out when the
  /// world is within this of the lead's bound (at most half the lead), so the echo usually
  /// arrives before the world must wait: one round trip per (lead - margin) of simulated time.
  double lockstep_beacon_margin_s = 0.03;
  /// --fast: a supervisor whose heartbeats stop this long (wall) while the world waits for it is
  /// declared dead and the motion stops.
  double liveness_timeout_s = 5.0;
  /// The HMAC key file (executive/message_auth.h); "" means the default path: $RCC_KEY_FILE,
  /// else $XDG_CONFIG_HOME/rcc/rcc.key, else ~/.config/rcc/rcc.key.
  std::string key_file;
  /// A command's or heartbeat's wall_utime must be within this of the executive's wall clock
  /// (replay protection together with the seq and the heartbeat count).
  double auth_window_s = 5.0;
  /// true: a STOP without a valid mac is accepted too (an operator's console without the key).
  bool open_stop = false;
  /// A decoded command with a missing or wrong mac gets a REASON_UNAUTHENTICATED ack, at most
  /// this many per second (a token bucket holding one second's worth); beyond it, counted only.
  double unauthenticated_ack_rate_hz = 20.0;
  /// true: the receive socket's kernel filter keeps out the short messages of every channel but
  /// commands and supervisor heartbeats (rcc/gate/channel_filter.h), the executive's own
  /// telemetry and a flood on other channels included; the kernel then counts its filter's
  /// drops with a full buffer's, so receive_overruns is -1 (unknown). false: every packet on the
  /// group is read, and receive_overruns counts the full buffer's drops.
  bool channel_filter = true;

  template <class V>
  void visit(V& v) {
    v.real("heartbeat_period_s", heartbeat_period_s, {0.01, 10.0}, "s");
    v.real("watchdog_timeout_s", watchdog_timeout_s, {0.05, 60.0}, "s");
    v.real("session_timeout_s", session_timeout_s, {0.1, 600.0}, "s");
    v.real("lockstep_lead_s", lockstep_lead_s, {0.001, 60.0}, "s");
    v.real("lockstep_beacon_margin_s", lockstep_beacon_margin_s, {0.0, 60.0}, "s");
    v.real("liveness_timeout_s", liveness_timeout_s, {0.1, 600.0}, "s");
    v.text("key_file", key_file, {});  // any path
    v.real("auth_window_s", auth_window_s, {0.1, 600.0}, "s");
    v.flag("open_stop", open_stop);
    v.real("unauthenticated_ack_rate_hz", unauthenticated_ack_rate_hz, {0.1, 10000.0}, "Hz");
    v.flag("channel_filter", channel_filter);
  }
};

}  // namespace rcc::core
