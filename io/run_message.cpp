#include "io/run_message.hpp"

#include <stdexcept>

#include "io/packing_store.hpp"

namespace ugm {

namespace {

using json = nlohmann::json;

const json& field(const json& j, const char* name, const char* where) {
  if (!j.is_object() || !j.contains(name)) throw std::invalid_argument(std::string(where) + ": field '" + name + "' is missing");
  return j.at(name);
}

template <class T>
T get(const json& j, const char* name, const char* where) {
  try {
    return field(j, name, where).get<T>();
  } catch (const json::exception& error) {
    throw std::invalid_argument(std::string(where) + ": field '" + name + "': " + error.what());
  }
}

json options_json(const RunOptions& o) {
  return {{"packing_seed", o.packing_seed},
          {"strength_seed", o.strength_seed},
          {"speed_mm_per_s", o.speed_mm_per_s ? json(*o.speed_mm_per_s) : json(nullptr)},
          {"time_step_safety", o.time_step_safety},
          {"record_every_mm", o.record_every_mm},
          {"target_inertial_number", o.target_inertial_number},
          {"cache_dir", o.cache_dir.string()},
          {"threads", o.threads},
          {"preparation", preparation_json(o.preparation)}};
}

RunOptions options_from_json(const json& j) {
  const char* where = "run message options";
  RunOptions o;
  o.packing_seed = get<std::uint64_t>(j, "packing_seed", where);
  o.strength_seed = get<std::uint64_t>(j, "strength_seed", where);
  if (!field(j, "speed_mm_per_s", where).is_null()) o.speed_mm_per_s = get<double>(j, "speed_mm_per_s", where);
  o.time_step_safety = get<double>(j, "time_step_safety", where);
  o.record_every_mm = get<double>(j, "record_every_mm", where);
  o.target_inertial_number = get<double>(j, "target_inertial_number", where);
  o.cache_dir = get<std::string>(j, "cache_dir", where);
  o.threads = get<int>(j, "threads", where);
  o.preparation = preparation_from_json(field(j, "preparation", where), "run message options.preparation");
  return o;
}

// The fields `simulate` and `simulation_key` read, and the ids that name the test in messages.
json test_definition_json(const Experiment& e) {
  return {{"id", e.id},
          {"density_kg_m3", e.density_kg_m3},
          {"mass_g", e.mass_g},
          {"dem_kind", e.dem.kind == DemRepresentation::Kind::equal ? "equal" : "gradation"},
          {"dem_diameter_mm", e.dem.diameter_mm},
          {"target_porosity", e.target_porosity()},
          {"mould_inner_diameter_mm", e.mould_inner_diameter_mm},
          {"mould_height_mm", e.mould_height_mm},
          {"head_diameter_mm", e.head_diameter_mm},
          {"gradation_sieves_mm", e.gradation_sieves_mm},
          {"gradation_passing_percent", e.gradation_passing_percent},
          {"preload_kN", e.preload_kN},
          {"pmax_kN", e.pmax_kN},
          {"rate_mm_per_s", e.rate_mm_per_s},
          {"machine_compliance_mm_per_N", e.machine_compliance_mm_per_N},
          {"sieves_mm", e.sieves_mm}};
}

Experiment test_definition_from_json(const json& j) {
  const char* where = "run message experiment";
  Experiment e;
  e.id = get<std::string>(j, "id", where);
  e.density_kg_m3 = get<double>(j, "density_kg_m3", where);
  e.mass_g = get<double>(j, "mass_g", where);
  const std::string kind = get<std::string>(j, "dem_kind", where);
  if (kind != "equal" && kind != "gradation") throw std::invalid_argument(std::string(where) + ": dem_kind '" + kind + "': expected equal or gradation");
  e.dem.kind = kind == "equal" ? DemRepresentation::Kind::equal : DemRepresentation::Kind::gradation;
  e.dem.diameter_mm = get<double>(j, "dem_diameter_mm", where);
  e.dem.target_porosity = get<double>(j, "target_porosity", where);
  e.mould_inner_diameter_mm = get<double>(j, "mould_inner_diameter_mm", where);
  e.mould_height_mm = get<double>(j, "mould_height_mm", where);
  e.head_diameter_mm = get<double>(j, "head_diameter_mm", where);
  e.gradation_sieves_mm = get<std::vector<double>>(j, "gradation_sieves_mm", where);
  e.gradation_passing_percent = get<std::vector<double>>(j, "gradation_passing_percent", where);
  e.preload_kN = get<double>(j, "preload_kN", where);
  e.pmax_kN = get<double>(j, "pmax_kN", where);
  e.rate_mm_per_s = get<double>(j, "rate_mm_per_s", where);
  e.machine_compliance_mm_per_N = get<double>(j, "machine_compliance_mm_per_N", where);
  e.sieves_mm = get<std::vector<double>>(j, "sieves_mm", where);
  return e;
}

}  // namespace

json simulation_request_json(const Experiment& experiment, const ModelParameters& parameters, const RunOptions& options) {
  return {{"experiment", test_definition_json(experiment)},
          {"parameters", parameters_json(parameters)},
          {"options", options_json(options)},
          {"simulation_key", simulation_key(experiment, parameters, options)}};
}

SimulationRequest simulation_request_from_json(const json& j) {
  const char* where = "run message";
  SimulationRequest r;
  r.experiment = test_definition_from_json(field(j, "experiment", where));
  r.parameters = parameters_from_json(field(j, "parameters", where), "run message parameters");
  r.options = options_from_json(field(j, "options", where));
  r.simulation_key = get<std::string>(j, "simulation_key", where);
  const std::string here = simulation_key(r.experiment, r.parameters, r.options);
  if (here != r.simulation_key)
    throw std::invalid_argument("run message for experiment " + r.experiment.id + ": the test decoded has simulation key " + here +
                                ", not the sender's " + r.simulation_key + " (different ugmcalib builds on the ranks?)");
  return r;
}

json run_result_json(const RunResult& r) {
  const CompressionOutcome& c = r.compression;
  json curve = json::object();
  for (const char* name : {"compression_m", "force_N", "time_s", "inertial_number", "head_speed_m_per_s", "fractured", "unloading"})
    curve[name] = json::array();
  for (const CurvePoint& p : c.curve) {
    curve["compression_m"].push_back(p.compression_m);
    curve["force_N"].push_back(p.force_N);
    curve["time_s"].push_back(p.time_s);
    curve["inertial_number"].push_back(p.inertial_number);
    curve["head_speed_m_per_s"].push_back(p.head_speed_m_per_s);
    curve["fractured"].push_back(p.fractured);
    curve["unloading"].push_back(p.unloading);
  }
  json fractures = json::array();
  for (const FractureRecord& f : r.fractures)
    fractures.push_back({f.particle, f.time_s, f.compression_mm, f.x_mm, f.y_mm, f.z_mm, f.diameter_mm, f.contact, f.normal_force_N,
                         f.critical_force_N});
  return {{"experiment_id", r.experiment_id},
          {"parameters", parameters_json(r.parameters)},
          {"options", options_json(r.options)},
          {"n_particles", r.n_particles},
          {"porosity", r.porosity},
          {"porosity_at_preload", r.porosity_at_preload},
          {"deposition_friction", r.deposition_friction},
          {"packing_from_cache", r.packing_from_cache},
          {"packing_wall_s", r.packing_wall_s},
          {"compression",
           {{"curve", curve},
            {"peak_force_N", c.peak_force_N},
            {"compression_at_peak_m", c.compression_at_peak_m},
            {"max_inertial_number", c.max_inertial_number},
            {"time_step_s", c.time_step_s},
            {"time_step_safety", c.time_step_safety},
            {"critical_time_step_s", c.critical_time_step_s},
            {"steps", c.steps},
            {"preload_head_z_m", c.preload_head_z_m},
            {"head_contacts_at_preload", c.head_contacts_at_preload}}},
          {"fractures", fractures},
          {"n_fractured", r.n_fractured},
          {"bg_percent", r.bg_percent},
          {"sieves_mm", r.sieves_mm},
          {"retained_before_percent", r.retained_before_percent},
          {"retained_after_percent", r.retained_after_percent},
          {"wall_s", r.wall_s},
          {"particle_steps_per_s", r.particle_steps_per_s},
          {"threads", r.threads}};
}

RunResult run_result_from_json(const json& j) {
  const char* where = "run result message";
  RunResult r;
  r.experiment_id = get<std::string>(j, "experiment_id", where);
  r.parameters = parameters_from_json(field(j, "parameters", where), "run result message parameters");
  r.options = options_from_json(field(j, "options", where));
  r.n_particles = get<std::size_t>(j, "n_particles", where);
  r.porosity = get<double>(j, "porosity", where);
  r.porosity_at_preload = get<double>(j, "porosity_at_preload", where);
  r.deposition_friction = get<double>(j, "deposition_friction", where);
  r.packing_from_cache = get<bool>(j, "packing_from_cache", where);
  r.packing_wall_s = get<double>(j, "packing_wall_s", where);
  const json& c = field(j, "compression", where);
  const char* in_c = "run result message compression";
  CompressionOutcome& o = r.compression;
  o.peak_force_N = get<double>(c, "peak_force_N", in_c);
  o.compression_at_peak_m = get<double>(c, "compression_at_peak_m", in_c);
  o.max_inertial_number = get<double>(c, "max_inertial_number", in_c);
  o.time_step_s = get<double>(c, "time_step_s", in_c);
  o.time_step_safety = get<double>(c, "time_step_safety", in_c);
  o.critical_time_step_s = get<double>(c, "critical_time_step_s", in_c);
  o.steps = get<std::uint64_t>(c, "steps", in_c);
  o.preload_head_z_m = get<double>(c, "preload_head_z_m", in_c);
  o.head_contacts_at_preload = get<int>(c, "head_contacts_at_preload", in_c);
  const json& curve = field(c, "curve", in_c);
  const char* in_curve = "run result message curve";
  const auto u = get<std::vector<double>>(curve, "compression_m", in_curve), force = get<std::vector<double>>(curve, "force_N", in_curve),
             t = get<std::vector<double>>(curve, "time_s", in_curve), inertial = get<std::vector<double>>(curve, "inertial_number", in_curve),
             speed = get<std::vector<double>>(curve, "head_speed_m_per_s", in_curve);
  const auto fractured = get<std::vector<int>>(curve, "fractured", in_curve);
  const auto unloading = get<std::vector<bool>>(curve, "unloading", in_curve);
  for (std::size_t n : {force.size(), t.size(), inertial.size(), speed.size(), fractured.size(), unloading.size()})
    if (n != u.size()) throw std::invalid_argument(std::string(in_curve) + ": columns of different lengths");
  for (std::size_t k = 0; k < u.size(); ++k) o.curve.push_back({u[k], force[k], t[k], inertial[k], speed[k], fractured[k], unloading[k]});
  for (const json& f : field(j, "fractures", where)) {
    if (!f.is_array() || f.size() != 10) throw std::invalid_argument(std::string(where) + ": a fracture is not 10 values");
    r.fractures.push_back({f[0].get<std::uint32_t>(), f[1].get<double>(), f[2].get<double>(), f[3].get<double>(), f[4].get<double>(),
                           f[5].get<double>(), f[6].get<double>(), f[7].get<std::string>(), f[8].get<double>(), f[9].get<double>()});
  }
  r.n_fractured = get<std::size_t>(j, "n_fractured", where);
  r.bg_percent = get<double>(j, "bg_percent", where);
  r.sieves_mm = get<std::vector<double>>(j, "sieves_mm", where);
  r.retained_before_percent = get<std::vector<double>>(j, "retained_before_percent", where);
  r.retained_after_percent = get<std::vector<double>>(j, "retained_after_percent", where);
  r.wall_s = get<double>(j, "wall_s", where);
  r.particle_steps_per_s = get<double>(j, "particle_steps_per_s", where);
  r.threads = get<int>(j, "threads", where);
  return r;
}

std::vector<std::uint8_t> to_message(const json& j) { return json::to_cbor(j); }

json from_message(const std::vector<std::uint8_t>& bytes) {
  try {
    return json::from_cbor(bytes);
  } catch (const json::exception& error) {
    throw std::invalid_argument(std::string("a run message is not valid CBOR: ") + error.what());
  }
}

}  // namespace ugm
