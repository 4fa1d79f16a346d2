#pragma once
// All-or-nothing output. A single file is written to a fresh temporary file beside the target
// (created with O_EXCL, so a planted symlink is never followed), synced and renamed over it. A
// run directory (log, summary, config, figures) is written into a fresh staging directory
// beside the target and swapped in whole on commit, so a directory never mixes two runs and a
// failed or interrupted run leaves the previous one as it was. SIGINT, SIGTERM and SIGHUP
// remove the staging files before the program ends.

#include <string>

namespace flatflight::io {

/// Writes `content` to `path` atomically. Throws flatflight::Error naming the path on failure
/// (the temporary file is removed).
void write_file_atomically(const std::string& path, const std::string& content);

/// The name of the marker file that every run directory holds.
constexpr const char* kRunMarker = ".flatflight-run";

/// One run's output directory, written as a transaction. At most one is open at a time.
class RunDirectory {
 public:
  /// Checks that `dir` is new, empty or an earlier flatflight run (it holds kRunMarker or only
  /// files flatflight writes), then creates the staging directory. Throws flatflight::Error.
  explicit RunDirectory(std::string dir);
  /// Removes the staging directory unless committed.
  ~RunDirectory();
  RunDirectory(const RunDirectory&) = delete;
  RunDirectory& operator=(const RunDirectory&) = delete;

  /// Writes a new file `name` (no '/') into the staging directory, synced.
  void write(const std::string& name, const std::string& content);
  /// Where other writers (the plotting script) put their files before the commit.
  const std::string& staging() const { return staging_; }
  const std::string& target() const { return dir_; }
  /// Makes the staged files the content of `dir`, replacing an earlier run atomically.
  void commit();

 private:
  std::string dir_, staging_;
  int staging_fd_ = -1;
  bool committed_ = false;
};

}  // namespace flatflight::io
