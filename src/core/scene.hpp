// The validated description of what to simulate: one struct per scene-file table.
//
// These are plain data. src/scene/ fills them from TOML and guarantees every invariant
// documented here; the core trusts them. A table that is absent from the scene file is an
// empty std::optional, and the effect it would switch on is not simulated at all.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace pancake {

using Vec3d = std::array<double, 3>;

// rotation integrator names accepted by [run] rotation
enum class RotationScheme {
  walton_braun,    // the paper's: Euler's equations by predictor-corrector, quaternion by central differences
  symmetric_split  // symplectic splitting with the exact free motion of the axisymmetric floe
};

enum class BuoyancyMethod { table, exact };

// which floes of a pile feel water drag: `shielded` (SPEC §3, the paper's "no drag in the
// interior of a mass of floes": none on a floe with another floe pressed under it) or
// `wetted` (every floe partly under water)
enum class PileDrag { shielded, wetted };

struct RunConfig {
  double duration = 0.0;                // s of simulated time (required, > 0)
  std::uint64_t seed = 1;               // random seed for placement
  std::optional<double> dt;             // s; absent: chosen from the contact period
  int threads = 0;                      // 0: automatic (the run steps with the count fastest now)
  RotationScheme rotation = RotationScheme::walton_braun;
  // energy created from nowhere, relative to the energy that has flowed, past which the run
  // stops as a numerical failure (exit 3)
  double energy_tolerance = 0.05;
};

struct DomainConfig {
  double length = 600.0;  // m, x in [0, length]
  double width = 8.75;    // m, y periodic with this period
};

struct FloePlacement {
  Vec3d position{0, 0, 0};          // m, centre
  Vec3d normal{0, 0, 1};            // floe axis, unit length after validation
  Vec3d velocity{0, 0, 0};          // m/s
  Vec3d angular_velocity{0, 0, 0};  // rad/s, world frame
  bool fixed = false;               // never moves
};

struct FloesConfig {
  double diameter = 1.0;    // m, d = 2 (R1 + R2), >= thickness
  double thickness = 0.167; // m, h = 2 R2, > 0
  double density = 900.0;   // kg/m^3, > 0
  std::optional<double> concentration;  // areal concentration of a random layer, in (0, 0.547]
  std::vector<FloePlacement> place;     // explicit floes, ids 0.. in file order
};

struct GravityConfig {
  double g = 9.81;  // m/s^2 along -z, >= 0
};

struct ContactConfig {
  double stiffness = 167e3;       // N/m, k_ne > 0
  double restitution = 0.25;      // in (0, 1]
  double friction = 0.35;         // >= 0
  double tangential_ratio = 0.6;  // k_te / k_ne, >= 0
  // degrees between floe axes up to which a face-to-face pair gets the face manifold (handing
  // over to the single closest point from half this angle on), in [0, 45]; 0: single point
  double face_angle = 8.0;
};

struct WaterConfig {
  double density = 1010.0;  // kg/m^3, > floes.density
  BuoyancyMethod buoyancy = BuoyancyMethod::table;
  std::array<int, 2> table_resolution{128, 128};  // (centre distance, tilt), each >= 2; the accuracy study's choice
};

struct WavesConfig {
  double height = 3.5;   // m, H crest to trough, >= 0
  double length = 100.0; // m, L > 0
};

struct DragConfig {
  double normal = 0.6;
  double tangential = 0.06;
  double rotation_inplane = 0.6;
  double rotation_normal = 0.06;
  PileDrag interior = PileDrag::shielded;
};

struct AddedMassConfig {
  double coefficient = 0.15;  // C_m >= 0
};

struct BarrierConfig {
  double position = 0.0;  // m, x of the wall, in (0, domain.length]; default domain.length
};

struct InflowConfig {
  double concentration = 0.5;  // target areal concentration in the zone, in (0, 0.547]
  double zone = 10.0;          // m from x = 0, in (0, domain.length)
};

struct OutputConfig {
  double series_interval = 0.1;      // s between series rows, > 0
  double snapshot_interval = 2.0;    // s between snapshots, >= 0 (0: final state only)
  double checkpoint_interval = 60.0; // s of simulated time between checkpoints, >= 0 (0: none)
};

struct CameraConfig {
  std::optional<Vec3d> position;   // m
  std::optional<Vec3d> target;     // m
  double fov = 40.0;               // degrees, vertical field of view
  std::optional<double> span;      // m of x framed in front of the barrier (instead of position)
};

struct RenderConfig {
  std::string camera = "fig2";                 // preset used by default
  std::map<std::string, CameraConfig> cameras; // user presets, by name
  // rendering during `pancake run` (one frame per snapshot), when video or frames is set
  std::string video;                    // .mp4 written into the run folder ("": none)
  bool frames = false;                  // PNG frames into OUT/frames/
  std::array<int, 2> size{1280, 720};   // pixels, even
  int fps = 25;                         // video frames per second
  std::string color = "height";         // height | speed | layer
  bool overlay = true;                  // time, wave height, scale bar, colour legend
};

struct Scene {
  std::string path;    // file it was read from
  std::string sha256;  // of the file's bytes
  std::vector<std::string> overrides;  // the --set KEY=VALUE applied on top of the file

  RunConfig run;
  DomainConfig domain;
  FloesConfig floes;
  OutputConfig output;

  // effects: present = simulated
  std::optional<GravityConfig> gravity;
  std::optional<ContactConfig> contact;
  std::optional<WaterConfig> water;
  std::optional<WavesConfig> waves;
  std::optional<DragConfig> drag;
  std::optional<AddedMassConfig> added_mass;
  std::optional<BarrierConfig> barrier;
  std::optional<InflowConfig> inflow;
  std::optional<RenderConfig> render;

  // names of the switched-on effects, in a fixed order
  std::vector<std::string> effect_names() const;
};

const char* to_string(RotationScheme s);
const char* to_string(BuoyancyMethod m);
const char* to_string(PileDrag d);

}  // namespace pancake
