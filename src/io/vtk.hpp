// VTK XML output for ParaView: one PolyData file (.vtp) per snapshot, the floe centres as
// points (with a vertex cell each, so they show without a glyph filter) carrying velocity,
// height, id, orientation and normal as point data; and a collection file (.pvd) that lists
// the snapshots with their times, which ParaView opens as a time series. ASCII, with numbers
// written as the shortest text that reads back to the same double (as in the CSV files).
#pragma once

#include <string>

#include "core/state.hpp"

namespace pancake {

// the .vtp text of one snapshot
std::string snapshot_vtp(const FloeArrays& floes);

// one <DataSet> line of a .pvd collection: time t, file relative to the .pvd
std::string pvd_entry(double t, const std::string& file);
// the whole .pvd text around the entries (the concatenated pvd_entry lines)
std::string pvd_text(const std::string& entries);

}  // namespace pancake
