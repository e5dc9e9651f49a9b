// The study's figures: error against wall time per knob, with each problem's Pareto front.
#include <plplot/plplot.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "study/accuracy.hpp"

namespace pancake::study {

namespace {

struct Series {
  std::string problem;
  std::vector<double> log_time, log_error;
  std::vector<std::string> labels;
};

// a figure's series: the rows of one knob whose time is the same kind (runs, or calls)
std::vector<Series> series_of(const StudyResult& result, const std::string& knob, bool per_call) {
  std::vector<Series> out;
  for (const Measurement& m : result.rows) {
    if (m.knob != knob || (m.steps == 0) != per_call) continue;
    if (!(m.error > 0.0) || !(m.wall_seconds > 0.0)) continue;  // nothing to place on log axes
    auto it = std::find_if(out.begin(), out.end(), [&](const Series& s) { return s.problem == m.problem; });
    if (it == out.end()) {
      out.push_back({m.problem, {}, {}, {}});
      it = out.end() - 1;
    }
    it->log_time.push_back(std::log10(m.wall_seconds));
    it->log_error.push_back(std::log10(m.error));
    it->labels.push_back(m.label);
  }
  return out;
}

void draw(const std::vector<Series>& all, const std::string& title, const std::string& x_label) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const Series& s : all)
    for (std::size_t k = 0; k < s.log_time.size(); ++k) {
      x0 = std::min(x0, s.log_time[k]);
      x1 = std::max(x1, s.log_time[k]);
      y0 = std::min(y0, s.log_error[k]);
      y1 = std::max(y1, s.log_error[k]);
    }
  // whole decades with room for the labels
  x0 = std::floor(x0 - 0.1);
  x1 = std::ceil(x1 + 0.3);
  y0 = std::floor(y0 - 0.1);
  y1 = std::ceil(y1 + 0.1);
  plfont(2);
  plcol0(1);
  plenv(x0, x1, y0, y1, 0, 30);
  pllab(x_label.c_str(), "error (relative)", title.c_str());

  static const int palette[][3] = {{0, 114, 178}, {213, 94, 0}, {0, 158, 115}, {204, 121, 167},
                                   {230, 159, 0}, {86, 180, 233}, {0, 0, 0}};
  const int n = static_cast<int>(all.size());
  std::vector<PLINT> opts(n, PL_LEGEND_LINE), colors(n), styles(n, 1);
  std::vector<PLFLT> widths(n, 2.0);
  std::vector<const char*> texts(n);
  for (int i = 0; i < n; ++i) {
    const Series& s = all[i];
    const int c = 2 + i % 7;
    plscol0(c, palette[i % 7][0], palette[i % 7][1], palette[i % 7][2]);
    colors[i] = c;
    texts[i] = s.problem.c_str();
    plcol0(c);
    const auto count = static_cast<PLINT>(s.log_time.size());
    // every setting a circle; the ones no other beats in both time and error joined, dashed
    plwidth(1.5);
    plpoin(count, s.log_time.data(), s.log_error.data(), 4);
    // the Pareto front, dashed and heavy
    std::vector<double> t(s.log_time), e(s.log_error);
    const std::vector<std::size_t> front = pareto_front(t, e);
    std::vector<double> fx, fy;
    for (const std::size_t k : front) {
      fx.push_back(s.log_time[k]);
      fy.push_back(s.log_error[k]);
    }
    plwidth(3.0);
    pllsty(2);
    if (fx.size() > 1) plline(static_cast<PLINT>(fx.size()), fx.data(), fy.data());
    pllsty(1);
    plwidth(1.0);
    plschr(0.0, 0.55);
    for (std::size_t k = 0; k < s.labels.size(); ++k)
      plptex(s.log_time[k] + 0.04 * (x1 - x0) / 4.0, s.log_error[k], 1.0, 0.0, 0.0, s.labels[k].c_str());
    plschr(0.0, 1.0);
  }
  plcol0(1);
  PLFLT legend_w, legend_h;
  std::vector<PLINT> text_colors(colors);
  plschr(0.0, 0.7);
  pllegend(&legend_w, &legend_h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, PL_POSITION_TOP | PL_POSITION_RIGHT,
           0.02, 0.02, 0.1, 0, 1, 1, 0, 0, n, opts.data(), 1.0, 1.0, 2.0, 1.0, text_colors.data(), texts.data(),
           nullptr, nullptr, nullptr, nullptr, colors.data(), styles.data(), widths.data(), nullptr, nullptr, nullptr,
           nullptr);
  plschr(0.0, 1.0);
}

void write_figure(const std::vector<Series>& series, const std::string& title, const std::string& x_label,
                  const std::filesystem::path& file) {
  const bool png = file.extension() == ".png";
  // PLplot writes the file itself: draw to a temporary name, then rename
  std::string tmp_name = ".";
  tmp_name += file.filename().string();
  tmp_name += ".tmp";
  const std::filesystem::path tmp = file.parent_path() / tmp_name;
  plsdev(png ? "pngcairo" : "svgcairo");
  plsfnam(tmp.c_str());
  plspage(0, 0, png ? 1200 : 800, png ? 800 : 533, 0, 0);
  plscolbg(255, 255, 255);
  plscol0(1, 0, 0, 0);
  plinit();
  draw(series, title, x_label);
  plend();
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) throw std::runtime_error("cannot write " + file.string() + ": " + ec.message());
}

std::string slug(const std::string& s) {
  std::string out;
  for (const char c : s) out += (c == ' ' ? '-' : c);
  return out;
}

}  // namespace

std::vector<std::filesystem::path> write_plots(const StudyResult& result, const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> written;
  for (const std::string knob : {"time step", "buoyancy", "rotation", "face"})
    for (const bool per_call : {false, true}) {
      const std::vector<Series> series = series_of(result, knob, per_call);
      if (series.empty()) continue;
      std::string name = "accuracy-";
      name += slug(knob);
      if (per_call) name += "-evaluator";
      std::string title = knob;
      title += per_call ? ": buoyancy evaluators, error against cost" : ": error against wall time";
      title += " (dashed: Pareto front)";
      const std::string x_label = per_call ? "time per evaluation (s)" : "wall time of the run (s)";
      for (const char* ext : {".png", ".svg"}) {
        const std::filesystem::path file = dir / (name + ext);
        write_figure(series, title, x_label, file);
        written.push_back(file);
      }
    }
  return written;
}

}  // namespace pancake::study
