// The inter-rover link: delivery after the latency, newest message wins, seeded losses; the
// follower-to-leader direction with the same rules and a loss stream of its own.
#include "rcc/executive/inter_rover_link.h"

#include <gtest/gtest.h>

namespace rcc::executive {
namespace {

TeamAction action(int64_t id) {
  TeamAction a;
  a.motion_id = id;
  return a;
}

TEST(InterRoverLinkTest, DeliversAfterTheLatencyAndTheNewestWins) {
  core::LinkConfig config;
  config.latency_s = 0.05;
  InterRoverLink dut(config, 1);
  dut.send(action(1), 0.0);
  dut.send(action(2), 0.01);
  EXPECT_EQ(dut.receive(0.049), nullptr) << "nothing before the latency has passed";
  ASSERT_NE(dut.receive(0.05), nullptr);
  EXPECT_EQ(dut.receive(0.05)->motion_id, 1);
  EXPECT_EQ(dut.receive(0.07)->motion_id, 2);
  EXPECT_EQ(dut.receive(1.0)->motion_id, 2) << "the last delivered message stays visible";
  dut.clear();
  EXPECT_EQ(dut.receive(2.0), nullptr);
}

TEST(InterRoverLinkTest, LossesFollowTheSeedAndTheProbability) {
  core::LinkConfig config;
  config.latency_s = 0.0;
  config.loss_probability = 0.3;
  InterRoverLink a(config, 42);
  InterRoverLink b(config, 42);
  InterRoverLink c(config, 43);
  int same_as_b = 0, same_as_c = 0;
  for (int i = 0; i < 10000; ++i) {
    const bool sent_a = a.send(action(i), i);
    same_as_b += sent_a == b.send(action(i), i);
    same_as_c += sent_a == c.send(action(i), i);
  }
  EXPECT_EQ(same_as_b, 10000) << "same seed, same losses";
  EXPECT_LT(same_as_c, 9000) << "another seed, other losses";
  EXPECT_NEAR(static_cast<double>(a.lost()) / a.sent(), 0.3, 0.02);
}

TEST(InterRoverLinkTest, TheFollowersNoticesTakeTheLatencyAndLoseIndependentlyOfTheLeadersActions) {
  core::LinkConfig config;
  config.latency_s = 0.02;
  config.loss_probability = 0.3;
  InterRoverLink actions(config, 42);
  FollowerNoticeLink notices(config, 42);
  int same = 0;
  for (int i = 0; i < 10000; ++i) {
    same += actions.send(action(i), i) == notices.send(FollowerNotice{i, i % 2 == 0, double(i)}, i);
  }
  EXPECT_LT(same, 9000) << "the two directions draw their own losses from the one seed";
  EXPECT_NEAR(static_cast<double>(notices.lost()) / notices.sent(), 0.3, 0.02);

  FollowerNoticeLink clean(core::LinkConfig{}, 1);  // default latency 0.02 s, no loss
  clean.send(FollowerNotice{5, true, 1.0}, 1.0);
  EXPECT_EQ(clean.receive(1.019), nullptr);
  ASSERT_NE(clean.receive(1.02), nullptr);
  EXPECT_TRUE(clean.receive(1.02)->stopped);
  EXPECT_EQ(clean.receive(1.02)->motion_id, 5);
}

TEST(InterRoverLinkTest, NoLossWhenTheProbabilityIsZero) {
  InterRoverLink dut(core::LinkConfig{}, 7);
  for (int i = 0; i < 1000; ++i) EXPECT_TRUE(dut.send(action(i), i * 0.1));
  EXPECT_EQ(dut.lost(), 0);
}

}  // namespace
}  // namespace rcc::executive
