#include "scene/scene_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "scene/sha256.hpp"
#include "test_support.hpp"

namespace pancake {
namespace {

// the smallest valid scene; cases below append to it, so their own text starts at line 5
const std::string kMinimal = R"([run]
duration = 10
[floes]
concentration = 0.5
)";

::testing::AssertionResult contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\"" << text << "\" does not contain \"" << part << "\"";
}

// the message of the InputError that reading the scene throws
std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parse_scene_text(text, "scene.toml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for the scene:\n" << text;
  return "";
}

Scene parse(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return parse_scene_text(text, "scene.toml", overrides);
}

// ---- every validation path: a scene, and what its message must contain (location first) ----

struct BadScene {
  std::string name;
  std::string text;
  std::vector<std::string> expected;
};

void PrintTo(const BadScene& s, std::ostream* os) { *os << s.name; }

std::vector<BadScene> bad_scenes() {
  return {
      // unknown keys and tables, with a suggestion only when it is near
      {"unknown_table_typo", kMinimal + "[wave]\nheight = 3\n",
       {"scene.toml:5: wave: unknown table (did you mean waves?)"}},
      {"unknown_key_in_run", "[run]\ndurration = 10\n[floes]\nconcentration = 0.5\n",
       {"scene.toml:2: run.durration: unknown key (did you mean run.duration?)"}},
      {"unknown_key_in_placement", kMinimal + "[[floes.place]]\npostion = [1, 0, 0]\n",
       {"scene.toml:6: floes.place[0].postion: unknown key",
        "did you mean floes.place[0].position?"}},
      {"unknown_key_in_camera", kMinimal + "[render.cameras.top]\nfob = 30\n",
       {"scene.toml:6: render.cameras.top.fob: unknown key",
        "did you mean render.cameras.top.fov?"}},
      {"unknown_subtable", kMinimal + "[contact.extra]\nx = 1\n",
       {"scene.toml:5: contact.extra: unknown table"}},
      {"key_outside_tables", "speed = 3\n" + kMinimal, {"scene.toml:1: speed: unknown key outside any table"}},

      // wrong types
      {"string_for_number", kMinimal + "[contact]\nstiffness = \"stiff\"\n",
       {"scene.toml:6: contact.stiffness: expected a number, got a string"}},
      {"float_for_integer", "[run]\nduration = 10\nthreads = 1.5\n[floes]\nconcentration = 0.5\n",
       {"scene.toml:3: run.threads: expected an integer, got a float"}},
      {"integer_for_boolean", kMinimal + "[[floes.place]]\nposition = [1, 0, 0]\nfixed = 1\n",
       {"scene.toml:7: floes.place[0].fixed: expected a boolean (true or false), got an integer"}},
      {"integer_for_string", kMinimal + "[render]\ncamera = 3\n",
       {"scene.toml:6: render.camera: expected a string, got an integer"}},
      {"short_vector", kMinimal + "[[floes.place]]\nposition = [1, 2]\n",
       {"scene.toml:6: floes.place[0].position: expected an array of 3 numbers, got an array of 2"}},
      {"number_for_vector", kMinimal + "[[floes.place]]\nposition = 1\n",
       {"scene.toml:6: floes.place[0].position: expected an array of 3 numbers, got an integer"}},
      {"string_in_vector", kMinimal + "[[floes.place]]\nposition = [1, \"a\", 3]\n",
       {"scene.toml:6: floes.place[0].position[1]: expected a number, got a string"}},
      {"value_for_table", kMinimal + "waves = 3\n",
       {"scene.toml:5: floes.waves: unknown key"}},  // a dotted line after [floes] belongs to it
      {"value_for_top_table", "waves = 3\n" + kMinimal,
       {"scene.toml:1: waves: expected a table, got an integer"}},
      {"table_for_placements", kMinimal + "[floes.place]\nposition = [1, 0, 0]\n",
       {"scene.toml:5: floes.place: expected an array of tables [[floes.place]], got a table"}},
      {"infinite_number", kMinimal + "[contact]\nstiffness = inf\n",
       {"scene.toml:6: contact.stiffness: must be a finite number"}},
      {"not_a_number", kMinimal + "[contact]\nstiffness = nan\n",
       {"scene.toml:6: contact.stiffness: must be a finite number"}},

      // missing required tables and keys
      {"missing_run", "[floes]\nconcentration = 0.5\n",
       {"scene.toml: run: required table [run] is missing"}},
      {"missing_floes", "[run]\nduration = 10\n",
       {"scene.toml: floes: required table [floes] is missing"}},
      {"missing_duration", "[run]\nseed = 3\n[floes]\nconcentration = 0.5\n",
       {"scene.toml:1: run.duration: required key is missing"}},
      {"floes_without_concentration_or_place", "[run]\nduration = 10\n[floes]\ndiameter = 1\n",
       {"scene.toml:3: floes.concentration: required unless floes are placed with [[floes.place]]"}},
      {"placement_without_position", kMinimal + "[[floes.place]]\nfixed = true\n",
       {"scene.toml:5: floes.place[0].position: required key is missing"}},

      // [run]
      {"zero_duration", "[run]\nduration = 0\n[floes]\nconcentration = 0.5\n",
       {"scene.toml:2: run.duration: must be > 0, got 0"}},
      {"negative_dt", "[run]\nduration = 1\ndt = -0.001\n[floes]\nconcentration = 0.5\n",
       {"scene.toml:3: run.dt: must be > 0, got -0.001"}},
      {"negative_threads", "[run]\nduration = 1\nthreads = -2\n[floes]\nconcentration = 0.5\n",
       {"scene.toml:3: run.threads: must be >= 0, got -2"}},
      {"negative_seed", "[run]\nduration = 1\nseed = -1\n[floes]\nconcentration = 0.5\n",
       {"scene.toml:3: run.seed: must be >= 0, got -1"}},
      {"unknown_rotation", "[run]\nduration = 1\nrotation = \"euler\"\n[floes]\nconcentration = 0.5\n",
       {"scene.toml:3: run.rotation: unknown name \"euler\"",
        "(valid: \"walton-braun\", \"symmetric-split\")"}},
      {"rotation_not_a_string", "[run]\nduration = 1\nrotation = 2\n[floes]\nconcentration = 0.5\n",
       {"scene.toml:3: run.rotation: expected a string, got an integer"}},

      // [domain]
      {"zero_length", kMinimal + "[domain]\nlength = 0\n",
       {"scene.toml:6: domain.length: must be > 0, got 0"}},
      {"negative_width", kMinimal + "[domain]\nwidth = -8\n",
       {"scene.toml:6: domain.width: must be > 0, got -8"}},

      // [floes]
      {"zero_diameter", kMinimal + "diameter = 0\n",
       {"scene.toml:5: floes.diameter: must be > 0, got 0"}},
      {"negative_thickness", kMinimal + "thickness = -0.1\n",
       {"scene.toml:5: floes.thickness: must be > 0, got -0.1"}},
      {"zero_density", kMinimal + "density = 0\n",
       {"scene.toml:5: floes.density: must be > 0, got 0"}},
      {"diameter_below_thickness", kMinimal + "diameter = 0.1\nthickness = 0.2\n",
       {"scene.toml:5: floes.diameter: floes.diameter (0.1 m) is smaller than floes.thickness (0.2 m)"}},
      {"thickness_above_default_diameter", kMinimal + "thickness = 2\n",
       {"scene.toml:5: floes.thickness: floes.diameter (1 m) is smaller than floes.thickness (2 m)"}},
      {"zero_concentration", "[run]\nduration = 1\n[floes]\nconcentration = 0\n",
       {"scene.toml:4: floes.concentration: must be in (0, 0.547], got 0"}},
      {"concentration_above_jamming", "[run]\nduration = 1\n[floes]\nconcentration = 0.6\n",
       {"scene.toml:4: floes.concentration: must be in (0, 0.547], got 0.6"}},
      {"placement_outside_domain",
       kMinimal + "[domain]\nlength = 100\n" + "[[floes.place]]\nposition = [1, 0, 0]\n" +
           "[[floes.place]]\nposition = [2, 0, 0]\n" + "[[floes.place]]\nposition = [3, 0, 0]\n" +
           "[[floes.place]]\nposition = [101, 0, 0]\n",
       {"scene.toml:14: floes.place[3].position: x = 101 m is outside the domain [0, 100]"}},
      {"placement_before_domain", kMinimal + "[[floes.place]]\nposition = [-0.5, 0, 0]\n",
       {"scene.toml:6: floes.place[0].position: x = -0.5 m is outside the domain [0, 600]"}},
      {"zero_normal", kMinimal + "[[floes.place]]\nposition = [1, 0, 0]\nnormal = [0, 0, 0]\n",
       {"scene.toml:7: floes.place[0].normal: must not be the zero vector"}},

      // [gravity], [contact]
      {"negative_gravity", kMinimal + "[gravity]\ng = -9.81\n",
       {"scene.toml:6: gravity.g: must be >= 0, got -9.81"}},
      {"negative_stiffness", kMinimal + "[contact]\nstiffness = -1\n",
       {"scene.toml:6: contact.stiffness: must be > 0, got -1"}},
      {"zero_restitution", kMinimal + "[contact]\nrestitution = 0\n",
       {"scene.toml:6: contact.restitution: must be in (0, 1], got 0"}},
      {"restitution_above_one", kMinimal + "[contact]\nrestitution = 1.5\n",
       {"scene.toml:6: contact.restitution: must be in (0, 1], got 1.5"}},
      {"negative_friction", kMinimal + "[contact]\nfriction = -0.1\n",
       {"scene.toml:6: contact.friction: must be >= 0, got -0.1"}},
      {"negative_tangential_ratio", kMinimal + "[contact]\ntangential_ratio = -0.6\n",
       {"scene.toml:6: contact.tangential_ratio: must be >= 0, got -0.6"}},

      // [water] and what needs it
      {"sinking_floes", kMinimal + "[water]\ndensity = 800\n",
       {"scene.toml:6: water.density: floes.density (900 kg/m^3) must be below water.density "
        "(800 kg/m^3)"}},
      {"equal_densities", kMinimal + "density = 1010\n[water]\n",
       {"scene.toml:5: floes.density: floes.density (1010 kg/m^3) must be below water.density"}},
      {"unknown_buoyancy", kMinimal + "[water]\nbuoyancy = \"tables\"\n",
       {"scene.toml:6: water.buoyancy: unknown name \"tables\"", "(valid: \"table\", \"exact\")"}},
      {"unknown_pile_drag", kMinimal + "[water]\n[drag]\ninterior = \"all\"\n",
       {"scene.toml:7: drag.interior: unknown name \"all\"", "(valid: \"shielded\", \"wetted\")"}},
      {"coarse_table", kMinimal + "[water]\ntable_resolution = [64, 1]\n",
       {"scene.toml:6: water.table_resolution[1]: must be >= 2, got 1"}},
      {"table_resolution_length", kMinimal + "[water]\ntable_resolution = [64]\n",
       {"scene.toml:6: water.table_resolution: expected an array of 2 integers, got an array of 1"}},
      {"table_resolution_float", kMinimal + "[water]\ntable_resolution = [64, 6.5]\n",
       {"scene.toml:6: water.table_resolution[1]: expected an integer, got a float"}},
      {"waves_without_water", kMinimal + "[waves]\nheight = 3\n",
       {"scene.toml:5: waves: [waves] needs [water]"}},
      {"drag_without_water", kMinimal + "[drag]\n", {"scene.toml:5: drag: [drag] needs [water]"}},
      {"added_mass_without_water", kMinimal + "[added_mass]\n",
       {"scene.toml:5: added_mass: [added_mass] needs [water]"}},
      {"negative_wave_height", kMinimal + "[water]\n[waves]\nheight = -1\n",
       {"scene.toml:7: waves.height: must be >= 0, got -1"}},
      {"zero_wave_length", kMinimal + "[water]\n[waves]\nlength = 0\n",
       {"scene.toml:7: waves.length: must be > 0, got 0"}},
      {"negative_added_mass", kMinimal + "[water]\n[added_mass]\ncoefficient = -0.15\n",
       {"scene.toml:7: added_mass.coefficient: must be >= 0, got -0.15"}},

      // [barrier]
      {"barrier_without_contact", kMinimal + "[barrier]\n",
       {"scene.toml:5: barrier: [barrier] needs [contact]"}},
      {"barrier_at_zero", kMinimal + "[contact]\n[barrier]\nposition = 0\n",
       {"scene.toml:7: barrier.position: must be > 0, got 0"}},
      {"barrier_beyond_domain", kMinimal + "[contact]\n[barrier]\nposition = 601\n",
       {"scene.toml:7: barrier.position: must be in (0, domain.length = 600], got 601"}},

      // [inflow]
      {"zero_inflow_concentration", kMinimal + "[inflow]\nconcentration = 0\n",
       {"scene.toml:6: inflow.concentration: must be in (0, 0.547], got 0"}},
      {"inflow_concentration_above_jamming", kMinimal + "[inflow]\nconcentration = 0.55\n",
       {"scene.toml:6: inflow.concentration: must be in (0, 0.547], got 0.55"}},
      {"zero_inflow_zone", kMinimal + "[inflow]\nzone = 0\n",
       {"scene.toml:6: inflow.zone: must be > 0, got 0"}},
      {"inflow_zone_whole_domain", kMinimal + "[domain]\nlength = 50\n[inflow]\nzone = 50\n",
       {"scene.toml:8: inflow.zone: must be below domain.length (50 m), got 50"}},

      // [output]
      {"zero_series_interval", kMinimal + "[output]\nseries_interval = 0\n",
       {"scene.toml:6: output.series_interval: must be > 0, got 0"}},
      {"negative_snapshot_interval", kMinimal + "[output]\nsnapshot_interval = -1\n",
       {"scene.toml:6: output.snapshot_interval: must be >= 0, got -1"}},
      {"negative_checkpoint_interval", kMinimal + "[output]\ncheckpoint_interval = -60\n",
       {"scene.toml:6: output.checkpoint_interval: must be >= 0, got -60"}},

      // [render]
      {"zero_fov", kMinimal + "[render.cameras.top]\nfov = 0\n",
       {"scene.toml:6: render.cameras.top.fov: must be in (0, 180), got 0"}},
      {"straight_fov", kMinimal + "[render.cameras.top]\nfov = 180\n",
       {"scene.toml:6: render.cameras.top.fov: must be in (0, 180), got 180"}},
      {"zero_span", kMinimal + "[render.cameras.top]\nspan = 0\n",
       {"scene.toml:6: render.cameras.top.span: must be > 0, got 0"}},
      {"short_camera_target", kMinimal + "[render.cameras.top]\ntarget = [0, 0]\n",
       {"scene.toml:6: render.cameras.top.target: expected an array of 3 numbers"}},
      {"camera_not_a_table", kMinimal + "[render.cameras]\ntop = 3\n",
       {"scene.toml:6: render.cameras.top: expected a table [render.cameras.top], got an integer"}},

      // TOML itself
      {"syntax_error", kMinimal + "[contact]\nstiffness = = 3\n", {"scene.toml:6: invalid TOML: "}},
  };
}

