#include "plot/force_plot.hpp"

#include <plplot/plplot.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include "core/errors.hpp"
#include "scene/scene_file.hpp"

namespace pancake {

namespace {

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) out.push_back(cell);
  return out;
}

std::string label_for(const std::filesystem::path& run_dir) {
  const std::string name = run_dir.filename().empty() ? run_dir.parent_path().filename().string()
                                                      : run_dir.filename().string();
  // a sweep's folder over the wave height
  static const std::regex sweep_name(R"(waves\.height=([0-9.eE+-]+))");
  std::smatch m;
  if (std::regex_match(name, m, sweep_name)) {
    std::string label = "H = ";
    label += m[1].str();
    label += " m";
    return label;
  }
  // the run's scene, if it can still be read
  std::ifstream in(run_dir / "run.json");
  std::stringstream ss;
  ss << in.rdbuf();
  static const std::regex path_re(R"re("path":\s*"([^"]*)")re");
  const std::string json = ss.str();
  if (std::regex_search(json, m, path_re)) {
    try {
      const Scene s = load_scene(m[1].str());
      if (s.waves) {
        std::ostringstream l;
        l << "H = " << s.waves->height << " m";
        return l.str();
      }
    } catch (const std::exception&) {
      // the scene moved or changed: fall back on the folder's name
    }
  }
  return name;
}

}  // namespace

ForceSeries read_force_series(const std::filesystem::path& run_dir) {
  const auto file = run_dir / "series.csv";
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot read (is " + run_dir.string() + " a run folder?)");
  std::string line;
  std::getline(in, line);
  const auto header = split_csv(line);
  const auto col = [&](const char* name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw InputError(file.string() + ": no column '" + name + "'");
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t ct = col("t"), cf = col("barrier_force");
  ForceSeries s;
  s.label = label_for(run_dir);
  int row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty()) continue;
    const auto cells = split_csv(line);
    try {
      s.t.push_back(std::stod(cells.at(ct)));
      s.force.push_back(std::stod(cells.at(cf)));
    } catch (const std::exception&) {
      throw InputError(file.string() + ":" + std::to_string(row) + ": not a row of numbers");
    }
  }
  if (s.t.empty()) throw InputError(file.string() + ": no rows");
  return s;
}

std::vector<double> smooth(const std::vector<double>& t, const std::vector<double>& y, double seconds) {
  if (!(seconds > 0.0) || t.size() < 2) return y;
  std::vector<double> out(y.size());
  std::size_t lo = 0, hi = 0;
  double sum = 0.0;
  // a little slack so that round-off in t cannot make the window lopsided
  const double half = 0.5 * seconds, slack = 1e-9 * seconds;
  for (std::size_t i = 0; i < t.size(); ++i) {
    while (hi < t.size() && t[hi] <= t[i] + half + slack) sum += y[hi++];
    while (t[lo] < t[i] - half - slack) sum -= y[lo++];
    out[i] = sum / static_cast<double>(hi - lo);
  }
  return out;
}

ForceSeries smoothed(const ForceSeries& series, double seconds) {
  if (!(seconds > 0.0) || series.t.size() < 2) return series;
  const std::vector<double> all = smooth(series.t, series.force, seconds);
  ForceSeries out = series;
  out.t.clear();
  out.force.clear();
  const double half = 0.5 * seconds, slack = 1e-9 * seconds;
  for (std::size_t i = 0; i < series.t.size(); ++i) {
    if (series.t[i] - half < series.t.front() - slack || series.t[i] + half > series.t.back() + slack) continue;
    out.t.push_back(series.t[i]);
    out.force.push_back(all[i]);
  }
  return out;
}

