// Conversion of the control thread's fixed-size records into the LCM messages of lcm_types/.
// I/O thread only (allocates: the messages hold strings and vectors). Per-rover arrays in the
// messages are indexed 0 = SRR, 1 = SRR2K.
#pragma once

#include <cstdint>

#include "rcc/executive/motion.h"
#include "rcc/executive/observation_service.h"
#include "rcc/executive/telemetry.h"
#include "rcc/fiducial_observation_t.hpp"
#include "rcc/image_t.hpp"
#include "rcc/motion_result_t.hpp"
#include "rcc/rover_status_t.hpp"
#include "rcc/safety_event_t.hpp"
#include "rcc/sim_truth_t.hpp"
#include "rcc/wrench_t.hpp"

namespace rcc::executive {

const char* rover_label(int rover);  // "srr", "srr2k"

rcc::wrench_t to_message(const WrenchBatchRecord& batch);
rcc::rover_status_t to_message(const RoverStatusRecord& status);
rcc::safety_event_t to_message(const SafetyRecord& safety, int64_t session_id, int64_t seq);
rcc::sim_truth_t to_message(const TruthRecord& truth);
rcc::motion_result_t to_message(const JobResult& job);
rcc::fiducial_observation_t to_message(const RoverObservation& observation, int64_t session_id,
                                       int64_t seq);
/// One camera (`left` true: the left one) of an observation that carries images.
rcc::image_t to_image(const RoverObservation& observation, bool left, int64_t session_id, int64_t seq);

}  // namespace rcc::executive
