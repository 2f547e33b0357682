// The sign of the follower's velocity correction (Fig. 4): which way a formation error must push
// the follower's speed, per motion axis, direction of motion and side of the follower.
//
// Conventions. The wrench is the one the beam exerts on the follower's gripper, in the rover frame
// (x forward, y left, z up; T_Z > 0 is counter-clockwise seen from above). The controlled V is
// the follower's speed along its direction of motion (V_B >= 0), and the PI law applies
//     V_NEW = V_B + s · (K_P·E + K_I·ΣE),      s = correction_sign(axis, direction, side),
// with E the drive error of Eq. 5 or the crab error of Eq. 6. The side is the follower's
// position relative to the leader along the beam (the rover y axis): kRight = the follower is at
// −y of the leader (the paper's experiments, §4.1).
//
// Drive (motion along x). The follower ahead of the leader yaws the beam so that its own end
// leads: with the follower on the right driving forward the beam runs from the follower back-left
// to the leader, i.e. it has turned counter-clockwise; the wrist resists that yaw, so the beam
// twists the gripper counter-clockwise: T_Z > 0. Ahead means it must slow down (Fig. 4 left, top: "slows down to reduce
// counterclockwise torque"), so s = −1. Mirroring the side or the direction flips the yaw:
//
//   side   direction  follower ahead gives   ahead must slow, so   s
//   right  forward    T_Z > 0 (CCW)          V = V_B − K_P·E      −1
//   right  backward   T_Z < 0 (CW)           V = V_B + K_P·E      +1
//   left   forward    T_Z < 0 (CW)           V = V_B + K_P·E      +1
//   left   backward   T_Z > 0 (CCW)          V = V_B − K_P·E      −1
//   i.e. s_drive = y_side · x_direction with y_side = +1 left / −1 right, x_direction = ±1.
//
// Crab (motion along y). Compression (spacing too small) pushes the follower away from the
// leader: F_Y < 0 with the follower on the right, F_Y > 0 on the left. Under compression the
// follower speeds up when moving away from the leader and slows when moving toward it (Fig. 4
// right); under tension the reverse. Both say: the beam pushing the follower along its direction
// of motion means "go faster", whatever the side:
//
//   side   crab   moving    compression gives   compression must   s
//   right  right  away      F_Y < 0             speed up           −1
//   right  left   toward    F_Y < 0             slow down          +1
//   left   left   away      F_Y > 0             speed up           +1
//   left   right  toward    F_Y > 0             slow down          −1
//   i.e. s_crab = y_direction (+1 crab left, −1 crab right); the side drops out.
//
// Fig. 4 (right) calls the force that asks for more spacing (compression) "positive" without
// giving its frame; in ours (the force on the gripper, y left) compression is negative for a
// right-side follower and positive for a left-side one. The physical rule above is what we
// implement.
//
// RT safe (constexpr, no allocation, no exceptions).
#pragma once

namespace rcc::core {

/// The two motions in formation that the follower's PI laws regulate (§3.2.2).
enum class MotionAxis { kDrive, kCrab };

/// Direction of motion along the axis: drive kPositive = forward (+x), kNegative = backward;
/// crab kPositive = left (+y), kNegative = right.
enum class Direction { kPositive, kNegative };

/// The follower's side of the leader along the beam: kLeft = +y of the leader, kRight = −y.
enum class FollowerSide { kLeft, kRight };

/// +1 or −1: the factor s of V_NEW = V_B + s · (K_P·E + K_I·ΣE). The table is in the header
/// comment above.
constexpr int correction_sign(MotionAxis axis, Direction direction, FollowerSide side) noexcept {
  const bool positive = direction == Direction::kPositive;
  if (axis == MotionAxis::kCrab) return positive ? +1 : -1;  // crab left +1, crab right -1
  if (side == FollowerSide::kRight) return positive ? -1 : +1;  // forward -1, backward +1
  return positive ? +1 : -1;                                  // left: forward +1, backward -1
}

}  // namespace rcc::core
