#pragma once
// Reading a file the user names (a configuration, a waypoint or samples file, a campaign spec):
// only a regular file is read (a directory, a FIFO, a device or a socket is refused by its type
// before it is opened for reading, so nothing can block or stream forever), and a file larger
// than the limit is refused before a byte of it is loaded.

#include <cstddef>
#include <string>

namespace flatflight::io {

/// The whole file at `path`. `what` names it in messages (e.g. "trajectory.waypoints_file");
/// ConfigError "WHAT = 'PATH' is not allowed: ..." for a missing or unreadable file, one that is
/// not a regular file, or one of more than max_bytes.
std::string read_input_file(const std::string& path, const std::string& what,
                            std::size_t max_bytes);

}  // namespace flatflight::io