class BadSceneTest : public ::testing::TestWithParam<BadScene> {};

TEST_P(BadSceneTest, MessageNamesKeyAndLine) {
  const std::string message = error_of(GetParam().text);
  for (const std::string& part : GetParam().expected) EXPECT_TRUE(contains(message, part));
}

INSTANTIATE_TEST_SUITE_P(Validation, BadSceneTest, ::testing::ValuesIn(bad_scenes()),
                         [](const auto& info) { return info.param.name; });

// ---- unknown keys ----

TEST(SceneFile, MisspeltKeySuggestsTheRightOne) {
  const std::string message = error_of(kMinimal + "[contact]\nstifness = 1e5\n");
  EXPECT_TRUE(contains(message, "contact.stifness"));
  EXPECT_TRUE(contains(message, "scene.toml:6:"));
  EXPECT_TRUE(contains(message, "did you mean contact.stiffness?"));
}

TEST(SceneFile, DistantKeyGetsNoSuggestion) {
  const std::string message = error_of(kMinimal + "[contact]\nbanana = 1\n");
  EXPECT_TRUE(contains(message, "scene.toml:6: contact.banana: unknown key"));
  EXPECT_FALSE(contains(message, "did you mean"));
}

TEST(SceneFile, ShortKeyGetsNoSuggestionFromOneLetter) {
  // "x" is one edit from "g", but a one-letter key says nothing about which was meant
  EXPECT_FALSE(contains(error_of(kMinimal + "[gravity]\nx = 1\n"), "did you mean"));
}

