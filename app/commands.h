#pragma once
// The `flatflight` subcommands. Each returns the process exit code and throws flatflight::Error
// for bad input (main turns it into a message and exit code 1).

#include <optional>
#include <string>
#include <vector>

namespace flatflight::app {

struct CommonOptions {
  std::vector<std::string> config_paths;  ///< merged in order, later keys win
  std::vector<std::string> overrides;
};

/// The feed-forward profile as CSV (to out_file, else standard output unless plot_file); with
/// plot_file also the paper's Fig. 4 of it as a PNG.
int run_reference(const CommonOptions& o, const std::optional<std::string>& out_file,
                  const std::optional<std::string>& plot_file = std::nullopt);
int run_gains(const CommonOptions& o, bool json);
/// Prints every limited quantity's peak and the fix; exit 0 when feasible, 1 when not.
int run_check(const CommonOptions& o);
/// The effective configuration as YAML; with `reference` every key's description instead.
int run_config(const CommonOptions& o, bool reference = false);
/// Plans the waypoint path and prints it; with out_dir also writes pieces.csv (each segment's
/// polynomial coefficients) and profile.csv (the path and every derivative at rate_hz).
int run_plan(const CommonOptions& o, const std::optional<std::string>& out_dir, bool with_plot);
/// What `fly` writes beyond log.csv, summary.json and config.yaml.
struct FlyOutputs {
  bool plot = false;     ///< the PNG figures
  bool report = false;   ///< report.html (Plotly, self-contained)
  bool animate = false;  ///< flight.mp4 (ffmpeg)
};
int run_fly(const CommonOptions& o, const std::string& out_dir, const FlyOutputs& extra);
int run_compare(const CommonOptions& o, const std::string& out_dir, bool plot);
/// `compare --suite NAME`: the flights of a benchmark suite (io/benchmark_suite.h) as a table,
/// suite.csv and suite.json.
int run_suite(const CommonOptions& o, const std::string& suite, const std::string& out_dir);

/// Runs the plotting script (python/flatflight_plot.py) with these arguments (no shell
/// between: each is passed as it is); throws flatflight::Error when it is missing or fails.
int plot(const std::vector<std::string>& args);

/// Exit code of a flight that diverged (its partial log is still written).
constexpr int kExitDiverged = 3;

}  // namespace flatflight::app
