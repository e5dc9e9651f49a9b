#include "scene/scene_file.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string_view>
#include <type_traits>
#include <utility>

#include "core/errors.hpp"
#include "scene/sha256.hpp"

namespace pancake {

namespace {

using namespace std::string_literals;

// the source name of nodes parsed from a --set override, so that messages can tell them apart
constexpr std::string_view kOverrideSource = "--set";

// random sequential addition of disks jams at this areal concentration
constexpr double kMaxConcentration = 0.547;

// ---- messages: SOURCE:LINE: KEY: what is wrong ----

std::string format_number(double value) {
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

std::string qualified(std::string_view prefix, std::string_view key) {
  return prefix.empty() ? std::string(key) : std::string(prefix) + "." + std::string(key);
}

// "SOURCE:LINE: KEY" for what the file says (no line for the file as a whole), "--set KEY" for
// what an override says
std::string locate(const toml::source_region& at, std::string_view key) {
  if (!at.path || *at.path == kOverrideSource) return "--set "s + std::string(key);
  std::string where = *at.path;
  if (at.begin.line > 0) where += ":" + std::to_string(at.begin.line);
  return where + ": " + std::string(key);
}

[[noreturn]] void fail(const toml::source_region& at, std::string_view key, const std::string& what) {
  throw InputError(locate(at, key) + ": " + what);
}

std::string_view type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    default: return "a date or time";
  }
}

[[noreturn]] void fail_type(const toml::node& node, std::string_view key, const std::string& expected) {
  fail(node.source(), key, "expected " + expected + ", got " + std::string(type_name(node)));
}

// optimal string alignment distance: insertions, deletions, substitutions and swaps of
// neighbours, the usual typos, each count 1
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitution = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + substitution});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[a.size()][b.size()];
}

// " (did you mean PREFIX.KEY?)" for the known key nearest to typed, when it is near enough to
// be a typo and not a different word
std::string suggestion(std::string_view typed, const std::vector<std::string>& known,
                       std::string_view prefix) {
  const std::string* nearest = nullptr;
  std::size_t nearest_distance = std::numeric_limits<std::size_t>::max();
  for (const std::string& candidate : known) {
    const std::size_t distance = edit_distance(typed, candidate);
    if (distance < nearest_distance) {
      nearest = &candidate;
      nearest_distance = distance;
    }
  }
  const bool close = nearest && nearest_distance <= 3 &&
                     3 * nearest_distance <= std::max(typed.size(), nearest->size());
  return close ? " (did you mean " + qualified(prefix, *nearest) + "?)" : "";
}

// the first key of table, in file order, that is none of known
void reject_unknown_keys(const toml::table& table, std::string_view prefix,
                         const std::vector<std::string>& known) {
  const toml::node* first_node = nullptr;
  std::string_view first_key;
  for (auto&& [key, node] : table) {
    if (std::find(known.begin(), known.end(), key.str()) != known.end()) continue;
    if (!first_node || node.source().begin.line < first_node->source().begin.line) {
      first_node = &node;
      first_key = key.str();
    }
  }
  if (!first_node) return;
  std::string what = "unknown key";
  if (first_node->is_table())
    what = "unknown table";
  else if (prefix.empty())
    what = "unknown key outside any table";
  fail(first_node->source(), qualified(prefix, first_key),
       what + suggestion(first_key, known, prefix));
}

// ---- values ----

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// the values a number may take
struct Interval {
  double lo = -kInfinity;
  double hi = kInfinity;
  bool lo_open = false;
  bool hi_open = false;

  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  std::string describe() const {
    if (hi == kInfinity) return (lo_open ? "> " : ">= ") + format_number(lo);
    return "in "s + (lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) +
           (hi_open ? ")" : "]");
  }
};

constexpr Interval kAnyValue{};
constexpr Interval kPositive{.lo = 0, .lo_open = true};
constexpr Interval kNonNegative{.lo = 0};
constexpr Interval kRestitution{.lo = 0, .hi = 1, .lo_open = true};
constexpr Interval kConcentration{.lo = 0, .hi = kMaxConcentration, .lo_open = true};
constexpr Interval kFieldOfView{.lo = 0, .hi = 180, .lo_open = true, .hi_open = true};
constexpr Interval kTableResolution{.lo = 2};
constexpr Interval kFaceAngle{.lo = 0, .hi = 45};

