#include "study/accuracy.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <limits>
#include <sstream>

#include "core/errors.hpp"
#include "io/atomic_file.hpp"
#include "study/problems.hpp"

namespace pancake::study {

namespace {

using Clock = std::chrono::steady_clock;

// the paper's restitution (contact.restitution's default), which the collisions must produce
constexpr double scene_restitution = 0.25;
constexpr double paper_diameter = 1.0;

std::string fraction_label(double f) {
  std::ostringstream s;
  s << "1/" << std::setprecision(4) << 1.0 / f;
  return s.str();
}

std::string dt_setting(double f) {
  std::string s = "dt = Tc";
  s += fraction_label(f).substr(1);
  return s;
}

std::string table_label(std::array<int, 2> r) { return std::to_string(r[0]) + "x" + std::to_string(r[1]); }

const char* rotation_name(RotationScheme r) {
  return r == RotationScheme::walton_braun ? "walton-braun" : "symmetric-split";
}

bool is_default_dt(double f) { return std::abs(f * 50.0 - 1.0) < 1e-12; }

class Recorder {
 public:
  Recorder(StudyResult& result, const StudyConfig& config) : result_(result), config_(config) {}
  void add(Measurement m) {
    if (config_.on_row) config_.on_row(m);
    result_.rows.push_back(std::move(m));
  }

