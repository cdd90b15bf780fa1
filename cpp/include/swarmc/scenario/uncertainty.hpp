// Samples of a scenario's [uncertainty] table (docs/model.md#model-uncertainty): each one
// an ordinary deterministic scenario, a pure function of (seed, index).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "swarmc/scenario/scenario.hpp"

namespace swarmc {

// The most draws one sample may take before it is declared impossible.
constexpr int kMaxSampleAttempts = 1000;

// Sample `index` of s's [uncertainty] (seed: the table's unless given): s
// with explicit positions and explicit obstacles, each offset by the table's
// dispersions, and no [uncertainty] (nor [optimizer.robust]) table. Its
// [[obstacle_fields]] are drawn afresh (docs/model.md#model-uncertainty): field f with the
// seed sample_field_seed(seed, index, f), after the dispersions (its particles
// avoid the dispersed launch positions), and expanded, so the sample has every
// particle explicit, after its own obstacles. The dispersions move the
// scenario's own obstacles only: the drawn particles are already random.
//
// The stream: a 64-bit Mersenne twister seeded with
// splitmix64(splitmix64(seed) + index), its normals by the Marsaglia polar
// method over Random::uniform() (only +, *, sqrt and log: the same bits with
// any standard library). The draws, in order: each craft's launch offset
// (craft 0 x, y, z, craft 1 x, ...), then each obstacle's position offset,
// then each obstacle's velocity offset; every number is drawn whatever the
// sigmas (a zero sigma adds nothing). A draw is invalid when the scenario
// fails validate() (coincident craft, a craft that starts inside an obstacle:
// the two radii overlap, ...); it is then redrawn from the stream's next values (the
// whole set again, in the same order), at most kMaxSampleAttempts times.
//
// Throws ScenarioError when s has no [uncertainty], when s itself is invalid,
// for a negative index, or naming the sample when no draw is valid or a
// field cannot be drawn.
Scenario sample_scenario(const Scenario& s, std::int64_t index, std::optional<std::int64_t> seed = std::nullopt);

// The seed of field `field` in sample `index` of an ensemble of `seed`:
// splitmix64(k + 1 + field) with its top bit cleared (a valid
// obstacle_fields seed), where k = splitmix64(splitmix64(seed) + index) is
// the key that also seeds the sample's normals. The field's own seed does
// not enter: every sample's field is a fresh draw.
std::int64_t sample_field_seed(std::int64_t seed, std::int64_t index, std::size_t field);

// Why a scenario is not a valid draw ("" when it is): validate()'s message.
std::string invalid_draw(const Scenario& s);

// The seed of a validation ensemble, independent of the training ensemble of
// `seed`: splitmix64(seed XOR 0x76616c6964617465) with its top bit cleared (a
// valid uncertainty.seed, and a different stream for every seed in practice).
std::int64_t validation_seed(std::int64_t seed);

}  // namespace swarmc
