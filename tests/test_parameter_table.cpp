// The parameter table the registry owns: every flag, fit name, bound, JSON key and database value
// derives from it, and the base model's simulation key is what it always was.

#include <catch2/catch.hpp>

#include <set>

#include "calib/calibration.hpp"
#include "core/model_parameters.hpp"
#include "core/model_registry.hpp"

TEST_CASE("every declared parameter is consistent: default and search bounds physical, flag from its name", "[registry][parameters]") {
  const ugm::ModelRegistry& registry = ugm::builtin_model_registry();
  std::set<std::string> names;
  for (const ugm::ParameterDeclaration& d : registry.all_parameters()) {
    INFO(d.name);
    CHECK(names.insert(d.name).second);
    CHECK(d.physical.contains(d.default_value));
    CHECK(d.physical.contains(d.search_lower));
    CHECK(d.physical.contains(d.search_upper));
    CHECK(d.search_lower < d.search_upper);
    CHECK(d.search_lower <= d.default_value);
    CHECK(d.default_value <= d.search_upper);
    CHECK(d.option_flag().rfind("--", 0) == 0);
    CHECK(d.option_flag().find('_') == std::string::npos);
    CHECK_FALSE(d.meaning.empty());
    CHECK(registry.find_parameter(d.name) != nullptr);
    const ugm::Bounds b = ugm::default_bounds(d.name);
    CHECK(b.lower == d.search_lower);
    CHECK(b.upper == d.search_upper);
  }
  CHECK(registry.find_parameter("sigma_w_MPa")->option_flag() == "--sigma-w-MPa");
  CHECK(registry.find_parameter("E")->name == "E_GPa");
  CHECK(registry.find_parameter("Cw")->name == "cw");
  CHECK(registry.find_parameter("youngs") == nullptr);
}

TEST_CASE("the base model's parameters serialise as they always did, so recorded runs keep their keys", "[registry][parameters]") {
  const ugm::ModelParameters base;
  // Written out once, by hand: the key of every run recorded before the table existed hashes this.
  CHECK(parameters_json(base).dump() ==
        R"({"E_GPa":45.0,"sigma_w_MPa":300.0,"cw":0.3,"m":3.87,"mu":0.7,"mu_wall":0.7,"nu":0.15,)"
        R"("weakening":"stiffness-reduction","fragments":"next-smaller-sieve"})");
  ugm::ModelParameters stage1 = base;
  stage1.breakage = false;
  CHECK(parameters_json(stage1).dump().find(R"("breakage":false)") != std::string::npos);
  CHECK(parameters_json(base.canonical()) == parameters_json(base));

  // The table's defaults are the paper's Table 3.
  CHECK(base.value("E_GPa") == 45.0);
  CHECK(base.value("sigma_w_MPa") == 300.0);
  CHECK(base.value("cw") == 0.3);
  CHECK(base.value("m") == 3.87);
}

TEST_CASE("parameters are set and read by name or alias, and refused by name", "[registry][parameters]") {
  ugm::ModelParameters p;
  p.set("E", 50.0);
  p.set("Cw", 0.5);
  CHECK(p.value("E_GPa") == 50.0);
  CHECK(p.value("cw") == 0.5);
  CHECK_THROWS_WITH(p.set("youngs", 1.0), Catch::Contains("unknown parameter 'youngs'") && Catch::Contains("E_GPa"));
  CHECK_THROWS_WITH(p.value("youngs"), Catch::Contains("unknown parameter 'youngs'"));

  p.set("cw", 1.5);
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("cw = 1.5") && Catch::Contains("0 < Cw <= 1"));
  p.set("cw", 0.5);
  p.set("nu", 0.5);
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("nu = 0.5") && Catch::Contains("0 <= nu < 0.5"));
  p.set("nu", 0.2);
  CHECK_NOTHROW(p.validate());

  const ugm::ModelParameters back = ugm::parameters_from_json(parameters_json(p), "test");
  CHECK(parameters_json(back) == parameters_json(p));
  CHECK_THROWS_WITH(ugm::parameters_from_json(nlohmann::json{{"E", 50.0}}, "file.json"),
                    Catch::Contains("file.json") && Catch::Contains("unknown model parameter 'E'"));
  CHECK_THROWS_WITH(ugm::parameters_from_json(nlohmann::json{{"cw", "high"}}, "file.json"), Catch::Contains("file.json.cw"));

  ugm::ModelParameters unknown_variant;
  unknown_variant.weakening = "size-dependent-typo";
  CHECK_THROWS_WITH(unknown_variant.validate(), Catch::Contains("size-dependent-typo") && Catch::Contains("known: stiffness-reduction"));
}

TEST_CASE("the base model's parameters are the contact law's and each role's base variant's", "[registry][parameters]") {
  const ugm::ModelRegistry& registry = ugm::builtin_model_registry();
  const ugm::ModelParameters base;
  std::vector<std::string> names;
  for (const auto& d : base.declarations()) {
    names.push_back(d.name);
    CHECK(registry.is_base_parameter(d.name));
  }
  CHECK(names == std::vector<std::string>{"E_GPa", "sigma_w_MPa", "cw", "m", "mu", "mu_wall", "nu"});
  CHECK_THAT(registry.declared_by("cw"), Catch::StartsWith("weakening stiffness-reduction"));  // and the variants that share it
  CHECK(registry.declared_by("mu") == "the contact law");
}
