#pragma once
// Between the controller's values and its LCM messages: the twist of a tick, and the configuration a
// log needs to recompute the twists (controller_config_t).

#include <cstdint>

#include "esm/controller_config.hpp"
#include "esm/controller_config_t.hpp"
#include "esm/controller_core.hpp"
#include "esm/twist_t.hpp"

namespace esm {

// Fills msg in place from a tick; msg.law is left as it is, so the loop never touches a string.
void fill_twist_message(const TickResult& tick, std::int64_t utime, std::int64_t seq, twist_t& msg);

controller_config_t config_message(const ControllerConfig& config, std::int64_t controller_id, std::int64_t utime);

// The configuration a message describes. Throws std::invalid_argument when the law is unknown or the
// configuration does not validate.
ControllerConfig config_from_message(const controller_config_t& msg);

}  // namespace esm
