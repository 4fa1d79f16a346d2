#pragma once
// Runs another program (the Python plotting script, the Dask driver) with an argument vector:
// no shell stands between flatflight and it, so no argument (a directory named "it's", a title
// with a quote) is ever parsed as shell syntax.

#include <string>
#include <utility>
#include <vector>

namespace flatflight::app {

/// Runs argv[0] (looked up on PATH when it has no slash) with argv and the environment plus
/// `env` (name, value; a name already set is replaced), waits for it and returns its exit
/// status (128 + the signal's number when a signal ended it). Throws flatflight::Error when the
/// program cannot be started.
int run_program(const std::vector<std::string>& argv,
                const std::vector<std::pair<std::string, std::string>>& env = {});

}  // namespace flatflight::app
