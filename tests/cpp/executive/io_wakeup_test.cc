// IoWakeup's contract (io_wakeup.h): a notify() ends the I/O thread's wait at once (long before
// its timeout), is consumed by that wait, and readable input is reported as input.
#include "rcc/executive/io_wakeup.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <thread>

namespace rcc::executive {
namespace {

TEST(IoWakeup, NotifyEndsTheWaitAndIsConsumed) {
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  IoWakeup dut;
  dut.notify();
  dut.notify();  // coalesces with the first
  EXPECT_EQ(dut.wait_for_input(pipe_fds[0], 10000), IoWakeup::Wake::kNotified);
  EXPECT_EQ(dut.wait_for_input(pipe_fds[0], 1), IoWakeup::Wake::kTimeout) << "consumed";
  ::close(pipe_fds[0]);
  ::close(pipe_fds[1]);
}

TEST(IoWakeup, NotifyFromAnotherThreadWakesABlockedWait) {
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  IoWakeup dut;
  std::thread notifier([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    dut.notify();
  });
  // A 60 s timeout: only the notify can end this wait in the test's lifetime.
  EXPECT_EQ(dut.wait_for_input(pipe_fds[0], 60000), IoWakeup::Wake::kNotified);
  notifier.join();
  ::close(pipe_fds[0]);
  ::close(pipe_fds[1]);
}

TEST(IoWakeup, ReadableInputIsReportedAsInput) {
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  IoWakeup dut;
  ASSERT_EQ(::write(pipe_fds[1], "x", 1), 1);
  dut.notify();
  EXPECT_EQ(dut.wait_for_input(pipe_fds[0], 10000), IoWakeup::Wake::kInput) << "input wins";
  EXPECT_EQ(dut.wait_for_input(pipe_fds[0], 10000), IoWakeup::Wake::kInput) << "still unread";
  ::close(pipe_fds[0]);
  ::close(pipe_fds[1]);
}

}  // namespace
}  // namespace rcc::executive
