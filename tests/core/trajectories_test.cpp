#include "flatflight/core/trajectories.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "flatflight/core/errors.h"
#include "support/matchers.h"

namespace flatflight {
namespace {
using testing::AllNear;

// Central differences of order h^2; the derivatives are smooth and O(1), so 1e-6 is ample.
constexpr double kStep = 1e-4;
constexpr double kFiniteDiffTol = 1e-6;

void expect_derivatives_consistent(const Trajectory& traj) {
  for (double t : {0.0, 0.37, 2.5, 7.1, 13.9}) {
    const FlatOutput m = traj.sample(t - kStep), p = traj.sample(t + kStep), y = traj.sample(t);
    const double h2 = 2 * kStep;
    EXPECT_TRUE(AllNear((p.p_ned_m - m.p_ned_m) / h2, y.v_ned_mps, kFiniteDiffTol)) << "t=" << t;
    EXPECT_TRUE(AllNear((p.v_ned_mps - m.v_ned_mps) / h2, y.a_ned_mps2, kFiniteDiffTol));
    EXPECT_TRUE(AllNear((p.a_ned_mps2 - m.a_ned_mps2) / h2, y.j_ned_mps3, kFiniteDiffTol));
    EXPECT_TRUE(AllNear((p.j_ned_mps3 - m.j_ned_mps3) / h2, y.s_ned_mps4, kFiniteDiffTol));
    EXPECT_NEAR((p.psi_rad - m.psi_rad) / h2, y.psi_rate_radps, kFiniteDiffTol);
    EXPECT_NEAR((p.psi_rate_radps - m.psi_rate_radps) / h2, y.psi_accel_radps2, kFiniteDiffTol);
    EXPECT_DOUBLE_EQ(y.t_s, t);
  }
}

TEST(FigureEight, DerivativesMatchFiniteDifferences) {
  FigureEightParams p;
  p.heading.mode = HeadingProfile::Mode::kRotating;
  expect_derivatives_consistent(FigureEight(p));
  p.lap_s = 6.0;
  p.heading = {HeadingProfile::Mode::kRate, 0.4, -0.7};
  expect_derivatives_consistent(FigureEight(p));
}

TEST(FigureEight, IsEq29WithOneLapPerLapTime) {
  FigureEightParams p;
  p.heading.mode = HeadingProfile::Mode::kRotating;
  const FigureEight f(p);
  EXPECT_NEAR(f.omega_radps(), 4 * kPi / 15.0, 1e-15);  // docs/paper.md, erratum 5
  const double w = f.omega_radps(), t = 3.3;
  const FlatOutput y = f.sample(t);
  EXPECT_NEAR(y.p_ned_m.x(), 1.0 * std::cos(w * t / 2), 1e-15);
  EXPECT_NEAR(y.p_ned_m.y(), 0.75 * std::sin(w * t), 1e-15);
  EXPECT_NEAR(y.p_ned_m.z(), -0.5 * std::sin(w * t) - 1.0, 1e-15);
  EXPECT_NEAR(y.psi_rad, w / 2 * t, 1e-15);
  EXPECT_TRUE(AllNear(f.sample(15.0).p_ned_m, f.sample(0.0).p_ned_m, 1e-12));
  // The lap is closed only after the full lap: half way the north position is reversed.
  EXPECT_NEAR(f.sample(7.5).p_ned_m.x(), -1.0, 1e-12);
  // Top speed of the default lap (docs/paper.md, erratum 5: 0.864 m/s).
  double vmax = 0;
  for (int i = 0; i < 15000; ++i) vmax = std::max(vmax, f.sample(i * 1e-3).v_ned_mps.norm());
  EXPECT_NEAR(vmax, 0.864, 1e-3);
}

TEST(FigureEight, HeadingModes) {
  FigureEightParams p;
  p.heading = {HeadingProfile::Mode::kConstant, 0.3, 5.0};
  EXPECT_DOUBLE_EQ(FigureEight(p).sample(4.0).psi_rad, 0.3);
  p.heading = {HeadingProfile::Mode::kRate, 0.3, 0.2};
  EXPECT_NEAR(FigureEight(p).sample(4.0).psi_rad, 0.3 + 0.8, 1e-15);
}

TEST(Circle, DerivativesAndRadius) {
  CircleParams p;
  p.heading.mode = HeadingProfile::Mode::kRotating;
  const Circle c(p);
  expect_derivatives_consistent(c);
  for (double t : {0.0, 1.0, 4.2})
    EXPECT_NEAR((c.sample(t).p_ned_m - p.center_ned_m).norm(), p.radius_m, 1e-12);
  EXPECT_NEAR(c.sample(1.0).psi_rate_radps, 2 * kPi / p.period_s, 1e-15);
}

TEST(Hover, StaysPut) {
  HoverParams p;
  p.heading = {HeadingProfile::Mode::kRate, 0.0, 0.5};
  const Hover h(p);
  expect_derivatives_consistent(h);
  EXPECT_TRUE(AllNear(h.sample(9.0).p_ned_m, p.p_ned_m, 0.0));
  EXPECT_TRUE(AllNear(h.sample(9.0).a_ned_mps2, Vec3::Zero(), 0.0));
}

TEST(Trajectories, InvalidParametersAreRejected) {
  FigureEightParams f;
  f.lap_s = 0.0;
  EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>([&] { FigureEight{f}; }, "lap_s"));
  f.lap_s = 15.0;
  f.alpha_m = std::nan("");
  EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>([&] { FigureEight{f}; }, "alpha_m"));
  CircleParams c;
  c.radius_m = -1.0;
  EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>([&] { Circle{c}; }, "radius_m"));
  HoverParams h;
  h.heading.mode = HeadingProfile::Mode::kRotating;
  EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>([&] { Hover{h}; }, "rotating"));
}

