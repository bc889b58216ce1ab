#include "io/experiment.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <tuple>
#include <sstream>
#include <stdexcept>

#include "io/curve_csv.hpp"
#include "io/input_file.hpp"
#include "core/number_distribution.hpp"
#include "io/safe_file_stem.hpp"
#include "core/volume_gradation.hpp"
#include "core/sieve_analysis.hpp"
#include "core/number_text.hpp"
#include "core/units.hpp"

namespace ugm {

namespace {

std::string brief_json(const nlohmann::json& value) { return brief(value.dump()); }

class FieldReader {
 public:
  explicit FieldReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
    throw std::invalid_argument(file_ + ": field '" + field + "': " + problem);
  }

  const nlohmann::json* find(const nlohmann::json& object, const std::string& key) const {
    if (!object.is_object()) return nullptr;
    const auto it = object.find(key);
    return it == object.end() || it->is_null() ? nullptr : &*it;
  }

  double number(const nlohmann::json& object, const std::string& key, const std::string& path,
                std::optional<double> fallback = std::nullopt, bool positive = true) const {
    const nlohmann::json* v = find(object, key);
    if (!v) {
      if (fallback) return *fallback;
      fail(path, "missing; expected a number");
    }
    if (!v->is_number()) fail(path, "value " + brief_json(*v) + " is not a number");
    const double x = v->get<double>();
    if (positive && !(x > 0.0)) fail(path, "value " + brief_json(*v) + "; expected a positive number");
    return x;
  }

  // A number that must lie in [lower, upper] (with its unit for the message): the bounds of what
  // a laboratory test of this kind can be, so a unit slip or an overflow is refused, not simulated.
  double bounded(const nlohmann::json& object, const std::string& key, const std::string& path, double lower, double upper,
                 const std::string& unit, std::optional<double> fallback = std::nullopt, bool lower_open = true) const {
    const nlohmann::json* v = find(object, key);
    if (!v && fallback) return *fallback;
    const double x = number(object, key, path, std::nullopt, false);
    const bool above_lower = lower_open ? x > lower : x >= lower;
    if (!(above_lower && x <= upper))
      fail(path, "value " + brief_json(*v) + unit + "; expected " + number_text(lower) + (lower_open ? " < " : " <= ") + "value <= " +
                     number_text(upper) + unit);
    return x;
  }

  std::vector<double> numbers(const nlohmann::json& object, const std::string& key, const std::string& path) const {
    const nlohmann::json* v = find(object, key);
    if (!v) return {};
    if (!v->is_array()) fail(path, "value " + brief_json(*v) + " is not an array of numbers");
    std::vector<double> out;
    for (std::size_t i = 0; i < v->size(); ++i) {
      if (!(*v)[i].is_number()) fail(path + "[" + std::to_string(i) + "]", "value " + brief_json((*v)[i]) + " is not a number");
      out.push_back((*v)[i].get<double>());
    }
    return out;
  }

  std::string text(const nlohmann::json& object, const std::string& key, const std::string& path,
                   std::optional<std::string> fallback = std::nullopt) const {
    const nlohmann::json* v = find(object, key);
    if (!v) {
      if (fallback) return *fallback;
      fail(path, "missing; expected a string");
    }
    if (!v->is_string()) fail(path, "value " + brief_json(*v) + " is not a string");
    return v->get<std::string>();
  }