 private:
  StudyResult& result_;
  const StudyConfig& config_;
};

double smallest_error(const StudyResult& r, const std::string& problem) {
  double s = 0.0;
  for (const Measurement& m : r.rows)
    if (m.problem == problem && m.error > 0.0 && (s == 0.0 || m.error < s)) s = m.error;
  return s;
}

}  // namespace

StudyResult run_accuracy_study(const StudyConfig& config) {
  const auto start = Clock::now();
  StudyResult result;
  result.contact_period = paper_contact_period();
  Recorder rec(result, config);
  const bool quick = config.quick;

  const std::vector<double> fractions =
      quick ? std::vector<double>{1.0 / 25, 1.0 / 50, 1.0 / 100}
            : std::vector<double>{1.0 / 12.5, 1.0 / 25, 1.0 / 50, 1.0 / 100, 1.0 / 200};

  // --- single floe in the paper's wave
  {
    const std::string problem = "single floe";
    const std::string measure = "max rim-point distance / d, exact evaluator, vs Tc/1600";
    const double duration = quick ? 2.0 : 8.0;
    const double ref_fraction = quick ? 1.0 / 400 : 1.0 / 1600;
    Knobs ref_knobs;
    ref_knobs.buoyancy = BuoyancyMethod::exact;
    ref_knobs.dt_fraction = ref_fraction;
    const Trajectory reference = run_single_floe(ref_knobs, duration);
    for (const double f : fractions) {
      Knobs k = ref_knobs;
      k.dt_fraction = f;
      const Trajectory t = run_single_floe(k, duration);
      rec.add({"time step", problem, dt_setting(f), fraction_label(f), trajectory_error(t, reference, paper_diameter),
               measure, t.cost.wall_seconds, t.cost.steps, is_default_dt(f)});
    }
    for (const RotationScheme r : {RotationScheme::walton_braun, RotationScheme::symmetric_split})
      for (const double f : {1.0 / 25, 1.0 / 100}) {
        Knobs k = ref_knobs;
        k.dt_fraction = f;
        k.rotation = r;
        const Trajectory t = run_single_floe(k, duration);
        std::string label = r == RotationScheme::walton_braun ? "WB " : "SS ";
        label += fraction_label(f);
        rec.add({"rotation", problem, std::string(rotation_name(r)) + ", " + dt_setting(f), label,
                 trajectory_error(t, reference, paper_diameter), measure, t.cost.wall_seconds, t.cost.steps, false});
      }
    // the evaluator's own share: against the exact evaluator at the same (default) step
    Knobs exact_knobs;
    exact_knobs.buoyancy = BuoyancyMethod::exact;
    const Trajectory exact_run = run_single_floe(exact_knobs, duration);
    rec.add({"buoyancy", problem, "exact, dt = Tc/50", "exact", trajectory_error(exact_run, reference, paper_diameter),
             measure, exact_run.cost.wall_seconds, exact_run.cost.steps, false});
    const std::vector<std::array<int, 2>> tables =
        quick ? std::vector<std::array<int, 2>>{{16, 16}, {128, 128}}
              : std::vector<std::array<int, 2>>{{8, 8}, {16, 16}, {32, 32}, {64, 64}, {128, 128}};
    for (const auto& res : tables) {
      Knobs k;
      k.table_resolution = res;
      const Trajectory t = run_single_floe(k, duration);
      rec.add({"buoyancy", problem + " (table vs exact)", "table " + table_label(res) + ", dt = Tc/50",
               "table " + table_label(res), trajectory_error(t, exact_run, paper_diameter),
               "max rim-point distance / d vs exact at the same step", t.cost.wall_seconds, t.cost.steps,
               res == WaterConfig{}.table_resolution});
    }
    // the evaluators alone on the reference's states, the paper's four-variable table beside
    const std::string ev_measure = "max |dF|/(rho g V), |dM|/(rho g V R) vs exact; time per call";
    const EvaluatorError ex = evaluator_cost_exact(reference, 0.0);
    (void)ex;
    for (const auto& res : tables) {
      const EvaluatorError e = evaluator_error_table2(reference, res, 0.0);
      rec.add({"buoyancy", "evaluator", "2-variable table " + table_label(res) + " (" + std::to_string(e.nodes) + " nodes)",
               "2v " + std::to_string(e.nodes), e.error, ev_measure, e.seconds_per_call, 0,
               res == std::array<int, 2>{64, 64}});
    }
    // as many nodes per variable, and then most of them spent on the depth (the variable the
    // volume changes fastest with: across the floe's thickness)
    const std::vector<std::array<int, 4>> n4 =
        quick ? std::vector<std::array<int, 4>>{{8, 8, 8, 8}}
              : std::vector<std::array<int, 4>>{{6, 6, 6, 6}, {8, 8, 8, 8}, {16, 16, 16, 16}, {64, 16, 8, 4}, {128, 16, 8, 4}};
    for (const auto& n : n4) {
      const EvaluatorError e = evaluator_error_table4(reference, n, 0.0);
      std::string size;
      for (int v = 0; v < 4; ++v) {
        if (v > 0) size += "x";
        size += std::to_string(n[v]);
      }
      rec.add({"buoyancy", "evaluator (paper's 4 variables)",
               "4-variable table " + size + " (" + std::to_string(e.nodes) + " nodes)", "4v " + std::to_string(e.nodes),
               e.error, ev_measure, e.seconds_per_call, 0, false});
    }
    rec.add({"buoyancy", "evaluator cost", "exact quadrature", "exact", 0.0, "time per call (exact: no error)",
             ex.seconds_per_call, 0, false});
    // the reference against itself at half its step
    Knobs half = ref_knobs;
    half.dt_fraction = 0.5 * ref_fraction;
    const Trajectory finer = run_single_floe(half, duration);
    result.references.push_back({problem, trajectory_error(reference, finer, paper_diameter), 0.0});
  }

  // --- head-on collisions: rim to rim, and face to face with a tilted floe
  {
    const std::string measure = "|e - e_scene| / e_scene";
    auto error_of = [](const Collision& c) { return std::abs(c.restitution - scene_restitution) / scene_restitution; };
    // a collision takes about a millisecond: the fastest of a few runs stands for its cost
    auto run_collision = [](const Knobs& k, CollisionKind kind, double tilt = 3.0) {
      Collision best = study::run_collision(k, kind, tilt);
      for (int r = 0; r < 4; ++r) {
        const Collision c = study::run_collision(k, kind, tilt);
        best.cost.wall_seconds = std::min(best.cost.wall_seconds, c.cost.wall_seconds);
      }
      return best;
    };
    for (const double f : fractions) {
      Knobs k;
      k.dt_fraction = f;
      const Collision c = run_collision(k, CollisionKind::rim);
      rec.add({"time step", "head-on (rim)", dt_setting(f), fraction_label(f), error_of(c), measure,
               c.cost.wall_seconds, c.cost.steps, is_default_dt(f)});
    }
    for (const double f : fractions) {
      Knobs k;
      k.dt_fraction = f;
      const Collision c = run_collision(k, CollisionKind::tilted_face, 1.0);
      rec.add({"time step", "head-on (face, 1 deg)", dt_setting(f), fraction_label(f), error_of(c), measure,
               c.cost.wall_seconds, c.cost.steps, is_default_dt(f)});
    }
    for (const RotationScheme r : {RotationScheme::walton_braun, RotationScheme::symmetric_split}) {
      Knobs k;
      k.rotation = r;
      const Collision c = run_collision(k, CollisionKind::tilted_face, 1.0);
      rec.add({"rotation", "head-on (face, 1 deg)", rotation_name(r), r == RotationScheme::walton_braun ? "WB" : "SS",
               error_of(c), measure, c.cost.wall_seconds, c.cost.steps, r == RotationScheme::walton_braun});
    }
    const std::vector<double> angles = quick ? std::vector<double>{0.0, 8.0} : std::vector<double>{0.0, 2.0, 4.0, 8.0, 16.0};
    for (const double tilt : {1.0, 3.0})
      for (const double a : angles) {
        Knobs k;
        k.face_angle = a;
        const Collision c = run_collision(k, CollisionKind::tilted_face, tilt);
        std::ostringstream setting, label, problem;
        setting << "face_angle = " << a << " deg";
        label << a << " deg";
        problem << "head-on (face, " << tilt << " deg)";
        rec.add({"face", problem.str(), setting.str(), label.str(), error_of(c), measure, c.cost.wall_seconds,
                 c.cost.steps, a == 8.0});
      }
  }

  // --- a rafted pile compressed against the barrier
  {
    const std::string problem = "pile at barrier";
    const std::string measure = "RMS of 0.1 s mean barrier force vs Tc/1600, / RMS";
    const double duration = quick ? 1.0 : 3.0;
    const double ref_fraction = quick ? 1.0 / 400 : 1.0 / 1600;
    Knobs ref_knobs;
    ref_knobs.dt_fraction = ref_fraction;
    const BarrierForce reference = run_pile(ref_knobs, duration);
    for (const double f : fractions) {
      Knobs k;
      k.dt_fraction = f;
      const BarrierForce b = run_pile(k, duration);
      rec.add({"time step", problem, dt_setting(f), fraction_label(f), force_error(b, reference), measure,
               b.cost.wall_seconds, b.cost.steps, is_default_dt(f)});
    }
    for (const RotationScheme r : {RotationScheme::walton_braun, RotationScheme::symmetric_split}) {
      Knobs k;
      k.rotation = r;
      const BarrierForce b = run_pile(k, duration);
      rec.add({"rotation", problem, rotation_name(r), r == RotationScheme::walton_braun ? "WB" : "SS",
               force_error(b, reference), measure, b.cost.wall_seconds, b.cost.steps,
               r == RotationScheme::walton_braun});
    }
    for (const double a : quick ? std::vector<double>{0.0, 8.0} : std::vector<double>{0.0, 2.0, 4.0, 8.0, 16.0}) {
      Knobs k;
      k.face_angle = a;
      const BarrierForce b = run_pile(k, duration);
      std::ostringstream setting, label;
      setting << "face_angle = " << a << " deg";
      label << a << " deg";
      rec.add({"face", problem, setting.str(), label.str(), force_error(b, reference),
               "RMS of 0.1 s mean barrier force vs face 8 deg at Tc/1600, / RMS", b.cost.wall_seconds, b.cost.steps,
               a == 8.0});
    }
    for (const auto& res : quick ? std::vector<std::array<int, 2>>{{16, 16}}
                                 : std::vector<std::array<int, 2>>{{8, 8}, {16, 16}, {64, 64}}) {
      Knobs k;
      k.table_resolution = res;
      const BarrierForce b = run_pile(k, duration);
      rec.add({"buoyancy", problem, "table " + table_label(res), "table " + table_label(res),
               force_error(b, reference), measure, b.cost.wall_seconds, b.cost.steps, res == std::array<int, 2>{64, 64}});
    }
    if (!quick) {
      Knobs k;
      k.buoyancy = BuoyancyMethod::exact;
      const BarrierForce b = run_pile(k, duration);
      rec.add({"buoyancy", problem, "exact", "exact", force_error(b, reference), measure, b.cost.wall_seconds,
               b.cost.steps, false});
    }
    Knobs half = ref_knobs;
    half.dt_fraction = 0.5 * ref_fraction;
    result.references.push_back({problem, force_error(run_pile(half, duration), reference), 0.0});
  }

  // --- the energy balance of the paper's scene, shortened
  if (!config.short_paper_scene.empty()) {
    const std::string problem = "paper scene, energy";
    const std::string measure = "|energy balance error| / energy flowed, at the end";
    const double duration = quick ? 0.25 : 3.0;
    const std::vector<double> paper_fractions =
        quick ? std::vector<double>{1.0 / 50} : std::vector<double>{1.0 / 12.5, 1.0 / 25, 1.0 / 50, 1.0 / 100};
    for (const double f : paper_fractions) {
      Knobs k;
      k.dt_fraction = f;
      const EnergyBalance e = run_short_paper(k, duration, config.short_paper_scene);
      rec.add({"time step", problem, dt_setting(f), fraction_label(f), e.relative_error, measure, e.cost.wall_seconds,
               e.cost.steps, is_default_dt(f)});
    }
    if (!quick) {
      Knobs ss;
      ss.rotation = RotationScheme::symmetric_split;
      const EnergyBalance e = run_short_paper(ss, duration, config.short_paper_scene);
      rec.add({"rotation", problem, "symmetric-split", "SS", e.relative_error, measure, e.cost.wall_seconds,
               e.cost.steps, false});
      for (const double a : {0.0, 16.0}) {
        Knobs k;
        k.face_angle = a;
        const EnergyBalance b = run_short_paper(k, duration, config.short_paper_scene);
        std::ostringstream setting, label;
        setting << "face_angle = " << a << " deg";
        label << a << " deg";
        rec.add({"face", problem, setting.str(), label.str(), b.relative_error, measure, b.cost.wall_seconds,
                 b.cost.steps, false});
      }
      Knobs t16;
      t16.table_resolution = {16, 16};
      const EnergyBalance b = run_short_paper(t16, duration, config.short_paper_scene);
      rec.add({"buoyancy", problem, "table 16x16", "table 16x16", b.relative_error, measure, b.cost.wall_seconds,
               b.cost.steps, false});
      // the defaults again under each knob, for the comparison
      for (const Measurement& m : std::vector<Measurement>(result.rows))
        if (m.problem == problem && m.knob == "time step" && m.is_default) {
          for (const char* knob : {"rotation", "face", "buoyancy"}) {
            Measurement d = m;
            d.knob = knob;
            d.setting = std::string(knob) == "rotation" ? "walton-braun" : std::string(knob) == "face" ? "face_angle = 8 deg" : "table 64x64";
            d.label = std::string(knob) == "rotation" ? "WB" : std::string(knob) == "face" ? "8 deg" : "table 64x64";
            rec.add(d);
          }
        }
    }
  }

  for (ReferenceCheck& r : result.references) r.smallest_error = smallest_error(result, r.problem);
  result.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

std::vector<std::size_t> pareto_front(const std::vector<double>& time, const std::vector<double>& error) {
  std::vector<std::size_t> order(time.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return time[a] < time[b] || (time[a] == time[b] && error[a] < error[b]);
  });
  std::vector<std::size_t> front;
  double best = std::numeric_limits<double>::infinity();
  for (const std::size_t i : order)
    if (error[i] < best) {
      front.push_back(i);
      best = error[i];
    }
  return front;
}

namespace {

std::string number(double v, int digits = 3) {
  std::ostringstream s;
  s << std::setprecision(digits) << v;
  return s.str();
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

// a Markdown table cell: a bare | would end it
std::string md_cell(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

void write_csv(const StudyResult& result, const std::filesystem::path& file) {
  std::ostringstream out;
  out << "knob,problem,setting,error,measure,wall_s,steps,default\n";
  out << std::setprecision(6);
  for (const Measurement& m : result.rows)
    out << csv_cell(m.knob) << ',' << csv_cell(m.problem) << ',' << csv_cell(m.setting) << ',' << m.error << ','
        << csv_cell(m.measure) << ',' << m.wall_seconds << ',' << m.steps << ',' << (m.is_default ? 1 : 0) << '\n';
  write_file_atomic(file, out.str());
}

void write_markdown(const StudyResult& result, const std::filesystem::path& file) {
  std::ostringstream out;
  out << "Tc = " << number(result.contact_period, 4) << " s (head-on contact duration of the paper's floe pair); "
      << "defaults in bold; wall time of the stepping on one thread (per call for the evaluators).\n\n";
  for (const char* knob : {"time step", "buoyancy", "rotation", "face"}) {
    out << "| " << knob << " | problem | error | measured as | wall time | steps |\n"
        << "| --- | --- | --- | --- | --- | --- |\n";
    for (const Measurement& m : result.rows) {
      if (m.knob != knob) continue;
      const std::string setting = m.is_default ? "**" + m.setting + "**" : m.setting;
      const std::string wall = m.steps == 0 ? number(m.wall_seconds * 1e6) + " µs/call" : number(m.wall_seconds) + " s";
      out << "| " << md_cell(setting) << " | " << md_cell(m.problem) << " | " << number(m.error) << " | "
          << md_cell(m.measure) << " | " << wall
          << " | " << m.steps << " |\n";
    }
    out << '\n';
  }
  out << "| reference | change at half its step | smallest error reported against it |\n| --- | --- | --- |\n";
  for (const ReferenceCheck& r : result.references)
    out << "| " << r.problem << " | " << number(r.change) << " | " << number(r.smallest_error) << " |\n";
  out << "\nwhole study: " << number(result.wall_seconds) << " s of wall time\n";
  write_file_atomic(file, out.str());
}

}  // namespace pancake::study
