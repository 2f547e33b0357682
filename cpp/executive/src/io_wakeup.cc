// Wake-up of the executive's I/O thread (see io_wakeup.h).
#include "rcc/executive/io_wakeup.h"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <cstring>

namespace rcc::executive {

IoWakeup::IoWakeup() : event_fd_(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {
  if (event_fd_ < 0) throw std::runtime_error(std::string("eventfd failed: ") + std::strerror(errno));
}

IoWakeup::~IoWakeup() {
  if (event_fd_ >= 0) ::close(event_fd_);
}

void IoWakeup::notify() noexcept {
  const std::uint64_t one = 1;
  // EAGAIN only when the counter is saturated: a wake-up is pending anyway.
  [[maybe_unused]] const ssize_t n = ::write(event_fd_, &one, sizeof one);
}

IoWakeup::Wake IoWakeup::wait_for_input(int input_fd, int timeout_ms) noexcept {
  pollfd fds[2] = {{input_fd, POLLIN, 0}, {event_fd_, POLLIN, 0}};
  const int ready = ::poll(fds, 2, timeout_ms);
  if (ready < 0) return errno == EINTR ? Wake::kTimeout : Wake::kError;
  bool notified = false;
  if (fds[1].revents & POLLIN) {
    std::uint64_t count = 0;
    notified = ::read(event_fd_, &count, sizeof count) == static_cast<ssize_t>(sizeof count);
  }
  if (fds[0].revents & (POLLIN | POLLERR | POLLHUP)) return Wake::kInput;
  if (notified) return Wake::kNotified;
  return Wake::kTimeout;
}

}  // namespace rcc::executive