 private:
  std::string file_;
};


// Resolves a curve file named by experiment.json, refusing any path that leaves the folder: an
// experiment is a self-contained folder that can be copied, archived and hashed as one.
std::filesystem::path curve_path_inside(const FieldReader& read, const std::filesystem::path& folder,
                                        const std::string& file, const std::string& field) {
  namespace fs = std::filesystem;
  const fs::path given(file);
  if (given.is_absolute()) read.fail(field, "value \"" + file + "\" is an absolute path; expected a file inside the experiment's folder");
  const fs::path base = fs::weakly_canonical(folder);
  const fs::path resolved = fs::weakly_canonical(folder / given);
  const auto [end, _] = std::mismatch(base.begin(), base.end(), resolved.begin(), resolved.end());
  if (end != base.end() || resolved == base)
    read.fail(field, "value \"" + file + "\" leaves the experiment's folder " + folder.string() + "; expected a file inside it");
  return folder / given;
}

double sum_of(const std::vector<double>& values) { return std::accumulate(values.begin(), values.end(), 0.0); }

double mould_volume_mm3(const Experiment& e) {
  return M_PI / 4.0 * e.mould_inner_diameter_mm * e.mould_inner_diameter_mm * e.mould_height_mm;
}

// A mass the mould cannot hold even at the porosity of a dense random packing is a typing or unit
// error (15 000 g for 1 500 g), and would deposit forever.
void check_mass_fits_mould(const FieldReader& read, const Experiment& e, double mass_g, const std::string& field) {
  const double solid_mm3 = mass_g / (e.density_kg_m3 * 1e-6);  // kg/m3 -> g/mm3 is 1e-6
  const double mould_mm3 = mould_volume_mm3(e);
  const double limit_g = (1.0 - min_specimen_porosity) * mould_mm3 * e.density_kg_m3 * 1e-6;
  if (!(mass_g <= limit_g))
    read.fail(field, "value " + number_text(mass_g) + " g: its solid volume " + number_text(solid_mm3 / 1e3, 4) + " cm3 does not fit the mould (" +
                         number_text(mould_mm3 / 1e3, 4) + " cm3) at a porosity of " + number_text(min_specimen_porosity) +
                         "; expected at most " + number_text(limit_g, 4) + " g at density " + number_text(e.density_kg_m3) + " kg/m3");
}

Repetition read_repetition(const FieldReader& read, const nlohmann::json& r, const std::string& path, const Experiment& e) {
  Repetition rep;
  if (!r.is_object()) read.fail(path, "value " + brief_json(r) + " is not an object");
  rep.raw = r;
  rep.id = read.text(r, "id", path + ".id");
  if (rep.id.empty()) read.fail(path + ".id", "value \"\"; expected a name for the repetition");
  if (read.find(r, "specimen_mass_g")) {
    rep.specimen_mass_g = read.number(r, "specimen_mass_g", path + ".specimen_mass_g");
    check_mass_fits_mould(read, e, *rep.specimen_mass_g, path + ".specimen_mass_g");
  }
  if (read.find(r, "initial_porosity")) {
    const double n = read.number(r, "initial_porosity", path + ".initial_porosity");
    if (!(n < 1.0)) read.fail(path + ".initial_porosity", "value " + number_text(n) + "; expected 0 < porosity < 1");
    rep.initial_porosity = n;
  }

  if (const auto* curve = read.find(r, "curve")) {
    const std::string file = read.text(*curve, "file", path + ".curve.file");
    const std::string kind = read.text(*curve, "displacement", path + ".curve.displacement", std::string("compression"));
    if (kind == "piston") rep.displacement_kind = DisplacementKind::piston;
    else if (kind != "compression")
      read.fail(path + ".curve.displacement", "value \"" + kind + "\"; expected \"piston\" or \"compression\"");
    rep.curve_file = curve_path_inside(read, e.folder, file, path + ".curve.file");
    CurveSamples samples = read_curve_csv(rep.curve_file);
    const double compliance_m_per_N = units::mm_to_m(e.machine_compliance_mm_per_N);
    rep.force_N = std::move(samples.force_N);
    rep.compression_m = std::move(samples.displacement_m);
    if (rep.displacement_kind == DisplacementKind::piston)
      for (std::size_t k = 0; k < rep.compression_m.size(); ++k) rep.compression_m[k] -= rep.force_N[k] * compliance_m_per_N;
  }

  rep.sieve_before_g = read.numbers(r, "sieve_before_g", path + ".sieve_before_g");
  rep.sieve_after_g = read.numbers(r, "sieve_after_g", path + ".sieve_after_g");
  if (read.find(r, "pan_before_g")) rep.pan_before_g = read.number(r, "pan_before_g", path + ".pan_before_g", std::nullopt, false);
  if (read.find(r, "pan_after_g")) rep.pan_after_g = read.number(r, "pan_after_g", path + ".pan_after_g", std::nullopt, false);
  const double mass_g = rep.specimen_mass_g.value_or(e.mass_g);
  const std::string mass_field = rep.specimen_mass_g ? path + ".specimen_mass_g" : std::string("specimen.mass_g");
  for (const auto& [masses, pan, name] : {std::tuple{&rep.sieve_before_g, rep.pan_before_g, "sieve_before_g"},
                                          std::tuple{&rep.sieve_after_g, rep.pan_after_g, "sieve_after_g"}}) {
    const std::string field = path + "." + name;
    if (masses->empty()) continue;
    if (masses->size() != e.sieves_mm.size())
      read.fail(field, std::to_string(masses->size()) + " masses for " + std::to_string(e.sieves_mm.size()) +
                           " sieves in sieves_mm; expected one mass per sieve, same order");
    for (std::size_t k = 0; k < masses->size(); ++k)
      if ((*masses)[k] < 0.0) read.fail(field + "[" + std::to_string(k) + "]", "value " + number_text((*masses)[k]) + " g; expected a mass >= 0");
    if (pan < 0.0) read.fail(path + (name == std::string("sieve_before_g") ? ".pan_before_g" : ".pan_after_g"), "value " + number_text(pan) + " g; expected a mass >= 0");
    const double total = sum_of(*masses) + pan;
    if (std::abs(total - mass_g) > 0.01 * mass_g)
      read.fail(field, "masses sum to " + number_text(total) + " g (pan included); expected the specimen mass " +
                           number_text(mass_g) + " g (" + mass_field + ") within 1 %");
  }
  if (rep.sieve_before_g.empty() != rep.sieve_after_g.empty())
    read.fail(path + (rep.sieve_before_g.empty() ? ".sieve_before_g" : ".sieve_after_g"),
              "missing while the other sieve array is given; expected both, or neither with bg_percent");

  if (!rep.sieve_before_g.empty()) {
    auto percent_with_pan_first = [](const std::vector<double>& masses, double pan) {
      std::vector<double> percent{pan};
      percent.insert(percent.end(), masses.begin(), masses.end());
      const double total = sum_of(percent);
      for (double& x : percent) x = 100.0 * x / total;
      return percent;
    };
    rep.bg_percent = breakage_index_percent(percent_with_pan_first(rep.sieve_before_g, rep.pan_before_g),
                                            percent_with_pan_first(rep.sieve_after_g, rep.pan_after_g));
  } else if (read.find(r, "bg_percent")) {
    const double bg = read.number(r, "bg_percent", path + ".bg_percent", std::nullopt, false);
    if (bg < 0.0 || bg > 100.0) read.fail(path + ".bg_percent", "value " + number_text(bg) + "; expected 0 <= Bg <= 100 %");
    rep.bg_percent = bg;
  }
  return rep;
}

void check_gradation(const FieldReader& read, const Experiment& e) {
  for (std::size_t i = 0; i < e.gradation_sieves_mm.size(); ++i) {
    const double d = e.gradation_sieves_mm[i];
    if (!(d > 0.0 && d <= max_sieve_mm) || (i > 0 && !(d > e.gradation_sieves_mm[i - 1])))
      read.fail("gradation.sieves_mm[" + std::to_string(i) + "]", "value " + number_text(d) + " mm; expected openings in (0, " +
                                                                    number_text(max_sieve_mm) + "] mm, strictly increasing");
  }
  for (std::size_t i = 0; i < e.gradation_passing_percent.size(); ++i) {
    const double q = e.gradation_passing_percent[i];
    if (!(q >= 0.0 && q <= 100.0))
      read.fail("gradation.passing_percent[" + std::to_string(i) + "]", "value " + number_text(q) + "; expected 0 <= passing <= 100 %");
    if (i > 0 && q < e.gradation_passing_percent[i - 1])
      read.fail("gradation.passing_percent[" + std::to_string(i) + "]",
                "value " + number_text(q) + " after " + number_text(e.gradation_passing_percent[i - 1]) +
                    "; passing percentages must not decrease");
  }
}

// The DEM's particle count, bounded so that no finite mass and size ask for more memory or time
// than a run on one machine can give (the paper's dense specimen has about 15 000).
void check_particle_count(const FieldReader& read, const Experiment& e) {
  const double solid_m3 = units::g_to_kg(e.mass_g) / e.density_kg_m3;
  double count = 0.0;
  std::string source;
  if (e.dem.kind == DemRepresentation::Kind::equal) {
    const double d = units::mm_to_m(e.dem.diameter_mm);
    count = solid_m3 / (M_PI / 6.0 * d * d * d);
    source = "specimen.dem.diameter_mm " + number_text(e.dem.diameter_mm) + " mm";
  } else {
    std::vector<double> sieves_m, passing;
    for (double x : e.gradation_sieves_mm) sieves_m.push_back(units::mm_to_m(x));
    for (double q : e.gradation_passing_percent) passing.push_back(q / 100.0);
    try {
      count = static_cast<double>(particle_count_for_solid_volume(NumberDistribution(VolumeGradation::sieve_table(sieves_m, passing)), solid_m3));
    } catch (const std::invalid_argument& error) {
      read.fail("gradation", std::string("cannot be drawn as DEM sizes (specimen.dem.kind \"gradation\"): ") + error.what() +
                                 "; expected 0 % passing at the finest sieve and 100 % at the coarsest");
    }
    source = "the gradation";
  }
  if (!(count <= static_cast<double>(max_dem_particles)))
    read.fail("specimen.mass_g", "value " + number_text(e.mass_g) + " g with " + source + " makes about " + number_text(std::round(count)) +
                                     " particles; expected at most " + std::to_string(max_dem_particles));
}

}  // namespace

