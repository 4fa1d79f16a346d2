#include "flatflight/sim/lockstep_flights.h"

#include <algorithm>

#include "flatflight/core/assert.h"
#include "plant_kernel.h"

namespace flatflight::sim {
namespace {

using Lanes = kernel::Lanes<LockstepFlights::kLanes>;

// The lanes' step over N rotor slots with everything it calls inlined into one body, compiled
// twice: for any x86-64 (SSE2: a four-lane operation is two instructions) and for AVX (one).
// AVX alone adds no fused multiply-add, and this target compiles with -ffp-contract=off: both
// give each lane the scalar step's numbers.
template <int N, bool kRotor>
__attribute__((flatten)) void step_lanes(const kernel::PlantCoefficients<Lanes>& c, Lanes* x,
                                         const Lanes* cmd, const Lanes* wind) {
  kernel::step<N, kRotor>(c, x, cmd, wind);
}
#if defined(__x86_64__) && defined(__GNUC__)
#define FLATFLIGHT_TARGET_AVX __attribute__((target("avx")))
bool cpu_has_avx() { return __builtin_cpu_supports("avx"); }
#else
#define FLATFLIGHT_TARGET_AVX
bool cpu_has_avx() { return false; }  // the portable build only
#endif
template <int N, bool kRotor>
__attribute__((flatten)) FLATFLIGHT_TARGET_AVX void step_lanes_avx(
    const kernel::PlantCoefficients<Lanes>& c, Lanes* x, const Lanes* cmd, const Lanes* wind) {
  step_lanes<N, kRotor>(c, x, cmd, wind);  // inlined whole, compiled for AVX
}
#undef FLATFLIGHT_TARGET_AVX

}  // namespace

struct LockstepFlights::Coefficients : kernel::PlantCoefficients<Lanes> {};

LockstepFlights::LockstepFlights(Instructions instructions)
    : instructions_(instructions), c_(std::make_unique<Coefficients>()) {}
LockstepFlights::~LockstepFlights() = default;

void LockstepFlights::add(FlightSession& session, PositionController& controller) {
  FF_DEMAND(size() < kLanes && !session.done() && session.k_ == 0);
  flights_.push_back({&session, &controller});
}

void LockstepFlights::load_lane(int lane, const Flight& f) {
  const kernel::PlantCoefficients<double>& c = f.session->plant_.coefficients(f.session->dt_);
  kernel::for_each_coefficient(*c_, c, [lane](Lanes& dst, const double& src) { dst(lane) = src; });
}

void LockstepFlights::run() {
  if (flights_.empty()) return;
  std::array<int, kLanes> source{};  // the flight whose plant each lane holds
  for (int i = 0; i < kLanes; ++i) {
    source[static_cast<std::size_t>(i)] = i % size();
    load_lane(i, flights_[static_cast<std::size_t>(source[static_cast<std::size_t>(i)])]);
  }
  int rotors = 0;           // the most of any flight: every lane steps that many slots
  bool rotor_aero = false;  // any flight's: the others' zero coefficients add exact zeros
  for (const Flight& f : flights_) {
    rotors = std::max(rotors, f.session->plant_.rotor_count());
    rotor_aero = rotor_aero || f.session->plant_.rotor_aero();
    f.session->plant_outside_ = true;
    f.controller->reset();
  }
  const bool avx = instructions_ == Instructions::kBest && cpu_has_avx();
  Lanes x[kPlantStateSize], cmd[kMaxRotors], wind[3];
  std::array<bool, kLanes> stepping{};
  for (;;) {
    // Each flight flies to its next physics step (its controller's turns on the way).
    int any = -1;
    for (int i = 0; i < size(); ++i) {
      const Flight& f = flights_[static_cast<std::size_t>(i)];
      FlightSession& s = *f.session;
      while (!s.done() && !s.plant_pending_) s.step(*f.controller);
      stepping[static_cast<std::size_t>(i)] = s.plant_pending_;
      if (s.plant_pending_ && any < 0) any = i;
    }
    if (any < 0) return;
    std::array<const FlightSession*, kLanes> in{};
    for (int i = 0; i < kLanes; ++i) {
      // A lane without a flight stepping computes a copy of one that is (its result unused):
      // finite, ordinary numbers, whatever its own flight ended with.
      const bool own = i < size() && stepping[static_cast<std::size_t>(i)];
      const int from = own ? i : any;
      if (source[static_cast<std::size_t>(i)] != from) {
        source[static_cast<std::size_t>(i)] = from;
        load_lane(i, flights_[static_cast<std::size_t>(from)]);
      }
      in[static_cast<std::size_t>(i)] = flights_[static_cast<std::size_t>(from)].session;
    }
    // Each vector put together in registers and stored whole: the kernel's wide loads of
    // lanes stored one double at a time would wait on the stores (store forwarding).
    const auto gather = [&](Lanes& dst, auto&& value) {
      Lanes l;
      for (int i = 0; i < kLanes; ++i) l.v[i] = value(*in[static_cast<std::size_t>(i)]);
      dst = l;
    };
    for (int j = 0; j < kPlantStateSize; ++j)
      gather(x[j], [j](const FlightSession& s) { return s.x_(j); });
    for (int j = 0; j < kMaxRotors; ++j)
      gather(cmd[j], [j](const FlightSession& s) { return s.speed_cmd_(j); });
    for (int j = 0; j < 3; ++j)
      gather(wind[j], [j](const FlightSession& s) { return s.wind_now_(j); });
    kernel::with_slot_count(rotors, [&](auto slots) {
      if (avx && rotor_aero)
        step_lanes_avx<slots(), true>(*c_, x, cmd, wind);
      else if (avx)
        step_lanes_avx<slots(), false>(*c_, x, cmd, wind);
      else if (rotor_aero)
        step_lanes<slots(), true>(*c_, x, cmd, wind);
      else
        step_lanes<slots(), false>(*c_, x, cmd, wind);
    });
    // Every state stored before any is read: a flight's state read right after its lanes
    // were stored waits for the stores (a store-forwarding stall; measured 2% of a flight).
    for (int i = 0; i < size(); ++i) {
      if (!stepping[static_cast<std::size_t>(i)]) continue;
      FlightSession& s = *flights_[static_cast<std::size_t>(i)].session;
      for (int j = 0; j < kPlantStateSize; ++j) s.x_(j) = x[j](i);
    }
    for (int i = 0; i < size(); ++i)
      if (stepping[static_cast<std::size_t>(i)])
        flights_[static_cast<std::size_t>(i)].session->plant_stepped();
  }
}

}  // namespace flatflight::sim
