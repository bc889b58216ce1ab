#include "io/packing_store.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/content_hash.hpp"

namespace ugm {

void write_packing_csv(const std::filesystem::path& file, const Packing& packing) {
  std::string text = "id,d_m,x_m,y_m,z_m\n";
  char line[160];
  for (std::size_t i = 0; i < packing.radius_m.size(); ++i) {
    std::snprintf(line, sizeof line, "%zu,%.17g,%.17g,%.17g,%.17g\n", i + 1, 2.0 * packing.radius_m[i], packing.x_m[i],
                  packing.y_m[i], packing.z_m[i]);
    text += line;
  }
  write_file_atomically(file, text);
}

Packing read_packing_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::invalid_argument(file.string() + ": cannot be read");
  std::string header;
  std::getline(in, header);
  if (!header.empty() && header.back() == '\r') header.pop_back();
  if (header != "id,d_m,x_m,y_m,z_m")
    throw std::invalid_argument(file.string() + ": line 1: header '" + header + "'; expected 'id,d_m,x_m,y_m,z_m'");
  Packing packing;
  std::string line;
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    if (line.empty() || line == "\r") continue;
    std::istringstream row(line);
    std::string cell;
    double values[5];
    for (int c = 0; c < 5; ++c) {
      if (!std::getline(row, cell, ','))
        throw std::invalid_argument(file.string() + ": line " + std::to_string(number) + ": expected 5 columns in '" + line + "'");
      try {
        std::size_t used = 0;
        values[c] = std::stod(cell, &used);
        if (used != cell.size() && cell.substr(used) != "\r") throw std::invalid_argument("trailing text");
      } catch (const std::exception&) {
        throw std::invalid_argument(file.string() + ": line " + std::to_string(number) + ": value '" + cell +
                                    "' is not a number");
      }
    }
    if (!(values[1] > 0.0))
      throw std::invalid_argument(file.string() + ": line " + std::to_string(number) + ": d_m " + cell + " must be positive");
    packing.radius_m.push_back(values[1] / 2.0);
    packing.x_m.push_back(values[2]);
    packing.y_m.push_back(values[3]);
    packing.z_m.push_back(values[4]);
  }
  if (packing.radius_m.empty()) throw std::invalid_argument(file.string() + ": no particles");
  return packing;
}

nlohmann::json specimen_spec_json(const SpecimenSpec& spec) {
  nlohmann::json sizes;
  if (const auto* equal = std::get_if<EqualSpheres>(&spec.sizes)) {
    sizes = {{"kind", "equal"}, {"diameter_m", equal->diameter_m}};
  } else {
    const auto& g = std::get<VolumeGradation>(spec.sizes);
    nlohmann::json table = nlohmann::json::array();
    for (double d : g.breakpoints_m()) table.push_back({d, g.passing_fraction(d)});
    // The breakpoints and a fine sampling pin a gradation down, whatever its representation.
    for (int k = 0; k <= 64; ++k) {
      const double d = g.min_diameter_m() + (g.max_diameter_m() - g.min_diameter_m()) * k / 64.0;
      table.push_back({d, g.passing_fraction(d)});
    }
    sizes = {{"kind", "gradation"}, {"samples", table}};
  }
  nlohmann::json j = {{"generator", generator_version_of(spec.preparation)},
          {"sizes", sizes},
          {"solid_mass_kg", spec.solid_mass_kg},
          {"density_kg_m3", spec.density_kg_m3},
          {"mould_radius_m", spec.mould_radius_m},
          {"target_porosity", spec.target_porosity},
          {"porosity_tolerance", spec.preparation.porosity_tolerance},  // here, not in "preparation": packing-v2's key
          {"packing_seed", spec.packing_seed},
          {"reference_modulus_Pa", spec.reference_modulus_Pa},
          {"friction", spec.friction},
          {"wall_friction", spec.wall_friction},
          {"poisson_ratio", spec.poisson_ratio}};
  // A packing-v2 spec keeps the key it had, so its cached packings stay valid.
  if (!spec.preparation.is_legacy()) j["preparation"] = preparation_json(spec.preparation);
  return j;
}

nlohmann::ordered_json preparation_json(const PreparationSpec& p) {
  nlohmann::ordered_json j = {{"layers", p.layers},
          {"levelling_plate_N", p.levelling_plate_N},
          {"bedding_load_N", p.bedding_load_N},
          {"handover_rms_speed_m_per_s", p.handover_rms_speed_m_per_s}};
  // Absent: the default (tuned; packing-v2's tolerance), so that every packing and run recorded
  // before these fields existed keeps its key.
  if (p.levelling_plate_kPa > 0.0) j["levelling_plate_kPa"] = p.levelling_plate_kPa;
  if (p.fixed_deposition_friction > 0.0) j["fixed_deposition_friction"] = p.fixed_deposition_friction;
  if (p.porosity_tolerance != PreparationSpec::legacy().porosity_tolerance) j["porosity_tolerance"] = p.porosity_tolerance;
  if (p.strike_off_fraction_of_largest_diameter > 0.0) j["strike_off_fraction_of_largest_diameter"] = p.strike_off_fraction_of_largest_diameter;
  if (p.stiffening_steps != PreparationSpec::legacy().stiffening_steps) j["stiffening_steps"] = p.stiffening_steps;
  if (p.settling_drag_per_s > 0.0) j["settling_drag_per_s"] = p.settling_drag_per_s;
  if (p.stiffening_substages != 1) j["stiffening_substages"] = p.stiffening_substages;
  return j;
}

