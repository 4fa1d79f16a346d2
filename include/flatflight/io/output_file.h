#pragma once
// All-or-nothing file output: text is written to a temporary file beside the target and renamed
// over it only when complete, so a failed run never leaves a half-written file.

#include <string>

namespace flatflight::io {

/// Writes `content` to `path` atomically. Throws flatflight::Error naming the path on failure
/// (the temporary file is removed).
void write_file_atomically(const std::string& path, const std::string& content);

/// Creates the directory (and parents) if needed. Throws flatflight::Error naming it on failure.
void ensure_directory(const std::string& path);

}  // namespace flatflight::io