TEST(SceneFile, SwappedLettersCountAsOneTypo) {
  EXPECT_TRUE(contains(error_of(kMinimal + "[contact]\nfrcition = 0.3\n"),
                       "did you mean contact.friction?"));
}

TEST(SceneFile, FirstUnknownKeyInFileOrderIsReported) {
  // toml++ keeps keys sorted; the message must follow the file
  const std::string message = error_of(kMinimal + "[contact]\nzzz = 1\naaa = 2\n");
  EXPECT_TRUE(contains(message, "scene.toml:6: contact.zzz: unknown key"));
}

TEST(SceneFile, EveryDragCoefficientMustBeNonNegative) {
  for (const std::string key : {"normal", "tangential", "rotation_inplane", "rotation_normal"}) {
    SCOPED_TRACE(key);
    const std::string message = error_of(kMinimal + "[water]\n[drag]\n" + key + " = -0.5\n");
    EXPECT_TRUE(contains(message, "scene.toml:7: drag." + key + ": must be >= 0, got -0.5"));
  }
}

// ---- what a valid scene gives ----

TEST(SceneFile, MinimalSceneHasDefaultsAndNoEffects) {
  const Scene scene = parse(kMinimal);
  EXPECT_EQ(scene.path, "scene.toml");
  EXPECT_EQ(scene.sha256, sha256_hex(kMinimal));
  EXPECT_DOUBLE_EQ(scene.run.duration, 10.0);  // an integer where a float is expected
  EXPECT_EQ(scene.run.seed, 1u);
  EXPECT_FALSE(scene.run.dt.has_value());
  EXPECT_EQ(scene.run.threads, 0);
  EXPECT_EQ(scene.run.rotation, RotationScheme::walton_braun);
  EXPECT_DOUBLE_EQ(scene.domain.length, 600.0);
  EXPECT_DOUBLE_EQ(scene.domain.width, 8.75);
  EXPECT_DOUBLE_EQ(scene.floes.diameter, 1.0);
  EXPECT_DOUBLE_EQ(scene.floes.thickness, 0.167);
  EXPECT_DOUBLE_EQ(scene.floes.density, 900.0);
  EXPECT_DOUBLE_EQ(scene.floes.concentration.value(), 0.5);
  EXPECT_TRUE(scene.floes.place.empty());
  EXPECT_DOUBLE_EQ(scene.output.series_interval, 0.1);
  EXPECT_DOUBLE_EQ(scene.output.snapshot_interval, 2.0);
  EXPECT_DOUBLE_EQ(scene.output.checkpoint_interval, 60.0);
  EXPECT_FALSE(scene.gravity.has_value());
  EXPECT_FALSE(scene.contact.has_value());
  EXPECT_FALSE(scene.water.has_value());
  EXPECT_FALSE(scene.waves.has_value());
  EXPECT_FALSE(scene.drag.has_value());
  EXPECT_FALSE(scene.added_mass.has_value());
  EXPECT_FALSE(scene.barrier.has_value());
  EXPECT_FALSE(scene.inflow.has_value());
  EXPECT_FALSE(scene.render.has_value());
  EXPECT_TRUE(scene.effect_names().empty());
}

