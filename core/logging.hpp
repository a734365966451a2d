// SPDX-License-Identifier: Apache-2.0
// spdlog with an asynchronous sink: formatting and I/O happen on spdlog's worker thread, and a
// full queue overwrites the oldest entry rather than blocking a real-time caller. Real-time tasks
// still never log in steady state; this is for start-up, mode transitions and shutdown.
#pragma once
#include <string>

namespace swiftlet {

// Installs the default logger ("swiftlet", to stderr; also to `file` if non-empty).
void init_logging(const std::string& level, const std::string& file = "");
// Flushes and stops the async worker (call before exit so nothing is lost).
void shutdown_logging();

}  // namespace swiftlet