// The identity of trajectory type T built from P{}: the same again, another for each of
// `changed` (P{} with one parameter changed) and for each heading parameter changed alone.
template <class T, class P>
std::string expect_identity_per_parameter(std::vector<P> changed) {
  const HeadingProfile h = P{}.heading;
  std::vector<HeadingProfile> headings(4, h);
  headings[0].mode = HeadingProfile::Mode::kRate;
  headings[1].psi0_rad += 0.1;
  headings[2].rate_radps += 0.1;
  headings[3].min_speed_mps += 0.1;
  for (const HeadingProfile& other : headings) {
    changed.emplace_back();
    changed.back().heading = other;
  }
  const std::string base = *T(P{}).identity();
  EXPECT_EQ(*T(P{}).identity(), base);
  for (const P& p : changed) EXPECT_NE(*T(p).identity(), base);
  return base;
}

// identity(): equal for trajectories built from equal parameters, different when any parameter
// a sample reads differs (each changed alone, the heading's too), and different between types
// with the same numbers.
TEST(Trajectories, TheIdentityIsTheParametersEveryOneOfThem) {
  std::vector<FigureEightParams> eights(6);
  eights[0].alpha_m += 0.1;
  eights[1].beta_m += 0.1;
  eights[2].gamma_m += 0.1;
  eights[3].eta_m += 0.1;
  eights[4].lap_s += 0.1;
  eights[5].heading.psi0_rad = -0.0;  // the same samples as 0, but not the same bits
  const std::string eight = expect_identity_per_parameter<FigureEight>(eights);

  std::vector<CircleParams> circles(5);
  for (int i = 0; i < 3; ++i) circles[static_cast<std::size_t>(i)].center_ned_m[i] += 0.1;
  circles[3].radius_m += 0.1;
  circles[4].period_s += 0.1;
  const std::string circle = expect_identity_per_parameter<Circle>(circles);

  std::vector<HoverParams> hovers(3);
  for (int i = 0; i < 3; ++i) hovers[static_cast<std::size_t>(i)].p_ned_m[i] += 0.1;
  const std::string hover = expect_identity_per_parameter<Hover>(hovers);
  EXPECT_NE(circle, hover);
  EXPECT_NE(circle, eight);
  EXPECT_NE(eight, hover);
}

}  // namespace
}  // namespace flatflight
