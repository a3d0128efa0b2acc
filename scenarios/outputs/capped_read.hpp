// Input files read whole, with a size cap: a scenario or sweep file (a few
// MB), a path file (a few hundred MB). A file beyond its cap, or a device or
// pipe that keeps giving bytes (/dev/zero), is refused once the cap is
// passed, so a mistaken path never fills the memory. The caps can be raised
// with the environment variables named below.
#pragma once

#include <cstddef>
#include <string>

namespace cddr::scenario {

/// Scenario and sweep files: 8 MiB, or CDDR_MAX_SCENARIO_BYTES.
std::size_t scenarioFileCap();
/// Path files (CSV, G-code): 256 MiB, or CDDR_MAX_PATH_FILE_BYTES.
std::size_t pathFileCap();

/// The bytes of `path`; throws std::runtime_error with the reason alone ("it
/// does not exist", "it is a directory, not a file", "it is larger than ... ",
/// a read error), for the caller to put after the file's name.
std::string readCapped(const std::string& path, const std::string& what, std::size_t cap,
                       const char* cap_variable);

}  // namespace cddr::scenario
