// Gaps in command sequence numbers and kernel receive drops (see seq_gaps.h).
#include "rcc/executive/seq_gaps.h"

#include <dirent.h>
#include <cstdint>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <unordered_set>
#include <vector>

namespace rcc::executive {

SeqGaps::Session& SeqGaps::find(int64_t session_id) {
  for (auto it = sessions_.begin(); it != sessions_.end(); ++it) {
    if (it->id == session_id) {
      sessions_.splice(sessions_.begin(), sessions_, it);
      return sessions_.front();
    }
  }
  if (sessions_.size() >= kMaxSessions) {
    const auto forgotten = static_cast<int64_t>(sessions_.back().missing.size());
    unrecoverable_ = unrecoverable_ > INT64_MAX - forgotten ? INT64_MAX : unrecoverable_ + forgotten;
    sessions_.pop_back();
  }
  sessions_.push_front(Session{session_id, 0, {}});
  return sessions_.front();
}

void SeqGaps::observe(int64_t session_id, int64_t seq) {
  if (seq <= 0) return;
  Session& s = find(session_id);
  if (seq > s.highest) {
    const int64_t skipped = seq - s.highest - 1;  // no overflow: seq > highest >= 0
    gaps_ = gaps_ > INT64_MAX - skipped ? INT64_MAX : gaps_ + skipped;  // saturates (fuzz finding)
    const int64_t room = static_cast<int64_t>(kMaxOpenPerSession - std::min(kMaxOpenPerSession, s.missing.size()));
    const int64_t remembered = std::min(skipped, room);
    const int64_t lost = skipped - remembered;
    unrecoverable_ = unrecoverable_ > INT64_MAX - lost ? INT64_MAX : unrecoverable_ + lost;
    for (int64_t k = seq - remembered; k < seq; ++k) s.missing.insert(k);  // the newest ones
    s.highest = seq;
  } else if (s.missing.erase(seq) > 0) {
    ++recovered_;
  }
}

int64_t SeqGaps::open() const {
  int64_t total = 0;
  for (const Session& s : sessions_) total += static_cast<int64_t>(s.missing.size());
  return total;
}

int64_t udp_receive_drops() {
  std::unordered_set<std::string> inodes;
  DIR* fds = ::opendir("/proc/self/fd");
  if (fds == nullptr) return -1;
  while (const dirent* entry = ::readdir(fds)) {
    char target[128];
    const std::string link = std::string("/proc/self/fd/") + entry->d_name;
    const ssize_t n = ::readlink(link.c_str(), target, sizeof target - 1);
    if (n <= 0) continue;
    target[n] = '\0';
    const std::string text(target);
    if (text.rfind("socket:[", 0) == 0) inodes.insert(text.substr(8, text.size() - 9));
  }
  ::closedir(fds);
  int64_t drops = 0;
  bool read_any = false;
  for (const char* table : {"/proc/net/udp", "/proc/net/udp6"}) {
    std::ifstream in(table);
    if (!in) continue;
    read_any = true;
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      std::istringstream fields(line);
      std::vector<std::string> f;
      for (std::string word; fields >> word;) f.push_back(word);
      // sl local rem st tx:rx tr:tm retrnsmt uid timeout inode ref pointer drops
      if (f.size() < 13 || inodes.count(f[9]) == 0) continue;
      drops += std::stoll(f.back());
    }
  }
  return read_any ? drops : -1;
}

}  // namespace rcc::executive
