#include "calib/joint_objective.hpp"

#include <stdexcept>

#include "calib/instrument_reading.hpp"
#include "core/model_registry.hpp"

namespace ugm {

MemoKey memo_key(const ModelParameters& p) {
  MemoKey key;
  for (ModelRole role : all_model_roles) key.first.push_back(p.variant_of(role));
  for (const auto& d : p.declarations()) key.second.push_back(p.value(d.name));
  key.second.push_back(p.breakage ? 1.0 : 0.0);
  return key;
}

MemoKey instrument_key(const ModelParameters& p) {
  MemoKey key;
  key.first.push_back(p.instrument);
  for (const auto& [name, value] : p.values_of(ModelRole::instrument)) key.second.push_back(value);
  return key;
}

JointObjective::JointObjective(RunPlace database, const std::vector<Experiment>& experiments, const ObjectiveSpec& objective,
                               const ModelParameters& reading, int seeds, RunOptions run, int parallel_seeds)
    : database_(std::move(database)), experiments_(experiments), objective_(objective), seeds_(seeds), run_(std::move(run)),
      parallel_seeds_(parallel_seeds), reading_(reading) {
  for (const Experiment& e : experiments_) targets_.push_back(measured_targets(as_read_by(e, reading), objective_, static_cast<std::size_t>(seeds_)));
}

const JointObjective::Point& JointObjective::evaluate(const ModelParameters& p, const std::function<void(const SeedRuns&)>& landed,
                                                      bool pool_seed_scatter) {
  const MemoKey key = memo_key(p);
  if (auto it = memo_.find(key); it != memo_.end()) return it->second;
  const bool joint = experiments_.size() > 1;
  Point out;
  // Every experiment's seeds through one queue: a joint point waits for its slowest run once.
  std::vector<SeedRuns> all = simulate_seed_pairs(database_, experiments_, p, fit_seed_pairs(seeds_), run_, parallel_seeds_);
  if (pool_seed_scatter) {
    pooled_with_.clear();
    reread_targets_.clear();  // read again, pooled with these seeds
    for (std::size_t e = 0; e < experiments_.size(); ++e) {
      pool_with_seed_scatter(targets_[e], objective_, all[e].runs);
      pooled_with_.push_back(all[e].runs);
    }
  }
  const std::vector<MeasuredTargets>& targets = targets_at(p);
  for (std::size_t e = 0; e < experiments_.size(); ++e) {
    SeedRuns& runs = all[e];
    if (landed) landed(runs);
    const Residuals part = residuals(targets[e], objective_, runs.runs);
    for (std::size_t k = 0; k < part.values.size(); ++k) {
      out.residuals.values.push_back(part.values[k]);
      out.residuals.names.push_back(joint ? experiments_[e].id + ": " + part.names[k] : part.names[k]);
      out.residuals.repetitions.push_back(part.repetitions[k]);
    }
    out.runs.push_back(std::move(runs));
  }
  return memo_.emplace(key, std::move(out)).first->second;
}

const std::vector<MeasuredTargets>& JointObjective::targets_at(const ModelParameters& p) {
  const MemoKey key = instrument_key(p);
  if (key == instrument_key(reading_)) return targets_;
  if (auto it = reread_targets_.find(key); it != reread_targets_.end()) return it->second;
  std::vector<MeasuredTargets> read;
  for (std::size_t e = 0; e < experiments_.size(); ++e) {
    read.push_back(measured_targets(as_read_by(experiments_[e], p), objective_, static_cast<std::size_t>(seeds_)));
    if (!pooled_with_.empty()) pool_with_seed_scatter(read.back(), objective_, pooled_with_[e]);
  }
  return reread_targets_.emplace(key, std::move(read)).first->second;
}

JointObjective::PairedDifference JointObjective::difference_over_completed_pairs(const ModelParameters& a, const ModelParameters& b,
                                                                                 const std::function<void(const SeedRuns&)>& landed) {
  PairedDifference out;
  const std::vector<SeedPair> pairs = fit_seed_pairs(seeds_);
  for (std::size_t e = 0; e < experiments_.size(); ++e) {
    std::vector<RunResult> at_a, at_b;
    std::string first_failure;
    for (const SeedPair& pair : pairs) {
      try {
        SeedRuns ra = simulate_seed_pairs(database_, experiments_[e], a, {pair}, run_, parallel_seeds_);
        if (landed) landed(ra);
        SeedRuns rb = simulate_seed_pairs(database_, experiments_[e], b, {pair}, run_, parallel_seeds_);
        if (landed) landed(rb);
        at_a.push_back(std::move(ra.runs.front()));
        at_b.push_back(std::move(rb.runs.front()));
      } catch (const std::runtime_error& failed) {  // recorded as failed in the database
        const std::string why = experiments_[e].id + ", seed pair (" + std::to_string(pair.packing) + ", " + std::to_string(pair.strength) + "): " + failed.what();
        if (first_failure.empty()) first_failure = why;
        out.dropped.push_back(why);
      }
    }
    if (at_a.size() < 2)
      throw std::runtime_error(std::to_string(at_a.size()) + " of " + std::to_string(pairs.size()) + " seed pairs ran at both points (" + first_failure + ")");
    const Residuals ahead = residuals(targets_at(a)[e], objective_, at_a), behind = residuals(targets_at(b)[e], objective_, at_b);
    for (std::size_t k = 0; k < ahead.values.size(); ++k) out.values.push_back(ahead.values[k] - behind.values[k]);
  }
  return out;
}

}  // namespace ugm