TEST(SceneFile, EmptyTablesSwitchEffectsOnWithDefaults) {
  const Scene scene =
      parse(kMinimal + "[domain]\nlength = 300\n[gravity]\n[contact]\n[water]\n[waves]\n[drag]\n"
                       "[added_mass]\n[barrier]\n[inflow]\n[render]\n");
  ASSERT_TRUE(scene.gravity && scene.contact && scene.water && scene.waves && scene.drag &&
              scene.added_mass && scene.barrier && scene.inflow && scene.render);
  EXPECT_DOUBLE_EQ(scene.gravity->g, 9.81);
  EXPECT_DOUBLE_EQ(scene.contact->stiffness, 167e3);
  EXPECT_DOUBLE_EQ(scene.contact->restitution, 0.25);
  EXPECT_DOUBLE_EQ(scene.contact->friction, 0.35);
  EXPECT_DOUBLE_EQ(scene.contact->tangential_ratio, 0.6);
  EXPECT_DOUBLE_EQ(scene.water->density, 1010.0);
  EXPECT_EQ(scene.water->buoyancy, BuoyancyMethod::table);
  EXPECT_EQ(scene.water->table_resolution, (std::array<int, 2>{128, 128}));
  EXPECT_DOUBLE_EQ(scene.waves->height, 3.5);
  EXPECT_DOUBLE_EQ(scene.waves->length, 100.0);
  EXPECT_DOUBLE_EQ(scene.drag->normal, 0.6);
  EXPECT_DOUBLE_EQ(scene.drag->tangential, 0.06);
  EXPECT_DOUBLE_EQ(scene.drag->rotation_inplane, 0.6);
  EXPECT_DOUBLE_EQ(scene.drag->rotation_normal, 0.06);
  EXPECT_EQ(scene.drag->interior, PileDrag::shielded);
  EXPECT_DOUBLE_EQ(scene.added_mass->coefficient, 0.15);
  EXPECT_DOUBLE_EQ(scene.barrier->position, 300.0);  // default: the domain's far end
  EXPECT_DOUBLE_EQ(scene.inflow->concentration, 0.5);
  EXPECT_DOUBLE_EQ(scene.inflow->zone, 10.0);
  EXPECT_EQ(scene.render->camera, "fig2");
  EXPECT_TRUE(scene.render->cameras.empty());
  EXPECT_EQ(scene.effect_names(),
            (std::vector<std::string>{"gravity", "contact", "buoyancy", "waves", "drag",
                                      "added_mass", "barrier", "inflow"}));
}