void check_range(double value, const toml::node& node, std::string_view key, const Interval& range) {
  if (!range.contains(value))
    fail(node.source(), key, "must be " + range.describe() + ", got " + format_number(value));
}

double read_number(const toml::node& node, std::string_view key, const Interval& range) {
  double value = 0;
  if (const auto* integer = node.as_integer()) {
    value = static_cast<double>(integer->get());
  } else if (const auto* floating = node.as_floating_point()) {
    value = floating->get();
  } else {
    fail_type(node, key, "a number");
  }
  if (!std::isfinite(value)) fail(node.source(), key, "must be a finite number");
  check_range(value, node, key, range);
  return value;
}

template <class Integer>
Integer read_integer(const toml::node& node, std::string_view key, const Interval& range) {
  const auto* integer = node.as_integer();
  if (!integer) fail_type(node, key, "an integer");
  const std::int64_t value = integer->get();
  check_range(static_cast<double>(value), node, key, range);
  if (!std::in_range<Integer>(value))
    fail(node.source(), key, "is out of range, got " + std::to_string(value));
  return static_cast<Integer>(value);
}

constexpr std::array kRotationSchemes{RotationScheme::walton_braun, RotationScheme::symmetric_split};
constexpr std::array kBuoyancyMethods{BuoyancyMethod::table, BuoyancyMethod::exact};
constexpr std::array kPileDrags{PileDrag::shielded, PileDrag::wetted};

constexpr const auto& all_values(RotationScheme) { return kRotationSchemes; }
constexpr const auto& all_values(BuoyancyMethod) { return kBuoyancyMethods; }
constexpr const auto& all_values(PileDrag) { return kPileDrags; }

// an enumerator by the name to_string gives it
template <class Enum>
Enum read_choice(const toml::node& node, std::string_view key) {
  const auto* name = node.as_string();
  if (!name) fail_type(node, key, "a string");
  std::string valid;
  for (const Enum value : all_values(Enum{})) {
    if (name->get() == to_string(value)) return value;
    valid += (valid.empty() ? "\""s : ", \""s) + to_string(value) + "\"";
  }
  fail(node.source(), key, "unknown name \"" + name->get() + "\" (valid: " + valid + ")");
}

template <class T>
inline constexpr bool is_optional = false;
template <class T>
inline constexpr bool is_optional<std::optional<T>> = true;

template <class T>
inline constexpr bool is_std_array = false;
template <class T, std::size_t N>
inline constexpr bool is_std_array<std::array<T, N>> = true;

template <class T>
T read_value(const toml::node& node, const std::string& key, const Interval& range);

// a fixed-length array, range applying to each element
template <class Element, std::size_t N>
std::array<Element, N> read_array(const toml::node& node, const std::string& key,
                                  const Interval& range) {
  const std::string expected =
      "an array of " + std::to_string(N) + (std::is_integral_v<Element> ? " integers" : " numbers");
  const toml::array* array = node.as_array();
  if (!array) fail_type(node, key, expected);
  if (array->size() != N)
    fail(node.source(), key,
         "expected " + expected + ", got an array of " + std::to_string(array->size()));
  std::array<Element, N> values{};
  for (std::size_t i = 0; i < N; ++i)
    values[i] = read_value<Element>(*array->get(i), key + "[" + std::to_string(i) + "]", range);
  return values;
}

// the reader for each type a scene struct holds, chosen by that type
template <class T>
T read_value(const toml::node& node, const std::string& key, const Interval& range) {
  if constexpr (is_optional<T>) {
    return read_value<typename T::value_type>(node, key, range);
  } else if constexpr (is_std_array<T>) {
    return read_array<typename T::value_type, std::tuple_size_v<T>>(node, key, range);
  } else if constexpr (std::is_same_v<T, double>) {
    return read_number(node, key, range);
  } else if constexpr (std::is_same_v<T, bool>) {
    const auto* flag = node.as_boolean();
    if (!flag) fail_type(node, key, "a boolean (true or false)");
    return flag->get();
  } else if constexpr (std::is_same_v<T, std::string>) {
    const auto* text = node.as_string();
    if (!text) fail_type(node, key, "a string");
    return text->get();
  } else if constexpr (std::is_enum_v<T>) {
    return read_choice<T>(node, key);
  } else {
    static_assert(std::is_integral_v<T>, "no reader for this type");
    return read_integer<T>(node, key, range);
  }
}

// ---- the schema: every table, its keys, their types and ranges, in one place ----

