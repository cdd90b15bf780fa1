// The limits of a scenario's values. Apart from the scenario's types, so that
// what draws or checks values below the scenario (an obstacle field) can read them.
#pragma once

#include <cstdint>

namespace swarmc {

// The input limits, each named once (README "Limits"). The magnitudes keep
// every product the field and its derivatives form finite with a wide margin:
// coordinates up to 1e9 m, plus a centre travelling at 1e6 m/s for 1e9 s,
// times an axis of 1e6, squared, stay far below the largest double (1.8e308).
constexpr std::int64_t kMaxCraft = 1'000'000;        // swarm.count and the swarm.positions list
constexpr std::int64_t kMaxObstacles = 1'000'000;    // obstacles in all: [[obstacles]] plus every field's count
constexpr std::int64_t kMaxOutputSamples = 100'000'000;  // a scenario's or a run's output samples
constexpr std::int64_t kMaxSamples = 10'000'000;     // uncertainty.samples: an ensemble's size
constexpr double kMaxCoordinate = 1e9;              // [m] positions, centres, radii, distances (each component)
constexpr double kMaxSpeed = 1e6;                   // [m/s] the travel velocity, obstacle velocities (each component)
constexpr double kMaxFieldParameter = 1e6;          // potential parameters, obstacle strengths and length scales
constexpr double kMinLengthScale = 1e-6;            // [m] L_e, L_r, an obstacle's L: 1/L stays below 1e6
constexpr double kMaxMass = 1e9;                    // [kg]
constexpr double kMinFinalTime = 1e-6, kMaxFinalTime = 1e9;  // [s] simulation.t_final
constexpr double kMinRelativeTolerance = 1e-15;     // CVODES refuses rtol below its unit roundoff
constexpr double kMinAbsoluteTolerance = 1e-300;
constexpr std::uintmax_t kMaxScenarioFileBytes = std::uintmax_t{256} << 20;  // 256 MiB

}  // namespace swarmc