TEST(SceneFile, ContractExampleReadsEveryValue) {
  const Scene scene = parse(R"([run]
duration = 600.0
seed = 7
dt = 0.002
threads = 4
rotation = "symmetric-split"
[domain]
length = 500.0
width = 10.0
[floes]
diameter = 1.5
thickness = 0.2
density = 910.0
concentration = 0.547
[gravity]
g = 9.8
[contact]
stiffness = 2e5
restitution = 1
friction = 0
tangential_ratio = 0.5
[water]
density = 1020.0
buoyancy = "exact"
table_resolution = [32, 16]
[waves]
height = 0
length = 90.0
[drag]
normal = 0.5
tangential = 0.05
rotation_inplane = 0.4
rotation_normal = 0.03
interior = "wetted"
[added_mass]
coefficient = 0.0
[barrier]
position = 500
[inflow]
concentration = 0.4
zone = 12.5
[output]
series_interval = 0.5
snapshot_interval = 0
checkpoint_interval = 0
[render]
camera = "side"
)");
  EXPECT_EQ(scene.run.seed, 7u);
  EXPECT_DOUBLE_EQ(scene.run.dt.value(), 0.002);
  EXPECT_EQ(scene.run.threads, 4);
  EXPECT_EQ(scene.run.rotation, RotationScheme::symmetric_split);
  EXPECT_DOUBLE_EQ(scene.domain.length, 500.0);
  EXPECT_DOUBLE_EQ(scene.domain.width, 10.0);
  EXPECT_DOUBLE_EQ(scene.floes.diameter, 1.5);
  EXPECT_DOUBLE_EQ(scene.floes.thickness, 0.2);
  EXPECT_DOUBLE_EQ(scene.floes.density, 910.0);
  EXPECT_DOUBLE_EQ(scene.floes.concentration.value(), 0.547);
  EXPECT_DOUBLE_EQ(scene.gravity->g, 9.8);
  EXPECT_DOUBLE_EQ(scene.contact->stiffness, 2e5);
  EXPECT_DOUBLE_EQ(scene.contact->restitution, 1.0);
  EXPECT_DOUBLE_EQ(scene.contact->friction, 0.0);
  EXPECT_DOUBLE_EQ(scene.contact->tangential_ratio, 0.5);
  EXPECT_DOUBLE_EQ(scene.water->density, 1020.0);
  EXPECT_EQ(scene.water->buoyancy, BuoyancyMethod::exact);
  EXPECT_EQ(scene.water->table_resolution, (std::array<int, 2>{32, 16}));
  EXPECT_DOUBLE_EQ(scene.waves->height, 0.0);
  EXPECT_DOUBLE_EQ(scene.waves->length, 90.0);
  EXPECT_DOUBLE_EQ(scene.drag->normal, 0.5);
  EXPECT_DOUBLE_EQ(scene.drag->tangential, 0.05);
  EXPECT_DOUBLE_EQ(scene.drag->rotation_inplane, 0.4);
  EXPECT_DOUBLE_EQ(scene.drag->rotation_normal, 0.03);
  EXPECT_EQ(scene.drag->interior, PileDrag::wetted);
  EXPECT_DOUBLE_EQ(scene.added_mass->coefficient, 0.0);
  EXPECT_DOUBLE_EQ(scene.barrier->position, 500.0);
  EXPECT_DOUBLE_EQ(scene.inflow->concentration, 0.4);
  EXPECT_DOUBLE_EQ(scene.inflow->zone, 12.5);
  EXPECT_DOUBLE_EQ(scene.output.series_interval, 0.5);
  EXPECT_DOUBLE_EQ(scene.output.snapshot_interval, 0.0);
  EXPECT_DOUBLE_EQ(scene.output.checkpoint_interval, 0.0);
  EXPECT_EQ(scene.render->camera, "side");
}

