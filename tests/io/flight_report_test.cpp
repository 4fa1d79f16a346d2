#include "flatflight/io/flight_report.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "flatflight/core/errors.h"
#include "flatflight/core/trajectories.h"
#include "flatflight/flight/flight_config.h"
#include "flatflight/flight/flight_setup.h"
#include "flatflight/io/output_file.h"
#include "support/matchers.h"

namespace flatflight::io {
namespace {

TEST(ReferenceCsv, HeaderAndRows) {
  const FigureEight f{FigureEightParams{}};
  const std::string csv = reference_csv(f, VehicleParams{}, 100.0, 15.0);
  std::istringstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header,
            "t_s,pn_m,pe_m,pd_m,vn_mps,ve_mps,vd_mps,psi_rad,thrust_N,roll_rad,pitch_rad,"
            "yaw_rate_radps");
  int rows = 0;
  for (std::string line; std::getline(in, line);) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 11);
  }
  EXPECT_EQ(rows, 1501);
}

TEST(ReferenceCsv, SingularTrajectoryThrows) {
  FigureEightParams p;
  p.alpha_m = p.beta_m = 0.0;
  p.lap_s = 4.0;
  const double w = 4 * kPi / p.lap_s;
  p.gamma_m = 9.80665 / (w * w);
  EXPECT_TRUE(flatflight::testing::ThrowsWithMessage<InfeasibleTrajectoryError>(
      [&] { reference_csv(FigureEight(p), VehicleParams{}, 1000.0, 4.0); }, "free fall"));
}

TEST(OutputFile, WritesAtomicallyAndReportsFailures) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "flatflight_output_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "a.csv").string();
  write_file_atomically(path, "x\n1\n");
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), "x\n1\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
  EXPECT_TRUE(flatflight::testing::ThrowsWithMessage<Error>(
      [&] { write_file_atomically((dir / "missing" / "b.csv").string(), "x"); }, "cannot write"));
  fs::remove_all(dir);
}

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::size_t entries(const std::filesystem::path& dir) {
  return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(dir),
                                                std::filesystem::directory_iterator{}));
}

TEST(OutputFile, PlantedSymlinkAtATemporaryNameIsNeverFollowed) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "flatflight_symlink_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "victim") << "keep\n";
  // The names an attacker could guess: the old fixed temporary name and the staging prefix.
  fs::create_symlink(dir / "victim", dir / ".a.csv.partial");
  fs::create_symlink(dir / "victim", dir / ".a.csv.XXXXXX");
  write_file_atomically((dir / "a.csv").string(), "new\n");
  EXPECT_EQ(read_text(dir / "victim"), "keep\n");
  EXPECT_EQ(read_text(dir / "a.csv"), "new\n");
  fs::remove_all(dir);
}

TEST(RunDirectory, ReplacesAnEarlierRunWholeAndNeverMixesRuns) {
  namespace fs = std::filesystem;
  const fs::path root = fs::temp_directory_path() / "flatflight_rundir_test";
  fs::remove_all(root);
  const fs::path dir = root / "run";
  {
    RunDirectory first(dir.string());
    first.write("log.csv", "first\n");
    first.write("compare.csv", "only in the first run\n");
    first.commit();
  }
  EXPECT_EQ(read_text(dir / "log.csv"), "first\n");
  {
    RunDirectory second(dir.string());
    second.write("log.csv", "second\n");
    // Until the commit the old run is untouched.
    EXPECT_EQ(read_text(dir / "log.csv"), "first\n");
    second.commit();
  }
  EXPECT_EQ(read_text(dir / "log.csv"), "second\n");
  EXPECT_FALSE(fs::exists(dir / "compare.csv"));  // no file of the first run is left beside it
  EXPECT_TRUE(fs::exists(dir / kRunMarker));
  EXPECT_EQ(entries(root), 1u);  // no staging directory left over
  {
    RunDirectory failed(dir.string());
    failed.write("log.csv", "third\n");
    // Destroyed without a commit, as when writing a later file throws.
  }
  EXPECT_EQ(read_text(dir / "log.csv"), "second\n");
  EXPECT_EQ(entries(root), 1u);
  fs::remove_all(root);
}

