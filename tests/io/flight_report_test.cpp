#include "flatflight/io/flight_report.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "flatflight/core/errors.h"
#include "flatflight/core/trajectories.h"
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
  ensure_directory(dir.string());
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

TEST(SummaryJson, HasTheDocumentedKeys) {
  sim::FlightSummary s;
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

}  // namespace
}  // namespace flatflight::io