// one key of the struct C
template <class C>
struct Field {
  std::string key;
  std::function<void(const toml::node& node, const std::string& qualified_key, C& out)> read;
  std::vector<std::string> leaf_keys;  // this key, or those below it, for valid_scene_keys
  bool required = false;
};

template <class C, class T>
Field<C> field(const std::string& key, T C::*member, const Interval& range = kAnyValue) {
  auto read = [member, range](const toml::node& node, const std::string& qualified_key, C& out) {
    out.*member = read_value<T>(node, qualified_key, range);
  };
  return {key, read, {key}};
}

template <class C>
Field<C> required(Field<C> field) {
  field.required = true;
  return field;
}

template <class C>
void read_fields(const toml::table& table, const std::string& prefix,
                 const std::vector<Field<C>>& fields, C& out) {
  std::vector<std::string> keys;
  for (const Field<C>& f : fields) keys.push_back(f.key);
  reject_unknown_keys(table, prefix, keys);
  for (const Field<C>& f : fields) {
    const std::string qualified_key = prefix + "." + f.key;
    if (const toml::node* node = table.get(f.key)) {
      f.read(*node, qualified_key, out);
    } else if (f.required) {
      fail(table.source(), qualified_key, "required key is missing");
    }
  }
}

template <class Element>
std::vector<std::string> leaf_keys_of(const std::vector<Field<Element>>& fields,
                                      const std::string& prefix) {
  std::vector<std::string> leaves;
  for (const Field<Element>& f : fields)
    for (const std::string& leaf : f.leaf_keys) leaves.push_back(prefix + leaf);
  return leaves;
}

// [[key]] tables, one Element each, named key[0], key[1]... in messages
template <class C, class Element>
Field<C> array_of_tables(const std::string& key, std::vector<Element> C::*member,
                         const std::vector<Field<Element>>& element_fields) {
  auto read = [member, element_fields](const toml::node& node, const std::string& qualified_key,
                                       C& out) {
    const toml::array* array = node.as_array();
    if (!array) fail_type(node, qualified_key, "an array of tables [[" + qualified_key + "]]");
    for (std::size_t i = 0; i < array->size(); ++i) {
      const toml::node& element = *array->get(i);
      const std::string element_key = qualified_key + "[" + std::to_string(i) + "]";
      const toml::table* table = element.as_table();
      if (!table) fail_type(element, element_key, "a table");
      read_fields(*table, element_key, element_fields, (out.*member).emplace_back());
    }
  };
  return {key, read, leaf_keys_of(element_fields, key + "[].")};
}

// [key.NAME] tables, one Element each under any name
template <class C, class Element>
Field<C> named_tables(const std::string& key, std::map<std::string, Element> C::*member,
                      const std::vector<Field<Element>>& entry_fields) {
  auto read = [member, entry_fields](const toml::node& node, const std::string& qualified_key,
                                     C& out) {
    const toml::table* table = node.as_table();
    if (!table) fail_type(node, qualified_key, "a table");
    for (auto&& [name, entry] : *table) {
      const std::string entry_key = qualified_key + "." + std::string(name.str());
      const toml::table* entry_table = entry.as_table();
      if (!entry_table) fail_type(entry, entry_key, "a table [" + entry_key + "]");
      read_fields(*entry_table, entry_key, entry_fields, (out.*member)[std::string(name.str())]);
    }
  };
  return {key, read, leaf_keys_of(entry_fields, key + ".<name>.")};
}

enum class Presence {
  required,   // the scene must have it
  defaulted,  // absent: all its defaults
  optional    // absent: its effect is not simulated
};

struct TableSchema {
  std::string name;
  Presence presence;
  std::function<void(const toml::table& table, Scene& scene)> read;
  std::vector<std::string> leaf_keys;
};

template <class C>
TableSchema scene_table(const std::string& name, C Scene::*member, Presence presence,
                        const std::vector<Field<C>>& fields) {
  auto read = [name, member, fields](const toml::table& table, Scene& scene) {
    read_fields(table, name, fields, scene.*member);
  };
  return {name, presence, read, leaf_keys_of(fields, "")};
}

template <class C>
TableSchema scene_table(const std::string& name, std::optional<C> Scene::*member,
                        const std::vector<Field<C>>& fields) {
  // present: switched on, with the defaults for every key it leaves out
  auto read = [name, member, fields](const toml::table& table, Scene& scene) {
    read_fields(table, name, fields, (scene.*member).emplace());
  };
  return {name, Presence::optional, read, leaf_keys_of(fields, "")};
}

