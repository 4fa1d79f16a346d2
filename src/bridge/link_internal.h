#pragma once
// What the links share inside flatflight::bridge (not installed).

namespace flatflight::bridge {

/// Waits up to timeout_s (rounded up to whole milliseconds, negative as 0) until fd has bytes
/// to read; true when it has.
bool wait_readable(int fd, double timeout_s);

}  // namespace flatflight::bridge
