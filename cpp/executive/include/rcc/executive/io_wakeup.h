// Wake-up of the executive's I/O thread by the control thread.
//
// Contract: the I/O thread waits for LCM input with wait_for_input(lcm_fd, timeout_ms); it
// returns as soon as a message is readable, notify() was called, or the timeout passed. The
// control thread calls notify() when it needs the I/O thread at once (the --fast lockstep's
// beacon: the world waits for the supervisor's echo, so every microsecond of the round trip is
// simulated time not run). notify() is a non-blocking write to an eventfd: no lock, no
// allocation; a notify() with one already pending coalesces with it.
#pragma once

namespace rcc::executive {

class IoWakeup {
 public:
  IoWakeup();
  ~IoWakeup();
  IoWakeup(const IoWakeup&) = delete;
  IoWakeup& operator=(const IoWakeup&) = delete;

  /// Control thread: wake the I/O thread (async-signal-safe, never blocks).
  void notify() noexcept;
  /// Same, for a C-style callback (Lockstep's beacon hook); `self` is the IoWakeup.
  static void notify_hook(void* self) noexcept { static_cast<IoWakeup*>(self)->notify(); }

  enum class Wake { kInput, kNotified, kTimeout, kError };
  /// I/O thread: wait up to timeout_ms for `input_fd` to be readable or a notify(); a pending
  /// notification is consumed. kInput wins when both happened.
  Wake wait_for_input(int input_fd, int timeout_ms) noexcept;

 private:
  int event_fd_ = -1;
};

}  // namespace rcc::executive
