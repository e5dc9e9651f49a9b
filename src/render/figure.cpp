#include "render/figure.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "core/errors.hpp"
#include "render/bitmap_font.hpp"

namespace pancake::render {

namespace {
// snapshot times are whole steps, so up to a step off the round number: 5 % of the spacing
// tolerates any time step under a tenth of it
constexpr double tolerance_fraction = 0.05;

const SnapshotEntry* at_time(const std::vector<SnapshotEntry>& entries, double t, double time_tolerance) {
  const SnapshotEntry* best = nullptr;
  for (const auto& e : entries)
    if (std::abs(e.t - t) <= time_tolerance && (!best || std::abs(e.t - t) < std::abs(best->t - t))) best = &e;
  return best;
}

std::string times_of(const std::vector<SnapshotEntry>& entries) {
  std::string list;
  const std::size_t n = entries.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (n > 12 && i == 6) {
      list += " ...";
      i = n - 6;
    }
    char t[32];
    std::snprintf(t, sizeof t, "%s%g", list.empty() ? "" : ", ", entries[i].t);
    list += t;
  }
  return list;
}
}  // namespace

std::vector<SnapshotEntry> pick_fig2_snapshots(const std::vector<SnapshotEntry>& entries, double spacing,
                                               std::optional<double> at) {
  if (!(spacing > 0)) throw InputError("figure fig2: the spacing must be positive");
  auto four_from = [&](double t0) -> std::optional<std::vector<SnapshotEntry>> {
    std::vector<SnapshotEntry> out;
    for (int k = 0; k < 4; ++k) {
      const SnapshotEntry* e = at_time(entries, t0 + k * spacing, tolerance_fraction * spacing);
      if (!e) return std::nullopt;
      out.push_back(*e);
    }
    return out;
  };
  char text[96];
  if (at) {
    if (!at_time(entries, *at, tolerance_fraction * spacing)) {
      std::snprintf(text, sizeof text, "figure fig2: no snapshot at --at %g s; the run has snapshots at t = ", *at);
      throw InputError(text + times_of(entries));
    }
    if (auto four = four_from(*at)) return *four;
    std::snprintf(text, sizeof text, "figure fig2: no four snapshots %g s apart from t = %g s; the run has t = ",
                  spacing, *at);
    throw InputError(text + times_of(entries));
  }
  for (auto it = entries.rbegin(); it != entries.rend(); ++it)
    if (auto four = four_from(it->t - 3 * spacing)) return *four;
  std::snprintf(text, sizeof text, "figure fig2: the run has no four snapshots %g s apart (t = ", spacing);
  std::string msg = text;
  msg += times_of(entries);
  msg += "); run it with [output] snapshot_interval dividing ";
  std::snprintf(text, sizeof text, "%g s", spacing);
  msg += text;
  throw InputError(msg);
}

Image make_fig2(GlContext& context, const Scene& scene, const std::vector<SnapshotEntry>& entries,
                const Fig2Options& options) {
  const auto picked = pick_fig2_snapshots(entries, options.spacing, options.at);
  FrameOptions fo;
  fo.width = options.panel_width;
  fo.height = options.panel_height;
  fo.camera = options.camera;
  fo.color = options.color;
  fo.msaa_samples = options.msaa_samples;
  FrameMaker maker(context, scene, fo);
  const int gap = std::max(4, options.panel_width / 120);
  Image out;
  out.width = 2 * options.panel_width + 3 * gap;
  out.height = 2 * options.panel_height + 3 * gap;
  out.rgba.assign(std::size_t(out.width) * std::size_t(out.height) * 4, 255);
  const int s = default_text_scale(options.panel_height);
  for (int k = 0; k < 4; ++k) {
    // the time in the label; the scale bar on each, the colour legend once, on the last
    OverlayOptions oo;
    oo.time = false;
    oo.legend = k == 3;
    maker.set_overlay_options(oo);
    Image panel = maker.frame(read_snapshot(picked[std::size_t(k)].file), picked[std::size_t(k)].t);
    char label[48];
    std::snprintf(label, sizeof label, "t = %.1f s", picked[std::size_t(k)].t);
    const std::string letter(1, char('a' + k));
    const int big = 2 * s, pad = 2 * s;
    const int w = text_width(letter, big) + 8 * s + text_width(label, s) + 2 * pad;
    fill_rect(panel, 4 * s, 4 * s, w, text_height(big) + 2 * pad, {255, 255, 255}, 0.7);
    draw_text(panel, 4 * s + pad, 4 * s + pad, letter, big, {0, 0, 0});
    draw_text(panel, 4 * s + pad + text_width(letter, big) + 8 * s, 4 * s + pad + text_height(big) - text_height(s),
              label, s, {20, 20, 20});
    blit(out, panel, gap + (k % 2) * (options.panel_width + gap), gap + (k / 2) * (options.panel_height + gap));
  }
  return out;
}

}  // namespace pancake::render
