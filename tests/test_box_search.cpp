// The optimiser every fit shares, on functions whose minimum is known: it finds it, spends no
// more than it is given, keeps the start when nothing beats it, and names an unknown algorithm.

#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>

#include "calib/box_search.hpp"

namespace {

double bowl(const std::vector<double>& x) { return std::pow(x[0] - 0.3, 2) + 2.0 * std::pow(x[1] - 0.7, 2); }

}  // namespace

TEST_CASE("box search: each local algorithm finds a bowl's minimum inside the unit box", "[fit][optimiser]") {
  for (const char* algorithm : {"bobyqa", "sbplx", "cobyla", "neldermead"}) {
    ugm::BoxSearchOptions options;
    options.algorithm = algorithm;
    options.max_evals = 400;
    options.xtol_rel = 1e-6;
    const std::vector<double> start{0.9, 0.1};
    const auto r = ugm::minimise_in_unit_box([](const std::vector<double>& x, const std::string&) { return bowl(x); }, start, bowl(start), options);
    INFO(algorithm << ": " << r.best_x[0] << ", " << r.best_x[1] << " after " << r.evaluations);
    CHECK(r.best_x[0] == Approx(0.3).margin(1e-3));
    CHECK(r.best_x[1] == Approx(0.7).margin(1e-3));
    CHECK(r.best_value == Approx(bowl(r.best_x)));
    CHECK(r.evaluations <= 400);
  }
}

TEST_CASE("box search: a minimum on the bound, a budget kept, the global stage first, the start kept", "[fit][optimiser]") {
  // The minimum (x = 1.4) lies outside the box: the search ends on its edge.
  auto slope = [](const std::vector<double>& x, const std::string&) { return std::pow(x[0] - 1.4, 2); };
  ugm::BoxSearchOptions options;
  options.max_evals = 60;
  const auto edge = ugm::minimise_in_unit_box(slope, {0.2}, slope({0.2}, ""), options);
  CHECK(edge.best_x[0] == Approx(1.0).margin(1e-6));

  int global = 0, local = 0;
  options.global = true;
  options.max_evals = 20;
  const auto staged = ugm::minimise_in_unit_box(
      [&](const std::vector<double>& x, const std::string& stage) {
        (stage == "global" ? global : local) += 1;
        return bowl(x);
      },
      {0.5, 0.5}, bowl({0.5, 0.5}), options);
  CHECK(global == 10);  // half the evaluations
  CHECK(global + local == staged.evaluations);
  CHECK(staged.evaluations <= 20);

  options.global = false;
  options.max_evals = 0;
  const auto none = ugm::minimise_in_unit_box([](const std::vector<double>& x, const std::string&) { return bowl(x); }, {0.5, 0.5}, 7.0, options);
  CHECK(none.evaluations == 0);
  CHECK(none.best_x == std::vector<double>{0.5, 0.5});
  CHECK(none.best_value == 7.0);

  options.algorithm = "newton";
  CHECK_THROWS_WITH(options.validate(), Catch::Contains("--algorithm 'newton'") && Catch::Contains("bobyqa"));
}

TEST_CASE("box search: the objective's own error comes out as it was, not as NLopt's generic failure", "[fit][optimiser]") {
  for (const char* algorithm : {"bobyqa", "sbplx"}) {
    ugm::BoxSearchOptions options;
    options.algorithm = algorithm;
    options.max_evals = 50;
    int calls = 0;
    auto failing = [&](const std::vector<double>& x, const std::string&) {
      if (++calls == 4) throw std::runtime_error("run 42 recorded as failed: not quasi-static");
      return bowl(x);
    };
    const std::vector<double> start{0.9, 0.1};
    CHECK_THROWS_WITH(ugm::minimise_in_unit_box(failing, start, bowl(start), options), "run 42 recorded as failed: not quasi-static");
  }
}

