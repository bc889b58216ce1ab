#include "core/experiment.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <tuple>
#include <sstream>
#include <stdexcept>

#include "core/curve_csv.hpp"
#include "core/sieve_analysis.hpp"
#include "core/number_text.hpp"
#include "core/units.hpp"

namespace ugm {

namespace {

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
    if (!v->is_number()) fail(path, "value " + v->dump() + " is not a number");
    const double x = v->get<double>();
    if (positive && !(x > 0.0)) fail(path, "value " + v->dump() + "; expected a positive number");
    return x;
  }

  std::vector<double> numbers(const nlohmann::json& object, const std::string& key, const std::string& path) const {
    const nlohmann::json* v = find(object, key);
    if (!v) return {};
    if (!v->is_array()) fail(path, "value " + v->dump() + " is not an array of numbers");
    std::vector<double> out;
    for (std::size_t i = 0; i < v->size(); ++i) {
      if (!(*v)[i].is_number()) fail(path + "[" + std::to_string(i) + "]", "value " + (*v)[i].dump() + " is not a number");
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
    if (!v->is_string()) fail(path, "value " + v->dump() + " is not a string");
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

Repetition read_repetition(const FieldReader& read, const nlohmann::json& r, const std::string& path, const Experiment& e) {
  Repetition rep;
  if (!r.is_object()) read.fail(path, "value " + r.dump() + " is not an object");
  rep.raw = r;
  rep.id = read.text(r, "id", path + ".id");
  if (read.find(r, "specimen_mass_g")) rep.specimen_mass_g = read.number(r, "specimen_mass_g", path + ".specimen_mass_g");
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

Experiment load_experiment(const std::string& id_or_path, const std::filesystem::path& root) {
  namespace fs = std::filesystem;
  fs::path folder = id_or_path;
  if (!fs::is_directory(folder)) {
    folder = root / id_or_path;
    if (!fs::is_directory(folder)) {
      std::string known;
      if (fs::is_directory(root))
        for (const auto& entry : fs::directory_iterator(root))
          if (fs::exists(entry.path() / "experiment.json")) known += (known.empty() ? "" : ", ") + entry.path().filename().string();
      throw std::invalid_argument("unknown experiment '" + id_or_path + "': no folder '" + id_or_path + "' or '" +
                                  folder.string() + "'" + (known.empty() ? "" : "; known: " + known));
    }
  }
  Experiment e;
  e.folder = folder;
  e.definition_file = folder / "experiment.json";
  const std::string file = e.definition_file.string();
  std::ifstream in(e.definition_file);
  if (!in) throw std::invalid_argument(file + ": cannot be read");
  try {
    e.raw = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& error) {
    throw std::invalid_argument(file + ": not valid JSON (" + error.what() + ")");
  }
  const FieldReader read(file);
  const nlohmann::json& j = e.raw;
  if (!j.is_object()) read.fail("(top level)", "expected a JSON object");
  e.id = read.text(j, "id", "id");
  e.description = read.text(j, "description", "description", std::string());
  if (const auto* provenance = read.find(j, "provenance")) e.provenance_kind = read.text(*provenance, "kind", "provenance.kind", std::string("unknown"));
  if (const auto* material = read.find(j, "material")) e.density_kg_m3 = read.number(*material, "density_kg_m3", "material.density_kg_m3", 2650.0);

  const nlohmann::json* specimen = read.find(j, "specimen");
  if (!specimen) read.fail("specimen", "missing; expected an object with mass_g");
  e.mass_g = read.number(*specimen, "mass_g", "specimen.mass_g");
  if (const auto* dem = read.find(*specimen, "dem")) {
    const std::string kind = read.text(*dem, "kind", "specimen.dem.kind", std::string("gradation"));
    if (kind == "equal") {
      e.dem.kind = DemRepresentation::Kind::equal;
      e.dem.diameter_mm = read.number(*dem, "diameter_mm", "specimen.dem.diameter_mm");
    } else if (kind != "gradation") {
      read.fail("specimen.dem.kind", "value \"" + kind + "\"; expected \"equal\" or \"gradation\"");
    }
    if (read.find(*dem, "target_porosity")) {
      const double target = read.number(*dem, "target_porosity", "specimen.dem.target_porosity");
      if (!(target > 0.2 && target < 0.8)) read.fail("specimen.dem.target_porosity", "value " + number_text(target) + "; expected 0.2 < porosity < 0.8");
      e.dem.target_porosity = target;
    }
  }
  if (const auto* mould = read.find(j, "mould")) {
    e.mould_inner_diameter_mm = read.number(*mould, "inner_diameter_mm", "mould.inner_diameter_mm", 100.0);
    e.mould_height_mm = read.number(*mould, "height_mm", "mould.height_mm", 205.0);
    e.head_diameter_mm = read.number(*mould, "head_diameter_mm", "mould.head_diameter_mm", e.mould_inner_diameter_mm - 0.28);
  }
  const nlohmann::json* gradation = read.find(j, "gradation");
  if (!gradation) read.fail("gradation", "missing; expected sieves_mm and passing_percent");
  e.gradation_sieves_mm = read.numbers(*gradation, "sieves_mm", "gradation.sieves_mm");
  e.gradation_passing_percent = read.numbers(*gradation, "passing_percent", "gradation.passing_percent");
  if (e.gradation_sieves_mm.size() != e.gradation_passing_percent.size())
    read.fail("gradation.passing_percent", std::to_string(e.gradation_passing_percent.size()) + " values for " +
                                               std::to_string(e.gradation_sieves_mm.size()) + " sieves in gradation.sieves_mm");
  for (std::size_t i = 1; i < e.gradation_passing_percent.size(); ++i)
    if (e.gradation_passing_percent[i] < e.gradation_passing_percent[i - 1])
      read.fail("gradation.passing_percent[" + std::to_string(i) + "]",
                "value " + number_text(e.gradation_passing_percent[i]) + " after " +
                    number_text(e.gradation_passing_percent[i - 1]) + "; passing percentages must not decrease");

  const nlohmann::json* test = read.find(j, "test");
  if (!test) read.fail("test", "missing; expected an object with pmax_kN");
  e.preload_kN = read.number(*test, "preload_kN", "test.preload_kN", 1.0);
  e.pmax_kN = read.number(*test, "pmax_kN", "test.pmax_kN");
  if (!(e.pmax_kN > e.preload_kN))
    read.fail("test.pmax_kN", "value " + number_text(e.pmax_kN) + " kN; expected more than the preload " +
                                   number_text(e.preload_kN) + " kN");
  e.rate_mm_per_s = read.number(*test, "rate_mm_per_s", "test.rate_mm_per_s", 1.0);
  e.machine_compliance_mm_per_N = read.number(*test, "machine_compliance_mm_per_N", "test.machine_compliance_mm_per_N", 8.22e-6, false);

  e.sieves_mm = read.numbers(j, "sieves_mm", "sieves_mm");
  if (e.sieves_mm.empty()) e.sieves_mm = {0.063, 0.125, 0.25, 0.5, 1, 2, 4, 8, 11.2, 16, 22.4};
  for (std::size_t i = 0; i < e.sieves_mm.size(); ++i)
    if (!(e.sieves_mm[i] > 0.0) || (i > 0 && !(e.sieves_mm[i] > e.sieves_mm[i - 1])))
      read.fail("sieves_mm[" + std::to_string(i) + "]", "value " + number_text(e.sieves_mm[i]) +
                                                          "; expected positive openings in increasing order");
  if (const auto* reps = read.find(j, "repetitions")) {
    if (!reps->is_array()) read.fail("repetitions", "value " + reps->dump() + " is not an array");
    for (std::size_t i = 0; i < reps->size(); ++i)
      e.repetitions.push_back(read_repetition(read, (*reps)[i], "repetitions[" + std::to_string(i) + "]", e));
  }
  return e;
}

}  // namespace ugm
