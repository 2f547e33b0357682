// The answer of command admission: accepted, or rejected with a command_ack_t reason code and a
// text that names the field, the value and what is accepted. Every rejection of the executive's
// admission (command_check.h, command_rules.h) is one of these.
#pragma once

#include <cstdint>
#include <string>

#include "rcc/command_ack_t.hpp"

namespace rcc::executive {

struct CommandVerdict {
  bool accepted = false;
  int16_t reason_code = rcc::command_ack_t::REASON_NONE;
  std::string reason;  // names the field, the value and what is accepted

  static CommandVerdict accept() { return {true, rcc::command_ack_t::REASON_NONE, ""}; }
  static CommandVerdict reject(int16_t code, std::string why) { return {false, code, std::move(why)}; }
};

/// A number as the reasons print it: 10 significant digits ("20.5", "1e-09"), "nan", "inf", "-inf".
std::string reason_number(double value);

/// REASON_OUT_OF_RANGE: "<field> = <value> is out of range; accepted: <accepted>".
CommandVerdict out_of_range(const char* field, double value, const std::string& accepted);

}  // namespace rcc::executive
