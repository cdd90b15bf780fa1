#include "swarmc/scenario/obstacle_keys.hpp"

#include <sstream>

#include "key_builders.hpp"

namespace swarmc {

namespace {
using namespace tomlio;

std::vector<ObstacleKey> make_obstacle_keys() {
  ObstacleKey position = vec3_key<Obstacle>("position", "position at t = 0", "[6.0, 1.0, 2.0]",
                                            [](auto& o) -> auto& { return o.position; }, coordinate());
  position.presence = Presence::Required;
  return {
      std::move(position),
      vec3_key<Obstacle>("velocity", "constant velocity (default static)", "[-0.1, 0.0, 0.0]",
                         [](auto& o) -> auto& { return o.velocity; }, speed()),
      number_key<Obstacle>("C", "repulsion strength", "3.0", [](auto& o) -> auto& { return o.C; },
                           field_parameter()),
      number_key<Obstacle>("L", "repulsion length scale", "0.5", [](auto& o) -> auto& { return o.L; },
                           length_scale()),
      number_key<Obstacle>("radius", "radius, for the clearance observable", "0.75",
                           [](auto& o) -> auto& { return o.radius; }, coordinate(Sign::NonNegative)),
  };
}

// A key whose check also holds `rule(owner)`: "" when it holds, else why not.
template <class Owner, class Rule>
KeyEntry<Owner> also_requiring(KeyEntry<Owner> k, std::string invalid_example, Rule rule) {
  k.invalid_examples.push_back(std::move(invalid_example));
  k.check = [check = std::move(k.check), rule, show_value = k.write](const Owner& o, const std::string& key) {
    if (check) check(o, key);
    const std::string why = rule(o);
    if (why.empty()) return;
    std::ostringstream line;
    show_value(o, line);  // "name = value\n"
    const std::string text = line.str();
    fail(key, text.substr(text.find(" = ") + 3, text.size() - text.find(" = ") - 4), why);
  };
  return k;
}

std::vector<ObstacleFieldKey> make_obstacle_field_keys() {
  using Spec = ObstacleFieldSpec;
  ObstacleFieldKey count = also_requiring(
      integer_key<Spec>("count", "number of particles drawn", "5", [](auto& f) -> auto& { return f.count; }), "-1",
      [](const Spec& f) {
        return f.count < 0 ? "must be at least 0"
               : f.count > kMaxObstacles ? "too many obstacles (at most " + std::to_string(kMaxObstacles) + ")"
                                        : std::string();
      });
  count.invalid_examples.push_back(std::to_string(kMaxObstacles + 1));
  count.presence = Presence::Required;
  auto positive_radius = [](std::string path, std::string help, std::string example, auto field) {
    return number_key<Spec>(std::move(path), std::move(help), std::move(example), field, coordinate(Sign::Positive));
  };
  return {
      std::move(count),
      vec3_key<Spec>("box_min", "lower corner of the box the initial centres are uniform in", "[10.0, -20.0, -20.0]",
                     [](auto& f) -> auto& { return f.box_min; }, coordinate()),
      also_requiring(vec3_key<Spec>("box_max", "upper corner of the box", "[70.0, 20.0, 20.0]",
                                    [](auto& f) -> auto& { return f.box_max; }, coordinate()),
                     "[8.0, 30.0, 30.0]",
                     [](const Spec& f) {
                       return (f.box_max.array() > f.box_min.array()).all()
                                  ? std::string()
                                  : "empty box: must exceed box_min = " + show(f.box_min) + " on every axis";
                     }),
      positive_radius("radius_min", "smallest particle radius", "0.1", [](auto& f) -> auto& { return f.radius_min; }),
      also_requiring(
          positive_radius("radius_max", "largest particle radius", "0.5", [](auto& f) -> auto& { return f.radius_max; }),
          "0.01",
          [](const Spec& f) {
            return f.radius_max >= f.radius_min ? std::string()
                                                : "must be at least radius_min = " + show(f.radius_min);
          }),
      number_key<Spec>("q", "power-law index: n(R) ~ R^-q (1: log-uniform)", "1.0",
                       [](auto& f) -> auto& { return f.q; }, field_parameter()),
      number_key<Spec>("C", "every particle's repulsion strength", "3.0", [](auto& f) -> auto& { return f.C; },
                       field_parameter()),
      number_key<Spec>("L", "every particle's repulsion length scale", "0.5", [](auto& f) -> auto& { return f.L; },
                       length_scale()),
      vec3_key<Spec>("velocity", "mean particle velocity", "[0.5, 0.0, 0.0]",
                     [](auto& f) -> auto& { return f.velocity; }, speed()),
      number_key<Spec>("velocity_sigma", "standard deviation of each velocity component", "0.1",
                       [](auto& f) -> auto& { return f.velocity_sigma; }, NumberDomain{Sign::NonNegative, kMaxSpeed}),
      also_requiring(integer_key<Spec>("seed", "the draw's seed", "7", [](auto& f) -> auto& { return f.seed; }), "-1",
                     [](const Spec& f) { return f.seed < 0 ? "must be at least 0" : ""; }),
  };
}

}  // namespace

const std::vector<ObstacleKey>& obstacle_keys() {
  static const std::vector<ObstacleKey> keys = make_obstacle_keys();
  return keys;
}

const std::vector<ObstacleFieldKey>& obstacle_field_keys() {
  static const std::vector<ObstacleFieldKey> keys = make_obstacle_field_keys();
  return keys;
}

}  // namespace swarmc
