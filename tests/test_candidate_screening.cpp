// The screening's candidates and their points (calib/candidate_screening.hpp): which candidates a
// fit has, that a variant at its base value is the base model's point, and that points of different
// variants with equal values are kept apart. (A planted repeated fracture screened on the 16 kN
// mini was tested here until 2026-12-23: it ranked first, LM 4.39, but was never flagged. The
// planted-effect test of `diagnose` in test_diagnosis.cpp, at 24 kN, now carries its checks.)

#include <catch2/catch.hpp>

#include <algorithm>
#include <set>

#include "calib/candidate_screening.hpp"
#include "calib/synthetic_lab.hpp"
#include "tests/test_paths.hpp"

namespace fs = std::filesystem;

TEST_CASE("the builtin candidates: each variant's own parameter, the instrument's and the unfitted wall friction", "[diagnosis][screening]") {
  const ugm::ModelParameters base;
  const std::vector<ugm::Candidate> all = ugm::builtin_candidates(base, {"E_GPa", "sigma_w_MPa", "cw"});
  std::vector<std::string> names;
  for (const ugm::Candidate& c : all) names.push_back(c.parameter);
  for (const char* expected : {"alpha", "beta", "max_fractures", "next_sieve_share", "mu_wall", "compliance_error_mm_per_kN", "seating_offset_mm"})
    CHECK(std::find(names.begin(), names.end(), expected) != names.end());
  for (const ugm::Candidate& c : all) {
    CHECK(c.step > 0.0);
    CHECK(c.parameter != "cw");  // a fitted, shared parameter is no candidate
  }
  // An instrument candidate re-reads the record: no simulated point of its own.
  const std::vector<ugm::ModelParameters> points = ugm::screening_points(base, {"E_GPa"}, all);
  std::size_t simulated = 0;
  for (const ugm::Candidate& c : all)
    if (ugm::is_simulated_candidate(c)) simulated += 2;
  CHECK(simulated == 2 * 4);  // alpha, beta, max_fractures, mu_wall; not the instrument nor the fragment rule
  CHECK(points.size() == 1 + 2 + simulated);
  // A one-sided candidate whose second point is its base value (max_fractures 1) takes it from the
  // fit's own runs: a point fewer to simulate.
  std::set<ugm::MemoKey> distinct;
  for (const ugm::ModelParameters& p : points) distinct.insert(ugm::memo_key(p));
  CHECK(distinct.size() == points.size() - 1);
  // Two variants whose own parameters hold equal values are different points.
  ugm::ModelParameters alpha_half = base, beta_half = base;
  for (const ugm::Candidate& c : all) {
    if (c.parameter == "alpha") (alpha_half = ugm::with_candidate_variant(base, c)).set("alpha", 0.5);
    if (c.parameter == "beta") (beta_half = ugm::with_candidate_variant(base, c)).set("beta", 0.5);
  }
  CHECK(ugm::memo_key(alpha_half) != ugm::memo_key(beta_half));
  const auto with_mu_wall_fitted = ugm::builtin_candidates(base, {"E_GPa", "mu_wall"});
  CHECK(std::none_of(with_mu_wall_fitted.begin(), with_mu_wall_fitted.end(), [](const ugm::Candidate& c) { return c.parameter == "mu_wall"; }));
}