TEST(SceneFile, DiameterEqualToThicknessIsASphere) {
  const Scene scene = parse(kMinimal + "diameter = 0.3\nthickness = 0.3\n");
  EXPECT_DOUBLE_EQ(scene.floes.diameter, scene.floes.thickness);
}

TEST(SceneFile, PlacedFloesKeepFileOrderAndUnitNormals) {
  const Scene scene = parse(R"([run]
duration = 1
[floes]
[[floes.place]]
position = [0, 1, 2]
[[floes.place]]
position = [600, 0, 0.5]
normal = [0, 0, 2]
velocity = [1, 2, 3]
angular_velocity = [0.1, 0.2, 0.3]
fixed = true
[[floes.place]]
position = [10, 0, 0]
normal = [3, 0, 4]
)");
  ASSERT_EQ(scene.floes.place.size(), 3u);
  EXPECT_FALSE(scene.floes.concentration.has_value());
  const FloePlacement& first = scene.floes.place[0];
  EXPECT_EQ(first.position, (Vec3d{0, 1, 2}));
  EXPECT_EQ(first.normal, (Vec3d{0, 0, 1}));
  EXPECT_EQ(first.velocity, (Vec3d{0, 0, 0}));
  EXPECT_EQ(first.angular_velocity, (Vec3d{0, 0, 0}));
  EXPECT_FALSE(first.fixed);
  const FloePlacement& second = scene.floes.place[1];
  EXPECT_EQ(second.position, (Vec3d{600, 0, 0.5}));  // x = domain.length is inside
  EXPECT_EQ(second.normal, (Vec3d{0, 0, 1}));
  EXPECT_EQ(second.velocity, (Vec3d{1, 2, 3}));
  EXPECT_EQ(second.angular_velocity, (Vec3d{0.1, 0.2, 0.3}));
  EXPECT_TRUE(second.fixed);
  const Vec3d& tilted = scene.floes.place[2].normal;
  EXPECT_DOUBLE_EQ(tilted[0], 0.6);
  EXPECT_DOUBLE_EQ(tilted[1], 0.0);
  EXPECT_DOUBLE_EQ(tilted[2], 0.8);
}

TEST(SceneFile, PlacedAndRandomFloesTogether) {
  const Scene scene = parse(kMinimal + "[[floes.place]]\nposition = [5, 0, 0]\n");
  EXPECT_EQ(scene.floes.place.size(), 1u);
  EXPECT_DOUBLE_EQ(scene.floes.concentration.value(), 0.5);
}

