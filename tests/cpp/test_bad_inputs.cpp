// The shared list of invalid scenario texts (tests/data/bad_inputs.json, also
// read by the Python and CLI tests): each is refused with its key and value.
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "swarmc/scenario/scenario.hpp"

TEST_CASE("every shared bad input is refused naming its key and value", "[scenario]") {
  std::ifstream in(SWARMC_BAD_INPUTS_JSON);
  REQUIRE(in);
  const nlohmann::json cases = nlohmann::json::parse(in)["cases"];
  REQUIRE(cases.size() >= 30);
  for (const auto& c : cases) {
    const std::string text = c["text"], fragment = c["fragment"];
    INFO(text);
    std::string error;
    try {
      swarmc::parse_scenario(text, "test.toml");
    } catch (const swarmc::ScenarioError& e) {
      error = e.what();
    }
    REQUIRE(!error.empty());
    CHECK_THAT(error, Catch::Contains(fragment));
  }
}
