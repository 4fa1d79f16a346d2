#include "flatflight/io/path_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "flatflight/core/errors.h"
#include "flatflight/core/trajectories.h"
#include "flatflight/flight/flight_config.h"
#include "flatflight/flight/flight_setup.h"
#include "flatflight/io/config.h"
#include "flatflight/io/input_file.h"
#include "support/matchers.h"
#include "support/temp_dir.h"

namespace flatflight::io {
namespace {
using flatflight::testing::ThrowsWithMessage;

// In one directory for the test binary, removed at its exit.
std::string write_temp(const std::string& name, const std::string& text) {
  static const flatflight::testing::TempDir dir("flatflight_path");
  const std::string path = dir / name;
  std::ofstream(path) << text;
  return path;
}

TEST(PathFile, WaypointsFromACsvWithHeaderCommentsAndHeadings) {
  const std::string f = write_temp("w.csv",
                                   "pn_m,pe_m,pd_m,psi_rad\n# the box\n0,0,-1,0\n\n"
                                   "1, 0, -1.5, 1.5\n1,1,-1,3\n");
  const Config c =
      flight::parse_config("", {"trajectory.type=waypoints", "trajectory.waypoints_file=" + f});
  const auto& w = c.trajectory.waypoints;
  ASSERT_EQ(w.waypoints_ned_m.size(), 3u);
  EXPECT_EQ(w.waypoints_ned_m[1], Vec3(1, 0, -1.5));
  EXPECT_EQ(w.heading.mode, HeadingProfile::Mode::kWaypoints);
  const auto traj = make_trajectory(c.trajectory);
  EXPECT_NEAR(traj->sample(traj->period_s()).psi_rad, 3.0, 1e-9);
}

TEST(PathFile, WaypointsFromAYamlFileInTheConfigsOwnForm) {
  const std::string f =
      write_temp("w.yaml",
                 "waypoints_ned_m:\n  - [0, 0, -1]\n  - {position_ned_m: [2, 0, -1], stop: true}\n"
                 "  - [2, 2, -1]\n");
  const Config c =
      flight::parse_config("", {"trajectory.type=waypoints", "trajectory.waypoints_file=" + f});
  ASSERT_EQ(c.trajectory.waypoints.waypoints_ned_m.size(), 3u);
  EXPECT_TRUE(c.trajectory.waypoints.constraints[1].stop);
}

TEST(PathFile, AMalformedFileNamesItsLine) {
  const std::string f = write_temp("bad.csv", "pn,pe,pd\n0,0,-1\n1,x,-1\n");
  EXPECT_TRUE(ThrowsWithMessage<ConfigError>(
      [&] {
        flight::parse_config("", {"trajectory.type=waypoints", "trajectory.waypoints_file=" + f});
      },
      f + ":3: '1,x,-1' is not pn_m, pe_m, pd_m [, psi_rad] (numbers)"));
  const std::string g = write_temp("short.csv", "0,0,-1\n1,0\n");
  EXPECT_TRUE(ThrowsWithMessage<ConfigError>([&] { read_waypoints_csv(g); },
                                             g + ":2: 2 columns is not allowed"));
  const std::string t = write_temp("t.csv", "0,0,0,-1,0\n1,1,0,-1,0\n1,2,0,-1,0\n");
  EXPECT_TRUE(ThrowsWithMessage<ConfigError>([&] { read_samples_csv(t); },
                                             t + ":3: t_s = 1.000000 is not allowed"));
  EXPECT_TRUE(ThrowsWithMessage<ConfigError>([&] { read_samples_csv("/nonexistent.csv"); },
                                             "'/nonexistent.csv' is not allowed: cannot be read"));
  const std::string dup = write_temp("dup.csv", "0,0,-1\n0,0,-1\n1,0,-1\n");
  EXPECT_TRUE(ThrowsWithMessage<ConfigError>(
      [&] {
        flight::parse_config("", {"trajectory.type=waypoints", "trajectory.waypoints_file=" + dup});
      },
      "waypoints_ned_m[1] repeats the one before"));
}

TEST(PathFile, SamplesOfAnotherPlannerAreInterpolatedThroughEverySample) {
  // The paper's figure eight sampled at 20 Hz, as another planner would write it: the path
  // passes through every sample, and its velocity is the figure eight's to 1% of the peak.
  FigureEightParams fp;
  fp.heading.mode = HeadingProfile::Mode::kRotating;
  const FigureEight eight(fp);
  std::string csv = "t_s,pn_m,pe_m,pd_m,psi_rad\n";
  for (int i = 0; i <= 300; ++i) {
    const FlatOutput y = eight.sample(0.05 * i);
    csv += std::to_string(0.05 * i) + "," + std::to_string(y.p_ned_m.x()) + "," +
           std::to_string(y.p_ned_m.y()) + "," + std::to_string(y.p_ned_m.z()) + "," +
           std::to_string(y.psi_rad) + "\n";
  }
  const std::string f = write_temp("s.csv", csv);
  const Config c =
      flight::parse_config("", {"trajectory.type=samples", "trajectory.samples_file=" + f});
  const auto traj = make_trajectory(c.trajectory);
  EXPECT_NEAR(traj->period_s(), 15.0, 1e-9);
  double worst_v = 0.0;
  for (int i = 0; i <= 300; ++i) {
    const FlatOutput y = traj->sample(0.05 * i), ref = eight.sample(0.05 * i);
    EXPECT_NEAR((y.p_ned_m - ref.p_ned_m).norm(), 0.0, 1e-6) << i;
    EXPECT_NEAR(y.psi_rad, ref.psi_rad, 1e-6) << i;
    if (i > 20 && i < 280) worst_v = std::max(worst_v, (y.v_ned_mps - ref.v_ned_mps).norm());
  }
  EXPECT_LT(worst_v, 0.01 * 0.87);
  // The config records the file, and replays through it.
  const std::string dumped = dump_config(c);
  EXPECT_NE(dumped.find("samples_file: " + f), std::string::npos);
  EXPECT_EQ(flight::parse_config(dumped, {}).trajectory.waypoints.waypoints_ned_m.size(), 301u);
  // Given relative to the working folder, it is recorded absolute: the run's config.yaml
  // replays from any folder.
  const std::string relative = std::filesystem::relative(f).string();
  ASSERT_NE(relative.front(), '/');
  const std::string dumped_rel = dump_config(
      flight::parse_config("", {"trajectory.type=samples", "trajectory.samples_file=" + relative}));
  EXPECT_NE(
      dumped_rel.find("samples_file: " + std::filesystem::path(f).lexically_normal().string()),
      std::string::npos)
      << dumped_rel.substr(dumped_rel.find("samples_file"), 80);
  EXPECT_TRUE(ThrowsWithMessage<ConfigError>(
      [&] {
        flight::parse_config("", {"trajectory.type=samples", "trajectory.samples_file=" + f,
                                  "trajectory.heading=constant"});
      },
      "the heading is the samples' psi_rad"));
}

TEST(PathFile, SamplesAtOnePointBecomeAHold) {
  const auto p =
      samples_path({PathRow{0, Vec3(0, 0, -1), 0.0, 1}, PathRow{1, Vec3(1, 0, -1), 0.0, 2},
                    PathRow{2, Vec3(1, 0, -1), 0.0, 3}, PathRow{3, Vec3(1, 0, -1), 0.0, 4},
                    PathRow{4, Vec3(2, 0, -1), 0.0, 5}},
                   "mem");
  ASSERT_EQ(p.waypoints_ned_m.size(), 3u);
  EXPECT_EQ(p.constraints[1].hold_s, 2.0);
  const MinSnapTrajectory traj(p);
  EXPECT_NEAR(traj.period_s(), 4.0, 1e-12);
  EXPECT_NEAR(traj.sample(2.5).v_ned_mps.norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace flatflight::io

namespace flatflight::io {
namespace {

// A FIFO, a directory or a device named as an input file is refused by its type, before
// anything could block on it; an oversized waypoint YAML before it is parsed.
TEST(InputFile, OnlyARegularFileOfBoundedSizeIsRead) {
  const flatflight::testing::TempDir tmp("flatflight_input");
  const std::string dir = tmp.path().string();
  const std::string fifo = dir + "/path.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_TRUE(flatflight::testing::ThrowsWithMessage<ConfigError>([&] { read_waypoints_csv(fifo); },
                                                                  "is a FIFO, not a regular file"));
  EXPECT_TRUE(flatflight::testing::ThrowsWithMessage<ConfigError>(
      [&] {
        flight::parse_config("",
                             {"trajectory.type=waypoints", "trajectory.waypoints_file=" + fifo});
      },
      "is a FIFO, not a regular file"));
  EXPECT_TRUE(flatflight::testing::ThrowsWithMessage<ConfigError>(
      [&] { read_samples_csv(dir); }, "is a directory, not a regular file"));
  EXPECT_TRUE(flatflight::testing::ThrowsWithMessage<ConfigError>(
      [&] { load_config({"/dev/zero"}, {}); },
      "--config = '/dev/zero' is not allowed: is a device"));
  const std::string big = dir + "/big.yaml";
  {
    std::ofstream out(big);
    out << "waypoints_ned_m:\n";
    for (int i = 0; i < 200000; ++i) out << "  - [" << i << ".125, 0.5, -1.25]\n";
  }
  EXPECT_TRUE(flatflight::testing::ThrowsWithMessage<ConfigError>(
      [&] {
        flight::parse_config("", {"trajectory.type=waypoints", "trajectory.waypoints_file=" + big});
      },
      "a file here may have at most 4 MiB"));
  const std::string small = dir + "/small.txt";
  std::ofstream(small) << "0123456789";
  EXPECT_EQ(read_input_file(small, "f", 10), "0123456789");
  EXPECT_TRUE(flatflight::testing::ThrowsWithMessage<ConfigError>(
      [&] { read_input_file(small, "f", 9); }, "10 bytes; a file here may have at most 9 bytes"));
}

}  // namespace
}  // namespace flatflight::io
