#pragma once
/// The one conversion between the plant's run figures (loop::RunFigures) and the IDL's Metrics,
/// both ways: the plant writes it, the monitor reads it. Each field is named once, in the field
/// list of run_figures_msg.cpp, so the two directions cannot drift apart.

#include <cstdint>

#include "scara/loop/run_figures.hpp"
#include "scara_msgs.h"

namespace scara::dds {

/// Fills `out` from `figures` (stamp: seq = periods, `send_time_ns`). Every event the arbiter kept
/// goes on the wire: the IDL's bound is the arbiter's cap.
void to_msg(const loop::RunFigures& figures, std::int64_t send_time_ns, msg::Metrics& out);
/// The figures a Metrics sample carries (the plant-process-only fields, interrupted and
/// controller_silent, stay false).
loop::RunFigures from_msg(const msg::Metrics& metrics);

}  // namespace scara::dds