TEST(SceneFile, RenderCamerasUnderAnyName) {
  const Scene scene = parse(kMinimal + R"([render]
camera = "my view"
[render.cameras."my view"]
position = [300, -20, 15]
target = [300, 0, 0]
fov = 35
[render.cameras.front]
span = 62
)");
  ASSERT_TRUE(scene.render);
  EXPECT_EQ(scene.render->camera, "my view");
  ASSERT_EQ(scene.render->cameras.size(), 2u);
  const CameraConfig& view = scene.render->cameras.at("my view");
  EXPECT_EQ(view.position, (Vec3d{300, -20, 15}));
  EXPECT_EQ(view.target, (Vec3d{300, 0, 0}));
  EXPECT_DOUBLE_EQ(view.fov, 35.0);
  EXPECT_FALSE(view.span.has_value());
  const CameraConfig& front = scene.render->cameras.at("front");
  EXPECT_FALSE(front.position.has_value());
  EXPECT_DOUBLE_EQ(front.fov, 40.0);
  EXPECT_DOUBLE_EQ(front.span.value(), 62.0);
}

TEST(SceneFile, ValidKeysComeFromTheSchema) {
  const std::vector<std::string> keys = valid_scene_keys();
  const std::set<std::string> unique(keys.begin(), keys.end());
  EXPECT_EQ(unique.size(), keys.size());
  for (const std::string key :
       {"run.duration", "run.rotation", "domain.length", "floes.concentration",
        "floes.place[].position", "floes.place[].fixed", "gravity.g", "contact.stiffness",
        "water.table_resolution", "waves.height", "drag.rotation_normal", "added_mass.coefficient",
        "barrier.position", "inflow.zone", "output.checkpoint_interval", "render.camera",
        "render.cameras.<name>.fov"})
    EXPECT_EQ(unique.count(key), 1u) << key;
  EXPECT_EQ(keys.size(), 51u);
}

TEST(SceneFile, NamesOfTheChoices) {
  EXPECT_STREQ(to_string(RotationScheme::walton_braun), "walton-braun");
  EXPECT_STREQ(to_string(RotationScheme::symmetric_split), "symmetric-split");
  EXPECT_STREQ(to_string(BuoyancyMethod::table), "table");
  EXPECT_STREQ(to_string(BuoyancyMethod::exact), "exact");
}

// ---- overrides ----

TEST(SceneFileOverride, ReplacesWhatTheFileSays) {
  const std::string text = kMinimal + "[water]\n[waves]\nheight = 3\nlength = 80\n";
  const Scene scene = parse(text, {"waves.height=4.5", "run.seed = 9"});
  EXPECT_DOUBLE_EQ(scene.waves->height, 4.5);
  EXPECT_DOUBLE_EQ(scene.waves->length, 80.0);
  EXPECT_EQ(scene.run.seed, 9u);
  EXPECT_EQ(scene.sha256, sha256_hex(text));  // the hash names the file, not the overrides
}

TEST(SceneFileOverride, NamesNeedNoQuotes) {
  EXPECT_EQ(parse(kMinimal, {"run.rotation=\"symmetric-split\""}).run.rotation,
            RotationScheme::symmetric_split);
  EXPECT_EQ(parse(kMinimal, {"run.rotation=symmetric-split"}).run.rotation,
            RotationScheme::symmetric_split);
  EXPECT_EQ(parse(kMinimal, {"render.camera=a \"quoted\" \\ name"}).render->camera,
            "a \"quoted\" \\ name");
}

TEST(SceneFileOverride, ValueWithNewlineStaysOneString) {
  const Scene scene = parse(kMinimal, {"render.camera=top\n[contact]"});
  EXPECT_EQ(scene.render->camera, "top\n[contact]");
  EXPECT_FALSE(scene.contact.has_value());
}

TEST(SceneFileOverride, LaterOverrideWins) {
  EXPECT_DOUBLE_EQ(parse(kMinimal, {"run.duration=5", "run.duration=7"}).run.duration, 7.0);
}

TEST(SceneFileOverride, AbsentTableIsCreated) {
  const Scene scene = parse(kMinimal + "[water]\n", {"waves.height=4"});
  ASSERT_TRUE(scene.waves.has_value());
  EXPECT_DOUBLE_EQ(scene.waves->height, 4.0);
  EXPECT_DOUBLE_EQ(scene.waves->length, 100.0);
  EXPECT_EQ(scene.effect_names(), (std::vector<std::string>{"buoyancy", "waves"}));
}

TEST(SceneFileOverride, CreatedTableIsValidatedLikeTheFile) {
  EXPECT_TRUE(contains(error_of(kMinimal, {"waves.height=4"}), "--set waves: [waves] needs [water]"));
}

