#pragma once
// SIGINT and SIGTERM ask a process to stop: its loop checks stop_requested() and then shuts down
// cleanly (a zero twist sent, counters printed) instead of dying mid-message.

namespace esm {

void install_stop_handlers();
bool stop_requested();

}  // namespace esm
