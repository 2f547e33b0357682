// The leader's pace (leader_pace.h): its profile below the start, the linear slow-down over the
// span, the floor at min_fraction, either sign of the load alike, and a non-finite error.
#include "rcc/core/leader_pace.h"

#include <limits>

#include <gtest/gtest.h>

namespace rcc::core {
namespace {

TEST(LeaderPaceTest, AnUnloadedLeaderRunsItsProfile) {
  const LeaderPaceConfig c;  // start 0.5 N·m, span 0.75 N·m, floor 0.2
  EXPECT_EQ(leader_pace_fraction(0.0, c), 1.0);
  EXPECT_EQ(leader_pace_fraction(0.5, c), 1.0) << "at the start the leader is not slowed yet";
  EXPECT_EQ(leader_pace_fraction(-0.5, c), 1.0);
}

TEST(LeaderPaceTest, ALoadedLeaderSlowsLinearlyOverTheSpanWhateverTheSign) {
  const LeaderPaceConfig c;
  EXPECT_DOUBLE_EQ(leader_pace_fraction(0.5 + 0.375, c), 0.5) << "half the span: half speed";
  EXPECT_DOUBLE_EQ(leader_pace_fraction(-(0.5 + 0.375), c), 0.5) << "the twist's sign does not matter";
  EXPECT_GT(leader_pace_fraction(0.6, c), leader_pace_fraction(0.9, c)) << "more load, slower";
}

TEST(LeaderPaceTest, AHeavilyLoadedLeaderCreepsAtTheFloorNeverStops) {
  const LeaderPaceConfig c;
  EXPECT_DOUBLE_EQ(leader_pace_fraction(1.25, c), 0.2);
  EXPECT_DOUBLE_EQ(leader_pace_fraction(3.9, c), 0.2) << "near the 4 N·m stop: still the floor, never 0";
}

TEST(LeaderPaceTest, ANonFiniteErrorLeavesTheProfileToTheSafetyMonitor) {
  const LeaderPaceConfig c;
  EXPECT_EQ(leader_pace_fraction(std::numeric_limits<double>::quiet_NaN(), c), 1.0);
  EXPECT_EQ(leader_pace_fraction(std::numeric_limits<double>::infinity(), c), 1.0);
}

}  // namespace
}  // namespace rcc::core
