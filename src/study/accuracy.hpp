// pancake study accuracy (SPEC §1): what each approximation's accuracy costs in run time.
//
// For each knob (time step, buoyancy evaluator and table resolution, the paper's four-variable
// table for comparison, rotation scheme, face-to-face contact treatment) the study runs the
// reference problems of study/problems.hpp with one setting at a time, the other knobs at
// their defaults, and records the error against a tight reference and the wall time.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace pancake::study {

struct Measurement {
  std::string knob;           // "time step", "buoyancy", "rotation", "face"
  std::string problem;        // the reference problem
  std::string setting;        // the knob's value, e.g. "dt = Tc/50"
  std::string label;          // the same, short, for the plots
  double error = 0.0;         // dimensionless, see measure
  std::string measure;        // what error is
  double wall_seconds = 0.0;  // of the stepping (per call for the evaluator problem)
  std::uint64_t steps = 0;
  bool is_default = false;    // the setting pancake uses today
};

// a reference against itself at half its step: the change must be far below the errors
struct ReferenceCheck {
  std::string problem;
  double change = 0.0;          // same measure as the problem's errors
  double smallest_error = 0.0;  // the smallest error reported against this reference
};

struct StudyConfig {
  bool quick = false;                          // the reduced set (CTest)
  std::filesystem::path short_paper_scene;     // scenes/paper/short-H3.5.toml
  std::function<void(const Measurement&)> on_row;  // progress, per measurement
};

struct StudyResult {
  std::vector<Measurement> rows;
  std::vector<ReferenceCheck> references;
  double contact_period = 0.0;  // s, the paper pair's (the unit of the time steps)
  double wall_seconds = 0.0;    // of the whole study
};

StudyResult run_accuracy_study(const StudyConfig& config);

// knob,problem,setting,error,measure,wall_s,steps,default
void write_csv(const StudyResult& result, const std::filesystem::path& file);
void write_markdown(const StudyResult& result, const std::filesystem::path& file);
// one figure per knob: error against wall time, a curve per problem, its Pareto front
// dashed; FILE_STEM-<knob>.png and .svg in dir. Returns the files written.
std::vector<std::filesystem::path> write_plots(const StudyResult& result, const std::filesystem::path& dir);

// the points of (time, error) not beaten in both by another: indices sorted by time
std::vector<std::size_t> pareto_front(const std::vector<double>& time, const std::vector<double>& error);

}  // namespace pancake::study