TEST(RunDirectory, RefusesToReplaceADirectoryItDidNotWrite) {
  namespace fs = std::filesystem;
  const fs::path root = fs::temp_directory_path() / "flatflight_foreign_test";
  fs::remove_all(root);
  fs::create_directories(root / "home");
  std::ofstream(root / "home" / "thesis.tex") << "precious\n";
  EXPECT_TRUE(flatflight::testing::ThrowsWithMessage<Error>(
      [&] { RunDirectory d((root / "home").string()); }, "thesis.tex"));
  EXPECT_EQ(read_text(root / "home" / "thesis.tex"), "precious\n");
  EXPECT_TRUE(flatflight::testing::ThrowsWithMessage<Error>(
      [&] { RunDirectory d((root / "home" / "thesis.tex").string()); }, "not a directory"));
  EXPECT_EQ(entries(root), 1u);
  fs::remove_all(root);
}

TEST(SummaryJson, HasTheDocumentedKeys) {
  FlightSummary s;
  s.rms_error_m = {0.1, 0.2, 0.3, 0.4};
  const auto j = summary_json(s, "paper", "flatness", "rotating", false, "");
  for (const char* k :
       {"rms_error_m", "max_abs_error_m", "rms_heading_error_rad", "max_speed_mps", "max_tilt_rad",
        "thrust_N", "saturated_fraction", "wall_time_s", "realtime_factor"})
    EXPECT_TRUE(j.contains(k)) << k;
  for (const char* axis : {"north", "east", "down", "3d"})
    EXPECT_TRUE(j["rms_error_m"].contains(axis));
  EXPECT_EQ(j["rms_error_m"]["3d"], 0.4);
  EXPECT_TRUE(j["thrust_N"].contains("min") && j["thrust_N"].contains("max"));
}

TEST(MetricsWindow, APlannedPathIsCountedWholeAndTheHoverAfterItApart) {
  // A 6.4 s path is 6.4 s of metrics (from 0, not a quarter of 11.4 s); the 5 s hover after it,
  // which would have diluted the rms, is reported apart.
  const std::vector<std::string> path = {
      "trajectory.type=waypoints",
      "trajectory.waypoints_ned_m=[[0, 0, -1], [2, 0, -1], [2, 1.2, -1]]",
      "trajectory.segment_s=[3.4, 3]", "scenario=paper"};
  const Config c = flight::parse_config("", path);
  EXPECT_EQ(c.simulation.metrics_start_s, 0.0);
  EXPECT_DOUBLE_EQ(c.simulation.metrics_end_s, 6.4);
  EXPECT_DOUBLE_EQ(c.simulation.duration_s, 11.4);
  const auto f = flight::fly(c);
  ASSERT_FALSE(f.diverged) << f.message;
  const FlightSummary& s = f.summary;
  EXPECT_EQ(s.samples, 641u);            // t = 0, 0.01, ..., 6.4 s
  EXPECT_EQ(s.after_end.samples, 500u);  // 6.41 .. 11.4 s
  // On the path the vehicle moves and errs more than in the hover after it.
  EXPECT_GT(s.rms_error_m.norm3d, s.after_end.rms_error_m.norm3d);
  EXPECT_GT(s.after_end.rms_error_m.norm3d, 0.0);
  const auto j = summary_json(s, "paper", "flatness", "constant", false, "");
  EXPECT_DOUBLE_EQ(j["metrics_end_s"].get<double>(), 6.4);
  EXPECT_EQ(j["after_metrics_end"]["samples"], 500u);
  EXPECT_NE(summary_table(s, "t").find("after 6.4 s [m]"), std::string::npos);
  // A given window wins; a periodic trajectory keeps the settling start and runs to the end.
  std::vector<std::string> given = path;
  given.push_back("simulation.metrics_start_s=1");
  given.push_back("simulation.metrics_end_s=4");
  const Config g = flight::parse_config("", given);
  EXPECT_EQ(g.simulation.metrics_start_s, 1.0);
  EXPECT_EQ(g.simulation.metrics_end_s, 4.0);
  const Config eight = flight::parse_config("", {});
  EXPECT_EQ(eight.simulation.metrics_start_s, 5.0);
  EXPECT_TRUE(std::isnan(eight.simulation.metrics_end_s));
  EXPECT_TRUE(
      summary_json(flight::fly(flight::parse_config("", {"simulation.duration_s=6"})).summary,
                   "paper", "flatness", "rotating", false, "")["metrics_end_s"]
          .is_null());
  given.push_back("simulation.metrics_end_s=1");
  EXPECT_TRUE(flatflight::testing::ThrowsWithMessage<ConfigError>(
      [&] { flight::parse_config("", given); },
      "simulation.metrics_end_s = 1 is not allowed: must be in (metrics_start_s, 1e5] s"));
  // The recorded config replays the window.
  EXPECT_EQ(flight::parse_config(dump_config(c), {}).simulation.metrics_end_s, 6.4);
}

}  // namespace
}  // namespace flatflight::io