const std::vector<TableSchema>& schema() {
  static const std::vector<TableSchema> tables{
      scene_table("run", &Scene::run, Presence::required,
                  {required(field("duration", &RunConfig::duration, kPositive)),
                   field("seed", &RunConfig::seed, kNonNegative),
                   field("dt", &RunConfig::dt, kPositive),
                   field("threads", &RunConfig::threads, kNonNegative),
                   field("rotation", &RunConfig::rotation),
                   field("energy_tolerance", &RunConfig::energy_tolerance, kPositive)}),
      scene_table("domain", &Scene::domain, Presence::defaulted,
                  {field("length", &DomainConfig::length, kPositive),
                   field("width", &DomainConfig::width, kPositive)}),
      scene_table("floes", &Scene::floes, Presence::required,
                  {field("diameter", &FloesConfig::diameter, kPositive),
                   field("thickness", &FloesConfig::thickness, kPositive),
                   field("density", &FloesConfig::density, kPositive),
                   field("concentration", &FloesConfig::concentration, kConcentration),
                   array_of_tables("place", &FloesConfig::place,
                                   {required(field("position", &FloePlacement::position)),
                                    field("normal", &FloePlacement::normal),
                                    field("velocity", &FloePlacement::velocity),
                                    field("angular_velocity", &FloePlacement::angular_velocity),
                                    field("fixed", &FloePlacement::fixed)})}),
      scene_table("gravity", &Scene::gravity, {field("g", &GravityConfig::g, kNonNegative)}),
      scene_table("contact", &Scene::contact,
                  {field("stiffness", &ContactConfig::stiffness, kPositive),
                   field("restitution", &ContactConfig::restitution, kRestitution),
                   field("friction", &ContactConfig::friction, kNonNegative),
                   field("tangential_ratio", &ContactConfig::tangential_ratio, kNonNegative),
                   field("face_angle", &ContactConfig::face_angle, kFaceAngle)}),
      scene_table("water", &Scene::water,
                  {field("density", &WaterConfig::density, kPositive),
                   field("buoyancy", &WaterConfig::buoyancy),
                   field("table_resolution", &WaterConfig::table_resolution, kTableResolution)}),
      scene_table("waves", &Scene::waves,
                  {field("height", &WavesConfig::height, kNonNegative),
                   field("length", &WavesConfig::length, kPositive)}),
      scene_table("drag", &Scene::drag,
                  {field("normal", &DragConfig::normal, kNonNegative),
                   field("tangential", &DragConfig::tangential, kNonNegative),
                   field("rotation_inplane", &DragConfig::rotation_inplane, kNonNegative),
                   field("rotation_normal", &DragConfig::rotation_normal, kNonNegative),
                   field("interior", &DragConfig::interior)}),
      scene_table("added_mass", &Scene::added_mass,
                  {field("coefficient", &AddedMassConfig::coefficient, kNonNegative)}),
      scene_table("barrier", &Scene::barrier,
                  {field("position", &BarrierConfig::position, kPositive)}),
      scene_table("inflow", &Scene::inflow,
                  {field("concentration", &InflowConfig::concentration, kConcentration),
                   field("zone", &InflowConfig::zone, kPositive)}),
      scene_table("output", &Scene::output, Presence::defaulted,
                  {field("series_interval", &OutputConfig::series_interval, kPositive),
                   field("snapshot_interval", &OutputConfig::snapshot_interval, kNonNegative),
                   field("checkpoint_interval", &OutputConfig::checkpoint_interval, kNonNegative)}),
      scene_table("render", &Scene::render,
                  {field("camera", &RenderConfig::camera),
                   field("video", &RenderConfig::video),
                   field("frames", &RenderConfig::frames),
                   field("size", &RenderConfig::size, kPositive),
                   field("fps", &RenderConfig::fps, kPositive),
                   field("color", &RenderConfig::color),
                   field("overlay", &RenderConfig::overlay),
                   named_tables("cameras", &RenderConfig::cameras,
                                {field("position", &CameraConfig::position),
                                 field("target", &CameraConfig::target),
                                 field("fov", &CameraConfig::fov, kFieldOfView),
                                 field("span", &CameraConfig::span, kPositive)})}),
  };
  return tables;
}

