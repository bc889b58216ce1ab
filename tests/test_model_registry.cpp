// One registry names the model variants; the base model is first in each role.

#include <catch2/catch.hpp>

#include "core/model_registry.hpp"

TEST_CASE("the built-in registry lists and builds the base variants", "[registry]") {
  const ugm::ModelRegistry registry = ugm::builtin_model_registry();
  REQUIRE_FALSE(registry.weakenings().empty());
  REQUIRE_FALSE(registry.fragment_models().empty());
  CHECK(registry.weakenings().front().name == "stiffness-reduction");
  CHECK(registry.fragment_models().front().name == "next-smaller-sieve");

  const auto weakening = registry.make_weakening("stiffness-reduction", {{"cw", 0.5}});
  CHECK(weakening->parameters().at("cw") == 0.5);
  const auto outcome = weakening->after_fracture({45e9, 45e9, 1, 13e-3});
  CHECK(outcome.modulus_Pa == Approx(22.5e9));
  CHECK_FALSE(outcome.may_fracture_again);
  // The reduction is of the initial modulus (eq. 17), not compounding.
  CHECK(weakening->after_fracture({45e9, 10e9, 2, 13e-3}).modulus_Pa == Approx(22.5e9));

  CHECK(registry.make_weakening("stiffness-reduction", {})->parameters().at("cw") == 0.3);
  CHECK(registry.make_fragment_model("next-smaller-sieve", {})->name() == "next-smaller-sieve");
}

TEST_CASE("unknown variants and parameters are refused by name", "[registry]") {
  const ugm::ModelRegistry registry = ugm::builtin_model_registry();
  CHECK_THROWS_WITH(registry.make_weakening("no-such-weakening", {}),
                    Catch::Contains("no-such-weakening") && Catch::Contains("known: stiffness-reduction"));
  CHECK_THROWS_WITH(registry.make_weakening("stiffness-reduction", {{"Cw", 0.3}}),
                    Catch::Contains("'Cw'") && Catch::Contains("expected cw"));
  CHECK_THROWS_WITH(registry.make_weakening("stiffness-reduction", {{"cw", 1.5}}), Catch::Contains("1.5"));
  CHECK_THROWS_WITH(registry.make_fragment_model("next-smaller-sieve", {{"share", 0.7}}),
                    Catch::Contains("no parameters"));
}

TEST_CASE("a variant name cannot be registered twice", "[registry]") {
  ugm::ModelRegistry registry = ugm::builtin_model_registry();
  CHECK_THROWS(registry.add_weakening({"stiffness-reduction", "again", {}}, nullptr));
}
