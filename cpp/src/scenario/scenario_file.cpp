// Reading a scenario file: regular files only, of a bounded size, read whole
// and no further (a device, a FIFO or a directory is refused before opening).
#include <filesystem>
#include <fstream>
#include <system_error>

#include "swarmc/scenario/scenario.hpp"

namespace swarmc {
namespace {
namespace fs = std::filesystem;

// What a non-regular file is, for the message.
const char* kind_of(fs::file_type type) {
  switch (type) {
    case fs::file_type::directory: return "a directory";
    case fs::file_type::block: return "a block device";
    case fs::file_type::character: return "a character device";
    case fs::file_type::fifo: return "a FIFO";
    case fs::file_type::socket: return "a socket";
    default: return "not a regular file";
  }
}

// The path as a message shows it: shortened, its NULs visible.
std::string shown_path(const std::string& path) {
  std::string s;
  for (char c : abbreviated(path)) s += c == '\0' ? std::string("\\0") : std::string(1, c);
  return s;
}

[[noreturn]] void refuse(const std::string& path, const std::string& why) {
  throw ScenarioError(shown_path(path) + ": " + why);
}

}  // namespace

std::string read_scenario_file(const std::string& path) {
  if (path.find('\0') != std::string::npos) refuse(path, "the path contains a NUL character");
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (error) refuse(path, "cannot open the scenario file (" + error.message() + ")");
  if (status.type() != fs::file_type::regular)
    refuse(path, std::string("not a scenario file: ") + kind_of(status.type()));
  const std::uintmax_t size = fs::file_size(path, error);
  const std::string too_large = " (at most " + std::to_string(kMaxScenarioFileBytes) + " bytes)";
  if (!error && size > kMaxScenarioFileBytes)
    refuse(path, "the scenario file is " + std::to_string(size) + " bytes" + too_large);
  std::ifstream in(path, std::ios::binary);
  if (!in) refuse(path, "cannot open the scenario file");
  // Read to the end, but never past the limit (the file may grow meanwhile).
  std::string text;
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxScenarioFileBytes) refuse(path, "the scenario file is larger than allowed" + too_large);
  }
  if (in.bad()) refuse(path, "cannot read the scenario file");
  return text;
}

}  // namespace swarmc
