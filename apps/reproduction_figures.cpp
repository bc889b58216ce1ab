#include "apps/reproduction_figures.hpp"

#include <gsl/gsl_statistics_double.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "apps/gnuplot_figure.hpp"

namespace ugm::apps {

std::string fmt(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

double mean_of(const std::vector<double>& v) {
  std::vector<double> finite;
  for (double x : v)
    if (std::isfinite(x)) finite.push_back(x);
  return finite.empty() ? NAN : gsl_stats_mean(finite.data(), 1, finite.size());
}

bool graded(const Experiment& e) { return e.dem.kind == DemRepresentation::Kind::gradation; }
std::string family(const Experiment& e) { return graded(e) ? "dense (graded)" : "single size"; }

void draw_curves(const std::vector<ExperimentFindings>& found, const std::filesystem::path& dir, const std::string& stem) {
  GnuplotFigure f{stem + "_curves", "experiment,compression_mm,measured_mean_kN,measured_min_kN,measured_max_kN,simulated_mean_kN\n", ""};
  char row[200];
  for (const auto& x : found) {
    const CurveComparison& c = x.validation.curve;
    for (std::size_t k = 0; k < c.compression_mm.size(); ++k) {
      std::snprintf(row, sizeof row, "%s,%.4f,%.4f,%.4f,%.4f,%.4f\n", x.experiment->id.c_str(), c.compression_mm[k], c.measured_mean_kN[k],
                    c.measured_min_kN[k], c.measured_max_kN[k], c.simulated_mean_kN[k]);
      f.csv += row;
    }
  }
  const std::size_t columns = found.size() > 1 ? 2 : 1, rows = (found.size() + columns - 1) / columns;
  f.script_body = "set terminal pngcairo size " + std::to_string(560 * columns) + "," + std::to_string(420 * rows) +
                  " font 'Sans,10'\nset output " + gnuplot_string(f.name + ".png") + "\nset multiplot layout " + std::to_string(rows) + "," +
                  std::to_string(columns) + "\nset xlabel 'compression u_z (mm)'\nset ylabel 'P_z (kN)'\nset key left top\n";
  for (const auto& x : found) {
    const std::string id = x.experiment->id, is = "(strcol(1) eq " + gnuplot_string(id) + " ? ";
    f.script_body += "set title " + gnuplot_string(id + ": rms error " + fmt("%.0f", x.validation.json["curve_error_rms_percent"].get<double>()) + " %, " +
                     std::to_string(x.validation.runs.size()) + " seeds") + " noenhanced\n" + "plot " + gnuplot_string(f.name + ".csv") + " using 2:" + is +
                     "$4 : NaN):" + is + "$5 : NaN) with filledcurves fs transparent solid 0.25 lc rgb '#808080' title 'measured min-max', \\\n"
                     "  '' using 2:" + is + "$3 : NaN) with lines lw 2 lc rgb 'black' title 'measured mean', \\\n"
                     "  '' using 2:" + is + "$6 : NaN) with lines lw 2 dt 2 lc rgb '#c03030' title 'simulated mean'\n";
  }
  f.script_body += "unset multiplot\n";
  draw(f, dir);
}

void draw_bg_against_load(const std::vector<ExperimentFindings>& found, const std::filesystem::path& dir, const std::string& stem) {
  GnuplotFigure f{stem + "_bg_load", "series,family,force_kN,bg_percent,bg_min_percent,bg_max_percent\n", ""};
  char row[200];
  std::map<std::string, const ExperimentFindings*> highest;  // per family: the experiment loaded the most
  for (const auto& x : found) {
    const std::string fam = family(*x.experiment);
    const auto& j = x.validation.json;
    std::snprintf(row, sizeof row, "measured,%s,%.3f,%.4f,%.4f,%.4f\n", fam.c_str(), x.experiment->pmax_kN, j["bg_meas_mean_percent"].get<double>(),
                  j["bg_meas_min_percent"].get<double>(), j["bg_meas_max_percent"].get<double>());
    f.csv += row;
    std::snprintf(row, sizeof row, "simulated,%s,%.3f,%.4f,%.4f,%.4f\n", fam.c_str(), x.experiment->pmax_kN, j["bg_sim_mean_percent"].get<double>(),
                  j["bg_sim_min_percent"].get<double>(), j["bg_sim_max_percent"].get<double>());
    f.csv += row;
    if (!highest.count(fam) || highest[fam]->experiment->pmax_kN < x.experiment->pmax_kN) highest[fam] = &x;
  }
  for (const auto& [fam, x] : highest) {
    f.csv += "\n";
    const int steps = 100;
    for (int k = 0; k <= steps; ++k) {
      const double p = x->experiment->pmax_kN * k / steps;
      std::vector<double> bg;
      for (const auto& h : x->histories) bg.push_back(bg_at_load(h, p));
      std::snprintf(row, sizeof row, "history,%s,%.3f,%.4f,,\n", fam.c_str(), p, mean_of(bg));
      f.csv += row;
    }
  }
  f.script_body = "set title 'Bg against the load: measured and simulated tests at their Pmax, and the Bg reached during the most loaded test' "
                  "noenhanced font 'Sans,9'\nset xlabel 'load P (kN)'\nset ylabel 'Bg (%)'\nset key left top\nset xrange [0:*]\nset offsets 0, 1, 0, 0\nplot ";
  int k = 0;
  const char* colours[] = {"#1f5fa0", "#c03030", "#308030", "#806020"};
  for (const auto& [fam, x] : highest) {
    const std::string c = colours[k % 4], is = "(strcol(2) eq " + gnuplot_string(fam) + " && strcol(1) eq ";
    f.script_body += std::string(k ? ", \\\n  " : "") + gnuplot_string(f.name + ".csv") + " using 3:" + is + "'measured' ? $4 : NaN):5:6 with yerrorbars pt 7 ps 1.4 lc rgb '" +
                     c + "' title " + gnuplot_string(fam + " measured (mean, min-max)") + ", \\\n  '' using 3:" + is +
                     "'simulated' ? $4 : NaN):5:6 with yerrorbars pt 4 ps 1.6 lc rgb '" + c + "' title " + gnuplot_string(fam +
                     " simulated (seeds)") + ", \\\n  '' using 3:" + is + "'history' ? $4 : NaN) with lines lw 1.5 dt 2 lc rgb '" + c + "' title " +
                     gnuplot_string(fam + " Bg reached during " + x->experiment->id) + " noenhanced";
    ++k;
  }
  f.script_body += "\n";
  draw(f, dir);
}

void draw_scatter_against_m(const nlohmann::ordered_json& scatter, const std::filesystem::path& dir, const std::string& stem) {
  GnuplotFigure f{stem + "_bg_scatter_m", "m,bg_percent,kind\n", ""};
  char row[120];
  for (const auto& level : scatter["by_m"]) {
    for (const auto& bg : level["bg_values_percent"]) {
      std::snprintf(row, sizeof row, "%.3f,%.4f,seed\n", level["m"].get<double>(), bg.get<double>());
      f.csv += row;
    }
    std::snprintf(row, sizeof row, "%.3f,%.4f,sd\n", level["m"].get<double>(), level["bg_percent"]["sd"].get<double>());
    f.csv += row;
  }
  f.script_body = "set title " + gnuplot_string("Seed scatter of Bg against the Weibull modulus m (" + scatter["experiment"].get<std::string>() + ", " +
                  std::to_string(scatter["seeds"].get<int>()) + " strength seeds each)") + " noenhanced\nset xlabel 'm'\nset ylabel 'Bg (%)'\n"
                  "set y2label 'sd of Bg (percentage points)'\nset y2tics\nset ytics nomirror\nset key right top\nset offsets 0.3, 0.3, 0, 0\n"
                  "plot " + gnuplot_string(f.name + ".csv") + " using 1:(strcol(3) eq 'seed' ? $2 : NaN) with points pt 7 ps 1.2 lc rgb '#1f5fa0' title 'Bg of each seed', \\\n"
                  "  '' using 1:(strcol(3) eq 'sd' ? $2 : NaN) axes x1y2 with linespoints pt 5 ps 1.5 lw 2 lc rgb '#c03030' title 'sd (right axis)'\n";
  draw(f, dir);
}

void draw_fractures(const std::vector<ExperimentFindings>& found, const std::filesystem::path& dir, const std::string& stem) {
  GnuplotFigure f{stem + "_fractures", "kind,experiment,bin,lower,value_percent,specimen_percent\n", ""};
  char row[200];
  for (const auto& x : found) {
    const FractureDistribution& d = x.fractures;
    for (std::size_t b = 0; b < d.height_share_percent.size(); ++b) {
      std::snprintf(row, sizeof row, "height,%s,%zu,%.2f,%.3f,\n", x.experiment->id.c_str(), b, 0.1 * (b + 0.5), d.height_share_percent[b]);
      f.csv += row;
    }
    for (std::size_t c = 0; c < d.fractured_volume_share_percent.size(); ++c) {
      std::snprintf(row, sizeof row, "size,%s,%zu,%.3f,%.3f,%.3f\n", x.experiment->id.c_str(), c, d.class_lower_mm[c], d.fractured_volume_share_percent[c],
                    d.specimen_volume_share_percent[c]);
      f.csv += row;
    }
  }
  f.script_body = "set terminal pngcairo size 1200,480 font 'Sans,10'\nset output " + gnuplot_string(f.name + ".png") + "\nset multiplot layout 1,2\n"
                  "set title 'Fractured particles by height' noenhanced\nset xlabel 'share of the fractured particles (%)'\n"
                  "set ylabel 'relative height z / H (0: plate, 1: head)'\nset yrange [0:1]\nset key right bottom\nplot ";
  for (std::size_t k = 0; k < found.size(); ++k)
    f.script_body += std::string(k ? ", " : "") + gnuplot_string(f.name + ".csv") + " using (strcol(1) eq 'height' && strcol(2) eq " +
                     gnuplot_string(found[k].experiment->id) + " ? $5 : NaN):4 with linespoints lw 2 pt 7 title " + gnuplot_string(found[k].experiment->id) + " noenhanced";
  f.script_body += "\nset title 'Fractured volume by size class (graded experiments; dashed: share of the specimen)' noenhanced font 'Sans,9'\n"
                   "set xlabel 'size class: retained on sieve (mm)'\nset ylabel 'share of the volume (%)'\nset autoscale y\nset logscale x 2\n"
                   "set key left top\nplot ";
  bool any = false;
  for (const auto& x : found) {
    if (!graded(*x.experiment)) continue;
    const std::string is = "(strcol(1) eq 'size' && strcol(2) eq " + gnuplot_string(x.experiment->id) + " && $4 > 0 ? ";
    f.script_body += std::string(any ? ", " : "") + gnuplot_string(f.name + ".csv") + " using 4:" + is + "$5 : NaN) with linespoints lw 2 pt 7 title " +
                     gnuplot_string(x.experiment->id + " fractured") + " noenhanced";
    if (!any) f.script_body += ", '' using 4:" + is + "$6 : NaN) with linespoints lw 1 dt 2 pt 4 lc rgb 'black' title " + gnuplot_string("specimen (" + x.experiment->id + ")") + " noenhanced";
    any = true;
  }
  if (!any)
    for (std::size_t k = 0; k < found.size(); ++k)
      f.script_body += std::string(k ? ", " : "") + gnuplot_string(f.name + ".csv") + " using 4:(strcol(1) eq 'size' && strcol(2) eq " + gnuplot_string(found[k].experiment->id) +
                       " && $4 > 0 ? $5 : NaN) with linespoints lw 2 pt 7 title " + gnuplot_string(found[k].experiment->id) + " noenhanced";
  f.script_body += "\nunset multiplot\n";
  draw(f, dir);
}

}  // namespace ugm::apps