TEST(SceneFileOverride, UnknownKeySuggestsTheRightOne) {
  const std::string message = error_of(kMinimal + "[contact]\n", {"contact.stifness=1e5"});
  EXPECT_TRUE(contains(message, "--set contact.stifness: unknown key (did you mean contact.stiffness?)"));
}

TEST(SceneFileOverride, UnknownTableSuggestsTheRightOne) {
  EXPECT_TRUE(contains(error_of(kMinimal, {"wave.height=4"}),
                       "--set wave: unknown table (did you mean waves?)"));
}

TEST(SceneFileOverride, ValuesMeetTheSameRules) {
  const std::string with_contact = kMinimal + "[contact]\n";
  EXPECT_TRUE(contains(error_of(with_contact, {"contact.restitution=2"}),
                       "--set contact.restitution: must be in (0, 1], got 2"));
  EXPECT_TRUE(contains(error_of(with_contact, {"contact.stiffness=stiff"}),
                       "--set contact.stiffness: expected a number, got a string"));
  EXPECT_TRUE(contains(error_of(kMinimal, {"run.rotation=euler"}),
                       "--set run.rotation: unknown name \"euler\""));
  EXPECT_TRUE(contains(error_of(kMinimal + "[water]\n", {"water.density=800"}),
                       "--set water.density: floes.density (900 kg/m^3) must be below"));
}

TEST(SceneFileOverride, MalformedAssignments) {
  EXPECT_TRUE(contains(error_of(kMinimal, {"waves.height"}), "--set waves.height: expected KEY=VALUE"));
  EXPECT_TRUE(contains(error_of(kMinimal, {"waves..height=3"}), "--set waves..height: not a key"));
  EXPECT_TRUE(contains(error_of(kMinimal, {"=3"}), "not a key"));
  EXPECT_TRUE(contains(error_of(kMinimal, {"waves.he ight=3"}), "--set waves.he ight: not a key"));
}

TEST(SceneFileOverride, ArraysOfTablesAreNotPaths) {
  EXPECT_TRUE(contains(error_of(kMinimal + "[[floes.place]]\nposition = [1, 0, 0]\n",
                                {"floes.place.fixed=true"}),
                       "--set floes.place.fixed: floes.place is not a table"));
}

// ---- files ----

TEST(SceneFileLoad, ReadsFileAndHashesItsBytes) {
  testing::TempDir dir;
  const std::string text = kMinimal + "[gravity]\n";
  const auto path = testing::write_file(dir / "scene.toml", text);
  const Scene scene = load_scene(path, {"gravity.g=3"});
  EXPECT_EQ(scene.path, path.string());
  EXPECT_EQ(scene.sha256, sha256_hex(text));
  EXPECT_DOUBLE_EQ(scene.gravity->g, 3.0);
}

TEST(SceneFileLoad, MessagesNameTheFile) {
  testing::TempDir dir;
  const auto path = testing::write_file(dir / "bad.toml", kMinimal + "[contact]\nstifness = 1\n");
  try {
    load_scene(path);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), path.string() + ":6: contact.stifness: unknown key"));
  }
}

std::string load_error(const std::filesystem::path& path) {
  try {
    load_scene(path);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for " << path;
  return "";
}

TEST(SceneFileLoad, MissingFileNamesPathAndReason) {
  testing::TempDir dir;
  const auto path = dir / "absent.toml";
  const std::string message = load_error(path);
  EXPECT_TRUE(contains(message, path.string()));
  EXPECT_TRUE(contains(message, "No such file or directory"));
}

TEST(SceneFileLoad, FolderIsNotAScene) {
  testing::TempDir dir;
  EXPECT_TRUE(contains(load_error(dir.path()), "Is a directory"));
}

TEST(SceneFileLoad, UnreadableFileNamesPathAndReason) {
  if (::geteuid() == 0) GTEST_SKIP() << "root reads files whatever their mode";
  testing::TempDir dir;
  const auto path = testing::write_file(dir / "locked.toml", kMinimal);
  ASSERT_EQ(::chmod(path.c_str(), 0), 0);
  const std::string message = load_error(path);
  EXPECT_TRUE(contains(message, path.string()));
  EXPECT_TRUE(contains(message, "Permission denied"));
}

// ---- sha256 ----

TEST(Sha256, KnownDigests) {
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  // 56 bytes: the length no longer fits the first block
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Sha256, PiecewiseEqualsWhole) {
  // a million 'a', fed in uneven pieces across block boundaries
  Sha256 hash;
  const std::string piece(997, 'a');
  std::size_t fed = 0;
  while (fed + piece.size() <= 1000000) {
    hash.update(piece);
    fed += piece.size();
  }
  hash.update(std::string(1000000 - fed, 'a'));
  EXPECT_EQ(hash.hex_digest(), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

}  // namespace
}  // namespace pancake