PreparationSpec preparation_from_json(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw std::invalid_argument(where + ": value " + j.dump() + " is not an object");
  PreparationSpec p = PreparationSpec::legacy();  // what an absent field means
  for (const auto& [key, value] : j.items()) {
    if (!value.is_number()) throw std::invalid_argument(where + "." + key + ": value " + value.dump() + " is not a number");
    if (key == "layers" && value.is_number_integer()) p.layers = value.get<int>();
    else if (key == "levelling_plate_N") p.levelling_plate_N = value.get<double>();
    else if (key == "levelling_plate_kPa") p.levelling_plate_kPa = value.get<double>();
    else if (key == "bedding_load_N") p.bedding_load_N = value.get<double>();
    else if (key == "fixed_deposition_friction") p.fixed_deposition_friction = value.get<double>();
    else if (key == "handover_rms_speed_m_per_s") p.handover_rms_speed_m_per_s = value.get<double>();
    else if (key == "porosity_tolerance") p.porosity_tolerance = value.get<double>();
    else if (key == "strike_off_fraction_of_largest_diameter") p.strike_off_fraction_of_largest_diameter = value.get<double>();
    else if (key == "stiffening_steps" && value.is_number_integer()) p.stiffening_steps = value.get<int>();
    else if (key == "settling_drag_per_s") p.settling_drag_per_s = value.get<double>();
    else if (key == "stiffening_substages" && value.is_number_integer()) p.stiffening_substages = value.get<int>();
    else
      throw std::invalid_argument(where + ": unknown or mistyped preparation field '" + key +
                                  "'; expected layers (an integer), levelling_plate_kPa, levelling_plate_N, bedding_load_N, handover_rms_speed_m_per_s, fixed_deposition_friction, porosity_tolerance, strike_off_fraction_of_largest_diameter, stiffening_steps (an integer), settling_drag_per_s, stiffening_substages (an integer)");
  }
  p.validate();
  return p;
}

std::string packing_key(const SpecimenSpec& spec) { return sha256_hex(specimen_spec_json(spec).dump()).substr(0, 24); }

namespace {

// The one way a packing comes out of the cache, fresh or not: positions from the CSV, the rest from
// the JSON beside it.
Packing load_stored(const std::filesystem::path& csv, const std::filesystem::path& meta) {
  std::ifstream in(meta);
  if (!in) throw std::runtime_error("cannot read packing metadata '" + meta.string() + "'");
  const nlohmann::json m = nlohmann::json::parse(in);
  Packing packing = read_packing_csv(csv);
  packing.porosity = m.at("porosity");
  packing.top_m = m.at("top_m");
  packing.deposition_friction = m.at("deposition_friction");
  packing.attempts = m.at("attempts");
  packing.steps = m.at("steps");
  packing.wall_s = m.at("wall_s");
  packing.generator_version = m.at("generator");
  packing.handover_rms_speed_m_per_s = m.value("handover_rms_speed_m_per_s", static_cast<double>(NAN));  // packing-v2 did not record it
  return packing;
}

}  // namespace

CachedPacking obtain_packing(const SpecimenSpec& spec, const std::filesystem::path& cache_dir, const ProgressSink& progress) {
  namespace fs = std::filesystem;
  const std::string key = packing_key(spec);
  const fs::path folder = cache_dir / "packings";
  const fs::path csv = folder / (key + ".csv");
  const fs::path meta = folder / (key + ".json");
  if (fs::exists(csv) && fs::exists(meta)) return {load_stored(csv, meta), true, csv};

  fs::create_directories(folder);
  const Packing made = prepare_packing(spec, progress);
  write_packing_csv(csv, made);
  const nlohmann::json m = {{"generator", made.generator_version},
                            {"porosity", made.porosity},
                            {"top_m", made.top_m},
                            {"deposition_friction", made.deposition_friction},
                            {"attempts", made.attempts},
                            {"steps", made.steps},
                            {"wall_s", made.wall_s},
                            {"handover_rms_speed_m_per_s", made.handover_rms_speed_m_per_s},
                            {"n_particles", made.radius_m.size()},
                            {"spec", specimen_spec_json(spec)}};
  // Metadata last: a packing without it is not in the cache, so an interrupted write is redone.
  write_file_atomically(meta, m.dump(2) + "\n");
  return {load_stored(csv, meta), false, csv};
}

}  // namespace ugm
