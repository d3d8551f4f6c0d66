#pragma once
// The exit codes and error idiom of every binary of the project, in one place:
//   0  done;
//   1  a run-time failure: a file that cannot be read, the bus, a device;
//   2  a usage or configuration error: a bad flag, a value out of range, an unusable file's content
//      named as such. Configuration is validated once, and a bad value throws std::invalid_argument
//      with a message naming it; run_main turns it into "program: message" and exit 2.
// The hot paths never throw: they return a status enum.

#include <functional>
#include <string_view>

namespace esm {

// Runs body and returns its exit code; std::invalid_argument -> 2, any other exception -> 1, each
// with one line on stderr that names the program.
int run_main(std::string_view program, const std::function<int()>& body);

}  // namespace esm
