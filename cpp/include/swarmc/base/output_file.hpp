// Output files the engine writes (CSV, JSON): checked before any work, and
// written whole or not at all.
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace swarmc {

// Throws std::invalid_argument ("KEY = PATH: why") unless PATH can be written:
// not empty, not a directory, no NUL, in an existing writable directory (or an
// existing non-regular file such as /dev/stdout or a pipe, which is streamed to).
void check_output_path(const std::string& key, const std::string& path);

// Writes a regular file through a uniquely named temporary file in the
// target's directory, renamed over it at the end: a failure or an interrupt
// leaves the old file (or none) and no temporary behind. A symlink's target
// is written. A non-regular target (a terminal, a pipe) is streamed to.
// Throws std::runtime_error naming the path when it cannot write.
void write_file_atomically(const std::string& path, const std::string& what,
                           const std::function<void(std::ostream&)>& write);

}  // namespace swarmc
