#pragma once
// A run farm for tests: simulates its tasks in this process, except those `fails` picks, which it
// records as failed as a real failure is recorded (a `running` row, then `failed`), their error
// thrown after the others landed, as RunFarm promises.

#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "calib/recorded_simulation.hpp"
#include "calib/run_database.hpp"
#include "calib/run_farm.hpp"

namespace ugm::test {

class FailingFarm : public ugm::RunFarm {
 public:
  explicit FailingFarm(std::function<bool(const ugm::FarmTask&)> fails) : fails_(std::move(fails)) {}

  std::vector<ugm::RecordedRun> simulate(ugm::RunDatabase& db, const std::vector<ugm::FarmTask>& tasks,
                                         const std::function<void(std::size_t, const ugm::RecordedRun&)>& landed) override {
    std::vector<ugm::RecordedRun> out(tasks.size());
    std::string error;
    for (std::size_t j = 0; j < tasks.size(); ++j) {
      const ugm::FarmTask& t = tasks[j];
      if (fails_(t)) {
        const std::string key = ugm::simulation_key(*t.experiment, *t.parameters, t.options);
        db.fail_run(db.begin_run(*t.experiment, *t.parameters, t.options, key, 1), "made to fail by the test");
        error = "made to fail by the test";
        continue;
      }
      out[j] = ugm::simulate_recorded(db, *t.experiment, *t.parameters, t.options);
      if (landed) landed(j, out[j]);
    }
    if (!error.empty()) throw std::runtime_error(error);
    return out;
  }

 private:
  std::function<bool(const ugm::FarmTask&)> fails_;
};

}  // namespace ugm::test
