// The optimisers' random numbers: a 64-bit Mersenne twister with
// distributions written out here, so that a seed gives the same stream with
// any standard library (std::uniform_real_distribution is implementation-defined).
#pragma once

#include <cstdint>
#include <locale>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

namespace swarmc {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  // Uniform on [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform integer in [0, n), n >= 1, without modulo bias.
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    std::uint64_t r;
    do r = engine_(); while (r >= limit);
    return r % n;
  }
  bool bernoulli(double p) { return uniform() < p; }

  // The engine's state as the standard's text (space-separated decimal
  // integers, specified exactly, so portable between libraries).
  std::string state() const {
    std::ostringstream out;
    out.imbue(std::locale::classic());
    out << engine_;
    return out.str();
  }
  // Throws std::invalid_argument unless `text` is a whole state() text.
  void set_state(const std::string& text) {
    std::istringstream in(text);
    in.imbue(std::locale::classic());
    std::mt19937_64 engine;
    in >> engine;
    if (in.fail() || !(in >> std::ws).eof()) throw std::invalid_argument("not a random engine state");
    engine_ = engine;
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace swarmc
