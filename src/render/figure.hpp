// The paper's Figure 2: four snapshots `spacing` seconds apart (2 s in the paper) in the fig2
// view, in a 2x2 grid labelled a-d with their times.
#pragma once

#include <filesystem>
#include <optional>
#include <vector>

#include "io/snapshot_reader.hpp"
#include "render/frame_maker.hpp"

namespace pancake::render {

// four snapshots, each `spacing` s after the one before (within 5 % of it: snapshot times
// are whole time steps): starting at the one at
// `at` when given, else the last four so spaced. pancake::InputError saying which times the
// run has when there are none.
std::vector<SnapshotEntry> pick_fig2_snapshots(const std::vector<SnapshotEntry>& entries, double spacing,
                                               std::optional<double> at);

struct Fig2Options {
  int panel_width = 960, panel_height = 540;  // each of the four, even
  ColorBy color = ColorBy::height;
  std::string camera = "fig2";
  double spacing = 2.0;           // s
  std::optional<double> at;       // s, the first panel's time
  int msaa_samples = 4;           // a figure is worth the anti-aliasing
};

// the figure as one image
Image make_fig2(GlContext& context, const Scene& scene, const std::vector<SnapshotEntry>& entries,
                const Fig2Options& options);

}  // namespace pancake::render
