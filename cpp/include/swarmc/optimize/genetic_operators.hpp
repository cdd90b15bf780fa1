// The genetic operators the GAs share (as pagmo2's utils/genetic_operators):
// the paper's binary coding with single-point crossover and bit-flip
// mutation, the real-coded SBX and polynomial mutation, and the
// equal-fitness test. Every random number comes from the caller's Random, so
// a seed fixes the operators' results.
#pragma once

#include <cstdint>
#include <vector>

#include "swarmc/optimize/optimizer.hpp"
#include "swarmc/base/random.hpp"

namespace swarmc {

using Chromosome = std::vector<std::uint8_t>;  // one 0/1 entry per bit, gene by gene, MSB first

// The binary coding of a search space with `bits` bits per parameter.
struct BinaryCoding {
  const SearchSpace* space;
  int bits;
  // Gene k in [0, 2^B - 1] maps linearly onto [lower, upper].
  std::vector<double> decode(const Chromosome& c) const;
  // The nearest chromosome to x (x clamped to the bounds).
  Chromosome encode(const std::vector<double>& x) const;
  std::size_t length() const { return space->dimension() * static_cast<std::size_t>(bits); }
};

// Single-point crossover: a random cut in [1, L-1], prefixes swapped.
void single_point_crossover(const Chromosome& p1, const Chromosome& p2, Random& rng, Chromosome& c1, Chromosome& c2);
// Flips each bit with probability rate.
void bit_flip_mutation(Chromosome& c, double rate, Random& rng);

// Simulated binary crossover (Deb & Agrawal 1995) of two parents in the unit
// box, each coordinate crossed with probability 1/2; children stay in [0, 1].
void sbx_crossover(const std::vector<double>& p1, const std::vector<double>& p2, double eta, Random& rng,
                   std::vector<double>& c1, std::vector<double>& c2);
// Polynomial mutation (Deb & Goyal 1996) in the unit box, each coordinate with probability rate.
void polynomial_mutation(std::vector<double>& u, double rate, double eta, Random& rng);

// True when every member is feasible and (max - min) of the fitness <= tol |mean|.
bool equally_fit(const std::vector<Candidate>& population, double tolerance);

}  // namespace swarmc
