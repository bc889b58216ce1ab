// The screening statistic of the discrepancy analysis against closed forms and against its own
// promise: chi-square with one degree of freedom when the base model made the data (the false
// alarm rate at 5 % is 5 %), power when the candidate did, nothing where a refit of the base
// parameters would absorb the candidate; Holm's adjustment on a textbook example.

#include <catch2/catch.hpp>

#include <random>

#include "calib/score_test.hpp"

TEST_CASE("score test: closed forms without and with base parameters to project out", "[diagnosis][score]") {
  Eigen::VectorXd s(3), r(3);
  s << 1.0, 0.0, 0.0;
  r << 3.0, 0.0, 0.0;
  const ugm::ScoreTest alone = ugm::score_test(r, Eigen::MatrixXd(3, 0), s);
  CHECK(alone.statistic == Approx(9.0));
  CHECK(alone.p_value == Approx(0.0026998).epsilon(1e-4));
  CHECK(alone.step == Approx(-3.0));  // the simulation reads 3 too high: lower the parameter by 3
  CHECK(alone.step_stderr == Approx(1.0));
  CHECK(alone.absorbed_share == 0.0);

  // One base parameter moving residuals 1 and 2 alike: half of s is absorbed, s_perp = (0.5, -0.5, 0).
  Eigen::MatrixXd J(3, 1);
  J << 1.0, 1.0, 0.0;
  r << 1.0, -1.0, 0.0;
  const ugm::ScoreTest projected = ugm::score_test(r, J, s);
  CHECK(projected.information == Approx(0.5));
  CHECK(projected.absorbed_share == Approx(0.5));
  CHECK(projected.statistic == Approx(2.0));  // (s_perp . r)^2 / |s_perp|^2 = 1 / 0.5
  r << 0.0, 0.0, 5.0;                         // a misfit the candidate cannot produce
  CHECK(ugm::score_test(r, J, s).statistic == Approx(0.0).margin(1e-12));

  // A candidate that is a base parameter by another name scores nothing, whatever the misfit.
  Eigen::MatrixXd same(3, 2);
  same << 1.0, 0.0, 0.0, 1.0, 0.0, 0.0;
  r << 4.0, 4.0, 4.0;
  const ugm::ScoreTest absorbed = ugm::score_test(r, same, s);
  CHECK(absorbed.statistic == 0.0);
  CHECK(absorbed.p_value == 1.0);
  CHECK(absorbed.absorbed_share == Approx(1.0));

  CHECK_THROWS_WITH(ugm::score_test(Eigen::VectorXd(4), J, s), Catch::Contains("expected the same count"));
}

TEST_CASE("score test: 5 % false alarms when the base model made the data, power when the candidate did", "[diagnosis][score]") {
  std::mt19937_64 rng(20261217);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int m = 12, p = 3, draws = 4000;
  Eigen::MatrixXd J(m, p);
  Eigen::VectorXd s(m);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < p; ++j) J(i, j) = normal(rng);
    s(i) = normal(rng);
  }
  // At a fit the residuals are the noise with its part in the span of J removed.
  const Eigen::MatrixXd residual_maker = Eigen::MatrixXd::Identity(m, m) - J * (J.transpose() * J).inverse() * J.transpose();
  const double information = ugm::score_test(Eigen::VectorXd::Zero(m), J, s).information;
  REQUIRE(information > 0.0);
  const double effect = 4.0 / std::sqrt(information);  // 4 standard errors of the one-step estimate
  int false_alarms = 0, found = 0;
  for (int d = 0; d < draws; ++d) {
    Eigen::VectorXd noise(m);
    for (int i = 0; i < m; ++i) noise(i) = normal(rng);
    if (ugm::score_test(residual_maker * noise, J, s).p_value < 0.05) ++false_alarms;
    if (ugm::score_test(residual_maker * (noise + effect * s), J, s).p_value < 0.05) ++found;
  }
  INFO("false alarms " << false_alarms << " of " << draws << ", found " << found);
  // Binomial(4000, 0.05): mean 200, sd 13.8; within 3 sd.
  CHECK(false_alarms >= 159);
  CHECK(false_alarms <= 241);
  // A shift of 4 standard errors is found with probability P(|N(4, 1)| > 1.96) = 0.979.
  CHECK(found >= int(0.96 * draws));
}

TEST_CASE("Holm's adjustment: step-down, monotone, capped at 1, in the order given", "[diagnosis][score]") {
  const std::vector<double> adjusted = ugm::holm_adjusted({0.01, 0.04, 0.03});
  // sorted 0.01, 0.03, 0.04 times 3, 2, 1: 0.03, 0.06, 0.04 -> monotone 0.03, 0.06, 0.06
  CHECK(adjusted[0] == Approx(0.03));
  CHECK(adjusted[1] == Approx(0.06));
  CHECK(adjusted[2] == Approx(0.06));
  const std::vector<double> capped = ugm::holm_adjusted({0.5, 0.9});
  CHECK(capped[0] == 1.0);
  CHECK(capped[1] == 1.0);
  CHECK(ugm::holm_adjusted({}).empty());
}
