#pragma once
// What `ugmcalib report reproduction` measured on one experiment, and the report's four figures
// (gnuplot, each with its CSV and script): curves against bands, Bg against load, Bg scatter
// against m, fractured particles by height and size class.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "calib/paper_findings.hpp"
#include "calib/validation.hpp"

namespace ugm::apps {

std::string fmt(const char* format, double value);  // printf of one number
double mean_of(const std::vector<double>& v);       // mean of the finite values; NaN if none
bool graded(const Experiment& e);                   // a graded (dense) specimen, not equal spheres
std::string family(const Experiment& e);            // "single size" or "dense (graded)"

struct ExperimentFindings {
  const Experiment* experiment = nullptr;
  ExperimentValidation validation;
  std::vector<Packing> packings;
  std::vector<std::vector<BreakagePoint>> histories;
  FractureDistribution fractures;
  double largest_drop_kN = 0.0, exponent = 0.0, inertial_at_onset = 0.0;
  double bg_sim() const { return validation.json["bg_sim_mean_percent"].get<double>(); }
  double bg_meas() const { return validation.json["bg_meas_mean_percent"].get<double>(); }
};

void draw_curves(const std::vector<ExperimentFindings>& found, const std::filesystem::path& dir, const std::string& stem);
void draw_bg_against_load(const std::vector<ExperimentFindings>& found, const std::filesystem::path& dir, const std::string& stem);
void draw_scatter_against_m(const nlohmann::ordered_json& scatter, const std::filesystem::path& dir, const std::string& stem);
void draw_fractures(const std::vector<ExperimentFindings>& found, const std::filesystem::path& dir, const std::string& stem);

}  // namespace ugm::apps