void read_tables(const toml::table& root, const toml::source_region& whole_file, Scene& scene) {
  std::vector<std::string> names;
  for (const TableSchema& table : schema()) names.push_back(table.name);
  // unknown tables first: a misspelt [run] is a typo to point at, not a missing table
  reject_unknown_keys(root, "", names);
  for (const TableSchema& schema_table : schema()) {
    const toml::node* node = root.get(schema_table.name);
    if (!node) {
      if (schema_table.presence == Presence::required)
        fail(whole_file, schema_table.name,
             "required table [" + schema_table.name + "] is missing");
      continue;
    }
    const toml::table* table = node->as_table();
    if (!table) fail_type(*node, schema_table.name, "a table");
    schema_table.read(*table, scene);
  }
}

// ---- rules that involve more than one key ----

bool present(const toml::table& root, const std::string& path) {
  return root.at_path(path).node() != nullptr;
}

// where the value at path is, or the nearest table above it when the key is absent
toml::source_region region_of(const toml::table& root, std::string path,
                              const toml::source_region& whole_file) {
  while (!path.empty()) {
    if (const toml::node* node = root.at_path(path).node()) return node->source();
    const std::size_t cut = path.find_last_of(".[");
    path = cut == std::string::npos ? "" : path.substr(0, cut);
  }
  return whole_file;
}

void check_across_tables(const toml::table& root, const toml::source_region& whole_file,
                         Scene& scene) {
  const auto fail_at = [&](const std::string& key, const std::string& what) {
    fail(region_of(root, key, whole_file), key, what);
  };
  // of two keys that break a rule together, the one to name: the first unless only the second
  // is written in the scene
  const auto blame = [&](const std::string& first, const std::string& second) {
    return present(root, first) || !present(root, second) ? first : second;
  };
  const double length = scene.domain.length;
  FloesConfig& floes = scene.floes;

  if (floes.diameter < floes.thickness)
    fail_at(blame("floes.diameter", "floes.thickness"),
            "floes.diameter (" + format_number(floes.diameter) +
                " m) is smaller than floes.thickness (" + format_number(floes.thickness) +
                " m); equal makes a sphere");
  if (!floes.concentration && floes.place.empty())
    fail_at("floes.concentration", "required unless floes are placed with [[floes.place]]");
  for (std::size_t i = 0; i < floes.place.size(); ++i) {
    FloePlacement& placement = floes.place[i];
    const std::string key = "floes.place[" + std::to_string(i) + "]";
    const double x = placement.position[0];
    if (x < 0 || x > length)
      fail_at(key + ".position", "x = " + format_number(x) + " m is outside the domain [0, " +
                                     format_number(length) + "]");
    const double norm = std::hypot(placement.normal[0], placement.normal[1], placement.normal[2]);
    if (norm == 0) fail_at(key + ".normal", "must not be the zero vector");
    for (double& component : placement.normal) component /= norm;
  }

  if (scene.water && floes.density >= scene.water->density)
    fail_at(blame("water.density", "floes.density"),
            "floes.density (" + format_number(floes.density) +
                " kg/m^3) must be below water.density (" + format_number(scene.water->density) +
                " kg/m^3) for floes to float");
  for (const std::string table : {"waves", "drag", "added_mass"})
    if (present(root, table) && !scene.water)
      fail_at(table, "[" + table + "] needs [water]");

  if (scene.barrier) {
    if (!scene.contact)
      fail_at("barrier", "[barrier] needs [contact]: floes push on the wall through contacts");
    // absent: the wall stands at the far end of the domain
    if (!present(root, "barrier.position"))
      scene.barrier->position = length;
    else if (scene.barrier->position > length)
      fail_at("barrier.position", "must be in (0, domain.length = " + format_number(length) +
                                      "], got " + format_number(scene.barrier->position));
  }
  if (scene.inflow && scene.inflow->zone >= length)
    fail_at("inflow.zone", "must be below domain.length (" + format_number(length) + " m), got " +
                               format_number(scene.inflow->zone));
}

// ---- overrides: --set KEY=VALUE ----

std::string trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return "";
  return std::string(text.substr(first, text.find_last_not_of(" \t") - first + 1));
}

// KEY split at its dots; only bare TOML keys, so that KEY cannot smuggle in TOML of its own
std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts{""};
  for (const char c : key) {
    if (c == '.') {
      parts.emplace_back();
    } else if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
               c == '_' || c == '-') {
      parts.back() += c;
    } else {
      parts = {""};
      break;
    }
  }
  if (std::any_of(parts.begin(), parts.end(), [](const std::string& p) { return p.empty(); }))
    throw InputError("--set " + key + ": not a key (expected TABLE.KEY, e.g. waves.height)");
  return parts;
}

