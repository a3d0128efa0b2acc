// Input files read whole, with a size cap; see capped_read.hpp.
#include "capped_read.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace cddr::scenario {
namespace {

std::size_t capFrom(const char* variable, std::size_t fallback) {
  const char* v = std::getenv(variable);
  if (!v || !*v) return fallback;
  char* end = nullptr;
  const unsigned long long n = std::strtoull(v, &end, 10);
  return end && *end == '\0' && n > 0 ? static_cast<std::size_t>(n) : fallback;
}

std::string mib(std::size_t bytes) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g MiB (%zu bytes)", bytes / 1048576.0, bytes);
  return buf;
}

}  // namespace

std::size_t scenarioFileCap() { return capFrom("CDDR_MAX_SCENARIO_BYTES", std::size_t{8} << 20); }
std::size_t pathFileCap() { return capFrom("CDDR_MAX_PATH_FILE_BYTES", std::size_t{256} << 20); }

std::string readCapped(const std::string& path, const std::string& what, std::size_t cap, const char* variable) {
  namespace fs = std::filesystem;
  const std::string lead;  // the caller names the file
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) throw std::runtime_error(lead + "it does not exist");
  if (fs::is_directory(st)) throw std::runtime_error(lead + "it is a directory, not a file");
  const std::string tooLarge = "it is larger than " + mib(cap) + ", the cap for a " + what + " (" + variable +
                               " raises it)";
  if (fs::is_regular_file(st)) {
    const auto size = fs::file_size(path, ec);
    if (!ec && size > cap) throw std::runtime_error(lead + tooLarge);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(lead + std::strerror(errno));
  // Read in pieces up to the cap (a device or a pipe has no size).
  std::string text;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > cap) throw std::runtime_error(lead + tooLarge);
    if (!in) break;
  }
  if (in.bad()) throw std::runtime_error(lead + "read error");
  return text;
}

}  // namespace cddr::scenario