double Repetition::peak_force_N() const { return force_N.empty() ? 0.0 : *std::max_element(force_N.begin(), force_N.end()); }

double Repetition::compression_at_peak_m() const {
  if (force_N.empty()) return 0.0;
  return compression_m[static_cast<std::size_t>(std::max_element(force_N.begin(), force_N.end()) - force_N.begin())];
}

double Experiment::target_porosity() const {
  if (dem.target_porosity) return *dem.target_porosity;
  double sum = 0.0;
  int count = 0;
  for (const auto& r : repetitions)
    if (r.initial_porosity) sum += *r.initial_porosity, ++count;
  if (count > 0) return sum / count;
  constexpr double paper_equal_spheres = 0.49, paper_graded = 0.44;  // the paper's DEM specimens
  return dem.kind == DemRepresentation::Kind::equal ? paper_equal_spheres : paper_graded;
}

std::filesystem::path find_experiment_folder(const std::string& id_or_path, const std::filesystem::path& root) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (fs::is_directory(id_or_path, error)) return id_or_path;
  const fs::path folder = root / id_or_path;
  if (fs::is_directory(folder, error)) return folder;
  std::string known;
  if (fs::is_directory(root, error))
    for (const auto& entry : fs::directory_iterator(root, error))
      if (fs::exists(entry.path() / "experiment.json", error)) known += (known.empty() ? "" : ", ") + entry.path().filename().string();
  throw std::invalid_argument("unknown experiment '" + brief(id_or_path) + "': no folder '" + brief(id_or_path) + "' or '" +
                              brief(folder.string()) + "'" + (known.empty() ? "" : "; known: " + known));
}