std::string as_toml_string(std::string_view text) {
  std::string quoted = "\"";
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      quoted += '\\';
      quoted += c;
    } else if (byte < 0x20 || byte == 0x7f) {
      std::array<char, 8> escape{};
      std::snprintf(escape.data(), escape.size(), "\\u%04x", byte);
      quoted += escape.data();
    } else {
      quoted += c;
    }
  }
  return quoted + "\"";
}

// `KEY = VALUE` as a document of its own, every node marked as coming from --set
toml::table parse_override(const std::string& key, const std::string& value) {
  // a single line: VALUE can then hold one value and nothing else
  if (value.find_first_of("\r\n") == std::string::npos) {
    try {
      return toml::parse(key + " = " + value, kOverrideSource);
    } catch (const toml::parse_error&) {
      // not a TOML value: read below as a string, so that names need no quotes
    }
  }
  try {
    return toml::parse(key + " = " + as_toml_string(value), kOverrideSource);
  } catch (const toml::parse_error& e) {
    throw InputError("--set " + key + ": " + std::string(e.description()));
  }
}

// puts an override's value into the scene's document, replacing what the file says. A table
// on KEY's path that the file lacks is created, so --set waves.height=4 switches waves on.
void apply_override(toml::table& root, const std::string& assignment) {
  const std::size_t equals = assignment.find('=');
  if (equals == std::string::npos) throw InputError("--set " + assignment + ": expected KEY=VALUE");
  const std::string key = trim(std::string_view(assignment).substr(0, equals));
  const std::vector<std::string> parts = split_key(key);
  toml::table parsed = parse_override(key, trim(std::string_view(assignment).substr(equals + 1)));

  // walk both documents down to KEY's table; moved nodes keep their --set source
  toml::table* into = &root;
  toml::table* from = &parsed;
  std::string walked;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    walked = qualified(walked, parts[i]);
    toml::table* from_next = from->get(parts[i])->as_table();
    toml::node* existing = into->get(parts[i]);
    if (!existing) {
      into->insert(parts[i], std::move(*from_next));
      return;
    }
    if (!existing->is_table()) throw InputError("--set " + key + ": " + walked + " is not a table");
    into = existing->as_table();
    from = from_next;
  }
  into->insert_or_assign(parts.back(), std::move(*from->get(parts.back())));
}

struct CloseFile {
  void operator()(std::FILE* file) const { std::fclose(file); }
};

std::string read_file_bytes(const std::filesystem::path& path) {
  const auto cannot_read = [&](int error) {
    return InputError(path.string() + ": cannot read the scene file: " + std::strerror(error));
  };
  const std::unique_ptr<std::FILE, CloseFile> file(std::fopen(path.c_str(), "rb"));
  if (!file) throw cannot_read(errno);
  std::string bytes;
  std::array<char, 1 << 16> buffer{};
  std::size_t count = 0;
  while ((count = std::fread(buffer.data(), 1, buffer.size(), file.get())) > 0)
    bytes.append(buffer.data(), count);
  if (std::ferror(file.get())) throw cannot_read(errno);
  return bytes;
}

}  // namespace

Scene parse_scene_text(const std::string& toml_text, const std::string& source_name,
                       const std::vector<std::string>& overrides) {
  // nodes keep the source name; without one, a file's node would read as an override's
  const std::string source = source_name.empty() ? "scene" : source_name;
  toml::table root;
  try {
    root = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(source + ":" + std::to_string(e.source().begin.line) +
                     ": invalid TOML: " + std::string(e.description()));
  }
  for (const std::string& assignment : overrides) apply_override(root, assignment);

  toml::source_region whole_file{};
  whole_file.path = std::make_shared<const std::string>(source);
  Scene scene;
  scene.path = source_name;
  scene.sha256 = sha256_hex(toml_text);
  read_tables(root, whole_file, scene);
  check_across_tables(root, whole_file, scene);
  return scene;
}

Scene load_scene(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  Scene scene = parse_scene_text(read_file_bytes(path), path.string(), overrides);
  scene.overrides = overrides;
  return scene;
}

std::vector<std::string> valid_scene_keys() {
  std::vector<std::string> keys;
  for (const TableSchema& table : schema())
    for (const std::string& leaf : table.leaf_keys) keys.push_back(table.name + "." + leaf);
  return keys;
}

}  // namespace pancake