namespace {

// the axes, the curves and the legend on the current PLplot stream, after plinit: the one
// drawing that every output of the figure shares
void draw_force_figure(const std::vector<ForceSeries>& runs, const std::string& title, const ForcePlotRange& range) {
  double tmax = range.t_max, fmax = range.force_max;
  if (!(tmax > 0.0))
    for (const auto& r : runs) tmax = std::max(tmax, r.t.back());
  if (!(fmax > 0.0)) {
    for (const auto& r : runs)
      for (double f : r.force) fmax = std::max(fmax, 1.1 * f / 1000.0);
    if (!(fmax > 0.0)) fmax = 1.1;
  }
  if (!(tmax > 0.0)) tmax = 1.0;
  plfont(2);
  plcol0(1);
  plenv(0.0, tmax, 0.0, fmax, 0, 0);
  pllab("time (s)", "force on the barrier (kN)", title.c_str());

  // a colour-blind-safe palette (Okabe-Ito)
  static const int palette[][3] = {{0, 114, 178}, {213, 94, 0}, {0, 158, 115}, {204, 121, 167},
                                   {230, 159, 0}, {86, 180, 233}, {0, 0, 0}};
  const int n = static_cast<int>(runs.size());
  std::vector<PLINT> opts(n, PL_LEGEND_LINE), colors(n), styles(n, 1);
  std::vector<PLFLT> widths(n, 2.0);
  std::vector<const char*> texts(n);
  for (int i = 0; i < n; ++i) {
    const int c = 2 + i % 7;
    plscol0(c, palette[i % 7][0], palette[i % 7][1], palette[i % 7][2]);
    colors[i] = c;
    texts[i] = runs[i].label.c_str();
    std::size_t count = runs[i].t.size();
    if (range.t_now >= 0.0)
      count = std::size_t(std::upper_bound(runs[i].t.begin(), runs[i].t.end(), range.t_now) - runs[i].t.begin());
    std::vector<double> kn(count);
    for (std::size_t k = 0; k < count; ++k) kn[k] = runs[i].force[k] / 1000.0;
    plcol0(c);
    plwidth(2.0);
    if (count > 0) plline(static_cast<PLINT>(count), runs[i].t.data(), kn.data());
  }
  plwidth(1.0);
  plcol0(1);
  PLFLT legend_w, legend_h;
  std::vector<PLINT> text_colors(colors);
  pllegend(&legend_w, &legend_h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, PL_POSITION_TOP | PL_POSITION_LEFT,
           0.03, 0.03, 0.1, 0, 1, 1, 0, 0, n, opts.data(), 1.0, 1.0, 2.0, 0.0, text_colors.data(),
           texts.data(), nullptr, nullptr, nullptr, nullptr, colors.data(), styles.data(), widths.data(),
           nullptr, nullptr, nullptr, nullptr);
}

}  // namespace

void plot_barrier_force(const std::vector<ForceSeries>& runs, const std::filesystem::path& file,
                        const std::string& title) {
  const std::string ext = file.extension().string();
  const char* device = ext == ".pdf" ? "pdfcairo" : ext == ".svg" ? "svgcairo" : ext == ".png" ? "pngcairo" : nullptr;
  if (!device) throw InputError(file.string() + ": the figure must be .pdf, .svg or .png");
  if (runs.empty()) throw InputError("plot: no runs");

  // PLplot writes the file itself; draw to a temporary name and rename, like every output
  std::string tmp_name = ".";
  tmp_name += file.filename().string();
  tmp_name += ".tmp";
  const std::filesystem::path tmp = file.parent_path() / tmp_name;
  plsdev(device);
  plsfnam(tmp.c_str());
  plspage(0, 0, ext == ".png" ? 1200 : 800, ext == ".png" ? 800 : 533, 0, 0);
  plscolbg(255, 255, 255);
  plscol0(1, 0, 0, 0);
  plinit();
  draw_force_figure(runs, title, {});
  plend();
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) throw std::runtime_error("cannot write " + file.string() + ": " + ec.message());
}

std::vector<std::uint8_t> plot_barrier_force_rgba(const std::vector<ForceSeries>& runs, const std::string& title,
                                                  int width, int height, const ForcePlotRange& range) {
  if (runs.empty()) throw InputError("plot: no runs");
  if (width <= 0 || height <= 0) throw std::invalid_argument("plot: the image size must be positive");
  // memcairo draws over what the buffer holds: start from a white page
  std::vector<std::uint8_t> rgba(std::size_t(width) * std::size_t(height) * 4, 255);
  plsdev("memcairo");
  plsmema(width, height, rgba.data());
  plscolbg(255, 255, 255);
  plscol0(1, 0, 0, 0);
  plinit();
  draw_force_figure(runs, title, range);
  plend();
  for (std::size_t i = 3; i < rgba.size(); i += 4) rgba[i] = 255;
  return rgba;
}

}  // namespace pancake
