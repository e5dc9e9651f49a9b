// profile.csv (t,x,thickness): the mean ice thickness along x at each snapshot, as floe volume
// per unit area in 1 m bins: the volume of the floes whose centres lie in [i, i + 1) m, over
// the bin's area (1 m x domain.width; the last bin of a length that is not a whole number of
// metres is as long as what is left). x is the bin's centre. Floes outside [0, length) count
// in no bin.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/state.hpp"

namespace pancake {

// m, one value per bin
std::vector<double> thickness_profile(const FloeArrays& floes, double floe_volume, double length,
                                      double width);

class ProfileRecorder {
 public:
  static const char* header() { return "t,x,thickness"; }

  ProfileRecorder(double floe_volume, double length, double width)
      : volume_(floe_volume), length_(length), width_(width) {}

  // appends one row per bin for the state at time t
  void add(double t, const FloeArrays& floes);

  // the whole file so far (header and rows), saved in checkpoints
  const std::string& text() const { return text_; }
  void set_text(std::string t) { text_ = std::move(t); }
  void write(const std::filesystem::path& file) const;  // atomically, whole

 private:
  double volume_, length_, width_;
  std::string text_ = std::string(header()) + "\n";
};

}  // namespace pancake