Experiment load_experiment(const std::string& id_or_path, const std::filesystem::path& root) {
  Experiment e;
  e.folder = find_experiment_folder(id_or_path, root);
  e.definition_file = e.folder / "experiment.json";
  const std::string file = e.definition_file.string();
  std::ifstream in = open_regular_file(e.definition_file, "the experiment's definition, experiment.json");
  try {
    e.raw = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& error) {  // parse errors, and numbers beyond a double (1e400)
    throw std::invalid_argument(file + ": not valid JSON (" + brief(error.what()) + ")");
  }
  const FieldReader read(file);
  const nlohmann::json& j = e.raw;
  if (!j.is_object()) read.fail("(top level)", "expected a JSON object");
  e.id = read.text(j, "id", "id");
  if (!is_safe_file_stem(e.id))
    read.fail("id", "value \"" + brief(e.id) + "\" cannot name the files made from it; expected " + safe_file_stem_rule);
  e.description = read.text(j, "description", "description", std::string());
  if (const auto* provenance = read.find(j, "provenance")) e.provenance_kind = read.text(*provenance, "kind", "provenance.kind", std::string("unknown"));
  if (const auto* material = read.find(j, "material"))
    e.density_kg_m3 = read.bounded(*material, "density_kg_m3", "material.density_kg_m3", min_density_kg_m3, max_density_kg_m3, " kg/m3", 2650.0);

  if (const auto* mould = read.find(j, "mould")) {
    e.mould_inner_diameter_mm = read.bounded(*mould, "inner_diameter_mm", "mould.inner_diameter_mm", 0.0, max_mould_size_mm, " mm", 100.0);
    e.mould_height_mm = read.bounded(*mould, "height_mm", "mould.height_mm", 0.0, max_mould_size_mm, " mm", 205.0);
    e.head_diameter_mm = read.bounded(*mould, "head_diameter_mm", "mould.head_diameter_mm", 0.0, max_mould_size_mm, " mm",
                                      e.mould_inner_diameter_mm - 0.28);
    if (!(e.head_diameter_mm <= e.mould_inner_diameter_mm))
      read.fail("mould.head_diameter_mm", "value " + number_text(e.head_diameter_mm) + " mm is wider than the mould (inner_diameter_mm " +
                                              number_text(e.mould_inner_diameter_mm) + " mm); expected a head that fits inside it");
  }
  const nlohmann::json* specimen = read.find(j, "specimen");
  if (!specimen) read.fail("specimen", "missing; expected an object with mass_g");
  e.mass_g = read.number(*specimen, "mass_g", "specimen.mass_g");
  check_mass_fits_mould(read, e, e.mass_g, "specimen.mass_g");
  if (const auto* dem = read.find(*specimen, "dem")) {
    const std::string kind = read.text(*dem, "kind", "specimen.dem.kind", std::string("gradation"));
    if (kind == "equal") {
      e.dem.kind = DemRepresentation::Kind::equal;
      e.dem.diameter_mm = read.bounded(*dem, "diameter_mm", "specimen.dem.diameter_mm", 0.0, 0.5 * e.mould_inner_diameter_mm,
                                       " mm (half the mould's inner diameter)");
    } else if (kind != "gradation") {
      read.fail("specimen.dem.kind", "value \"" + brief(kind) + "\"; expected \"equal\" or \"gradation\"");
    }
    if (read.find(*dem, "target_porosity")) {
      const double target = read.number(*dem, "target_porosity", "specimen.dem.target_porosity");
      if (!(target > 0.2 && target < 0.8)) read.fail("specimen.dem.target_porosity", "value " + number_text(target) + "; expected 0.2 < porosity < 0.8");
      e.dem.target_porosity = target;
    }
  }
  const nlohmann::json* gradation = read.find(j, "gradation");
  if (!gradation) read.fail("gradation", "missing; expected sieves_mm and passing_percent");
  e.gradation_sieves_mm = read.numbers(*gradation, "sieves_mm", "gradation.sieves_mm");
  e.gradation_passing_percent = read.numbers(*gradation, "passing_percent", "gradation.passing_percent");
  if (e.gradation_sieves_mm.size() != e.gradation_passing_percent.size())
    read.fail("gradation.passing_percent", std::to_string(e.gradation_passing_percent.size()) + " values for " +
                                               std::to_string(e.gradation_sieves_mm.size()) + " sieves in gradation.sieves_mm");
  check_gradation(read, e);
  check_particle_count(read, e);

  const nlohmann::json* test = read.find(j, "test");
  if (!test) read.fail("test", "missing; expected an object with pmax_kN");
  e.preload_kN = read.bounded(*test, "preload_kN", "test.preload_kN", 0.0, max_test_force_kN, " kN", 1.0);
  e.pmax_kN = read.bounded(*test, "pmax_kN", "test.pmax_kN", 0.0, max_test_force_kN, " kN");
  if (!(e.pmax_kN > e.preload_kN))
    read.fail("test.pmax_kN", "value " + number_text(e.pmax_kN) + " kN; expected more than the preload " +
                                   number_text(e.preload_kN) + " kN");
  e.rate_mm_per_s = read.bounded(*test, "rate_mm_per_s", "test.rate_mm_per_s", 0.0, max_rate_mm_per_s, " mm/s", 1.0);
  e.machine_compliance_mm_per_N = read.number(*test, "machine_compliance_mm_per_N", "test.machine_compliance_mm_per_N", 8.22e-6, false);
  if (!(e.machine_compliance_mm_per_N >= 0.0))
    read.fail("test.machine_compliance_mm_per_N", "value " + number_text(e.machine_compliance_mm_per_N) +
                                                      " mm/N; expected a compliance >= 0 (the machine yields under load, it does not push back)");
  if (e.machine_compliance_mm_per_N > compliance_warning_mm_per_N)
    e.warnings.push_back(file + ": field 'test.machine_compliance_mm_per_N': value " + number_text(e.machine_compliance_mm_per_N) +
                         " mm/N is above " + number_text(compliance_warning_mm_per_N) + " mm/N (" +
                         number_text(e.machine_compliance_mm_per_N * units::kN_to_N(e.pmax_kN)) +
                         " mm of machine deflection at Pmax); check the unit (the paper's machine: 8.22e-6 mm/N)");

  e.sieves_mm = read.numbers(j, "sieves_mm", "sieves_mm");
  if (e.sieves_mm.empty()) e.sieves_mm = {0.063, 0.125, 0.25, 0.5, 1, 2, 4, 8, 11.2, 16, 22.4};
  for (std::size_t i = 0; i < e.sieves_mm.size(); ++i)
    if (!(e.sieves_mm[i] > 0.0 && e.sieves_mm[i] <= max_sieve_mm) || (i > 0 && !(e.sieves_mm[i] > e.sieves_mm[i - 1])))
      read.fail("sieves_mm[" + std::to_string(i) + "]", "value " + number_text(e.sieves_mm[i]) + " mm; expected openings in (0, " +
                                                          number_text(max_sieve_mm) + "] mm, strictly increasing");
  if (const auto* reps = read.find(j, "repetitions")) {
    if (!reps->is_array()) read.fail("repetitions", "value " + brief_json(*reps) + " is not an array");
    for (std::size_t i = 0; i < reps->size(); ++i) {
      const std::string path = "repetitions[" + std::to_string(i) + "]";
      Repetition rep = read_repetition(read, (*reps)[i], path, e);
      // Statistics count each repetition once: a second entry with the same id or the same curve
      // file would be the same specimen counted twice.
      for (std::size_t k = 0; k < e.repetitions.size(); ++k) {
        const Repetition& other = e.repetitions[k];
        if (other.id == rep.id)
          read.fail(path + ".id", "value \"" + brief(rep.id) + "\" is also the id of repetitions[" + std::to_string(k) + "]; expected unique ids");
        std::error_code error;
        if (rep.has_curve() && other.has_curve() && std::filesystem::equivalent(rep.curve_file, other.curve_file, error))
          read.fail(path + ".curve.file", "value \"" + brief(rep.curve_file.filename().string()) + "\" is also the curve of repetitions[" +
                                              std::to_string(k) + "]; expected one curve file per repetition");
      }
      e.repetitions.push_back(std::move(rep));
    }
  }
  return e;
}

}  // namespace ugm
