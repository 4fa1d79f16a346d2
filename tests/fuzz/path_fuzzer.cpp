// libFuzzer target for the path files a trajectory reads: waypoint CSV, samples CSV and YAML
// waypoint files (the first byte chooses), from their text as trajectory.waypoints_file and
// samples_file read them. Every input must end in what the readers promise (at least two rows,
// finite values, sample times increasing) or a flatflight::Error; a short valid path is also
// planned (the minimum-snap solve and its verification), which may only throw a
// flatflight::Error too. Anything else (another exception, a crash, a sanitizer report) is a bug.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "flatflight/core/errors.h"
#include "flatflight/io/path_file.h"
#include "flatflight/planning/min_snap_trajectory.h"

namespace {

void check_rows(const std::vector<flatflight::io::PathRow>& rows, bool samples) {
  if (rows.size() < 2) std::abort();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!rows[i].p_ned_m.allFinite() || (rows[i].psi_rad && !std::isfinite(*rows[i].psi_rad)))
      std::abort();
    if (samples && (!rows[i].psi_rad || (i > 0 && !(rows[i].t_s > rows[i - 1].t_s)))) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace flatflight;
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    WaypointParams w;
    switch (data[0] % 3) {
      case 0: {
        const auto rows = io::parse_waypoints_csv(text, "fuzz.csv");
        check_rows(rows, false);
        w.waypoints_ned_m.clear();
        for (const auto& r : rows) w.waypoints_ned_m.push_back(r.p_ned_m);
        break;
      }
      case 1: {
        const auto rows = io::parse_samples_csv(text, "fuzz.csv");
        check_rows(rows, true);
        w = io::samples_path(rows, "fuzz.csv");
        break;
      }
      default:
        io::parse_waypoints_yaml(text, "fuzz.yaml", w);
        for (const Vec3& p : w.waypoints_ned_m)
          if (!p.allFinite()) std::abort();
    }
    if (w.waypoints_ned_m.size() <= 64) {
      const MinSnapTrajectory t(w);
      if (!std::isfinite(t.period_s()) || !(t.period_s() > 0.0)) std::abort();
    }
  } catch (const flatflight::Error&) {
    // A clear error for bad input: expected.
  }
  return 0;
}
