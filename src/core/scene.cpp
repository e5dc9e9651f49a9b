#include "core/scene.hpp"

namespace pancake {

std::vector<std::string> Scene::effect_names() const {
  std::vector<std::string> names;
  if (gravity) names.emplace_back("gravity");
  if (contact) names.emplace_back("contact");
  if (water) names.emplace_back("buoyancy");
  if (waves) names.emplace_back("waves");
  if (drag) names.emplace_back("drag");
  if (added_mass) names.emplace_back("added_mass");
  if (barrier) names.emplace_back("barrier");
  if (inflow) names.emplace_back("inflow");
  return names;
}

const char* to_string(RotationScheme s) {
  switch (s) {
    case RotationScheme::walton_braun: return "walton-braun";
    case RotationScheme::symmetric_split: return "symmetric-split";
  }
  return "invalid";  // a value cast from outside the enum
}

const char* to_string(BuoyancyMethod m) {
  switch (m) {
    case BuoyancyMethod::table: return "table";
    case BuoyancyMethod::exact: return "exact";
  }
  return "invalid";  // a value cast from outside the enum
}

const char* to_string(PileDrag d) {
  switch (d) {
    case PileDrag::shielded: return "shielded";
    case PileDrag::wetted: return "wetted";
  }
  return "invalid";
}

}  // namespace pancake
