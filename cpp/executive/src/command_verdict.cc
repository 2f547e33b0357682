// The texts of admission's verdicts (see command_verdict.h).
#include "rcc/executive/command_verdict.h"

#include <cmath>
#include <sstream>

namespace rcc::executive {

std::string reason_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

CommandVerdict out_of_range(const char* field, double value, const std::string& accepted) {
  return CommandVerdict::reject(rcc::command_ack_t::REASON_OUT_OF_RANGE,
                                std::string(field) + " = " + reason_number(value) +
                                    " is out of range; accepted: " + accepted);
}

}  // namespace rcc::executive
