// checkpoint/state.bin: every field round-trips bit for bit; truncated, altered, foreign and
// other-version files are refused; a world restored from a checkpoint steps exactly as the
// one it was saved from.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "core/errors.hpp"
#include "io/checkpoint.hpp"
#include "scene/scene_file.hpp"
#include "scene/sha256.hpp"
#include "test_support.hpp"

namespace {

using namespace pancake;
using pancake::testing::contains;
using pancake::testing::read_file;
using pancake::testing::TempDir;
using pancake::testing::test_scene;
using pancake::testing::write_file;

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

void expect_same(const Vec3& a, const Vec3& b) {
  for (int c = 0; c < 3; ++c) EXPECT_EQ(bits(a[c]), bits(b[c]));
}
void expect_same(const Quat& a, const Quat& b) {
  for (int c = 0; c < 4; ++c) EXPECT_EQ(bits(a.coeffs()[c]), bits(b.coeffs()[c]));
}

void expect_same(const FloeArrays& a, const FloeArrays& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.next_key, b.next_key);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.id[i], b.id[i]);
    EXPECT_EQ(a.key[i], b.key[i]);
    expect_same(a.position[i], b.position[i]);
    expect_same(a.orientation[i], b.orientation[i]);
    expect_same(a.velocity[i], b.velocity[i]);
    expect_same(a.angular_velocity[i], b.angular_velocity[i]);
    expect_same(a.force[i], b.force[i]);
    expect_same(a.torque[i], b.torque[i]);
    EXPECT_EQ(a.fixed[i], b.fixed[i]);
  }
}

// a state with a distinct, awkward value in every field
CheckpointState sample_state() {
  CheckpointState s;
  s.scene_sha256 = std::string(64, 'a');
  s.dt = 1.0 / 3000.0;
  s.world.time = 0.1 + 0.2;
  s.world.steps = 123456789012ull;
  s.world.next_id = 4000000000u;
  const Quat q = Quat(0.9, 0.1, -0.3, 0.2).normalized();
  s.world.floes.push_back(3, Vec3(1.0 / 3, -2.5, 1e-300), q, Vec3(-0.0, 5e-324, 7.0),
                          Vec3(0.25, -0.5, 0.125), false);
  s.world.floes.push_back(9, Vec3(599.999, 8.74, -0.08), Quat::Identity(), Vec3::Zero(), Vec3::Zero(), true);
  s.world.floes.force[0] = Vec3(1e5, -2e-5, 3.14159);
  s.world.floes.torque[0] = Vec3(-7.0, 0.0625, 1e10);
  s.world.floes.force[1] = Vec3(0.5, 0.25, -0.125);
  s.world.floes.torque[1] = Vec3(11, 12, 13);
  s.world.floes.key = {5, 700000000u};
  s.world.floes.next_key = 3000000000u;
  EnergyLedger& l = s.world.ledger;
  l.kinetic = 1.5;
  l.potential = -2.25;
  l.elastic = 3.125;
  l.work_buoyancy = 4.1;
  l.work_drag = -5.2;
  l.work_boundary = 6.3;
  l.dissipated_normal = 7.4;
  l.dissipated_friction = 8.5;
  l.flowed = 9.6;
  l.initial_total = -10.7;
  ContactRecord a;
  a.key_a = 5;
  a.key_b = 700000000u;
  a.touching = (std::uint64_t{1} << 48) | 0b1011;
  a.tangential = Vec3(0.1, -0.2, 1e-9);
  a.twist = -3.25e-7;
  a.closest = Eigen::Vector3f(0.6f, -0.8f, 1e-7f);
  ContactRecord b;
  b.key_a = 700000000u;
  b.key_b = barrier_key;
  b.touching = 1;
  s.world.contact_history = {a, b};
  s.world.inflow_rng = 0x9E3779B97F4A7C15ull;
  s.world.next_inflow = 1.75;
  s.series_text = "t,floes\n0,2\n0.1,2\n";
  s.series_force_time = 12.5;
  s.series_interval_time = 0.05;
  s.series_peak_force = 300.25;
  s.snapshot_index = "step,t,file\n0,0,snap_000000.csv\n";
  s.snapshot_count = 1;
  s.pvd_entries = "    <DataSet timestep=\"0\" group=\"\" part=\"0\" file=\"snapshots/snap_000000.vtp\"/>\n";
  s.last_snapshot_step = 77;
  s.profile_text = std::string("t,x,thickness\n0,0.5,0.1\n") + std::string(3, '\0') + "binary-safe";
  s.next_row = 0.35;
  s.next_snapshot = std::numeric_limits<double>::infinity();
  s.next_checkpoint = 60.0;
  s.floe_steps = 987654321;
  s.overrun.floe_steps = 1234;
  s.overrun.first_time = 17.25;
  s.overrun.first_floe = 3;
  s.overrun.deepest = 0.0625;
  s.overrun.deepest_time = 19.5;
  s.overrun.deepest_floe = 9;
  return s;
}

// the bytes of a checkpoint of format `version` with `payload` (the layout of checkpoint.hpp)
std::string checkpoint_bytes(std::uint32_t version, const std::string& payload) {
  std::string out = "PANCKPT\n";
  auto put = [&out](const auto& v) { out.append(reinterpret_cast<const char*>(&v), sizeof v); };
  put(version);
  put(static_cast<std::uint64_t>(payload.size()));
  out += payload;
  const std::string hex = sha256_hex(payload);
  for (std::size_t i = 0; i < 32; ++i) out += static_cast<char>(std::stoi(hex.substr(2 * i, 2), nullptr, 16));
  return out;
}

TEST(Checkpoint, EveryFieldRoundTripsBitForBit) {
  const CheckpointState s = sample_state();
  const CheckpointState r = decode_checkpoint(encode_checkpoint(s), "test");
  EXPECT_EQ(r.scene_sha256, s.scene_sha256);
  EXPECT_EQ(bits(r.dt), bits(s.dt));
  EXPECT_EQ(bits(r.world.time), bits(s.world.time));
  EXPECT_EQ(r.world.steps, s.world.steps);
  EXPECT_EQ(r.world.next_id, s.world.next_id);
  expect_same(r.world.floes, s.world.floes);
  const EnergyLedger &a = r.world.ledger, &b = s.world.ledger;
  EXPECT_EQ(bits(a.kinetic), bits(b.kinetic));
  EXPECT_EQ(bits(a.potential), bits(b.potential));
  EXPECT_EQ(bits(a.elastic), bits(b.elastic));
  EXPECT_EQ(bits(a.work_buoyancy), bits(b.work_buoyancy));
  EXPECT_EQ(bits(a.work_drag), bits(b.work_drag));
  EXPECT_EQ(bits(a.work_boundary), bits(b.work_boundary));
  EXPECT_EQ(bits(a.dissipated_normal), bits(b.dissipated_normal));
  EXPECT_EQ(bits(a.dissipated_friction), bits(b.dissipated_friction));
  EXPECT_EQ(bits(a.flowed), bits(b.flowed));
  EXPECT_EQ(bits(a.initial_total), bits(b.initial_total));
  ASSERT_EQ(r.world.contact_history.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const ContactRecord &x = r.world.contact_history[k], &y = s.world.contact_history[k];
    EXPECT_EQ(x.key_a, y.key_a);
    EXPECT_EQ(x.key_b, y.key_b);
    EXPECT_EQ(x.touching, y.touching);
    expect_same(x.tangential, y.tangential);
    EXPECT_EQ(bits(x.twist), bits(y.twist));
    for (int c = 0; c < 3; ++c) EXPECT_EQ(std::bit_cast<std::uint32_t>(x.closest[c]), std::bit_cast<std::uint32_t>(y.closest[c]));
  }
  EXPECT_EQ(r.world.inflow_rng, s.world.inflow_rng);
  EXPECT_EQ(bits(r.world.next_inflow), bits(s.world.next_inflow));
  EXPECT_EQ(r.series_text, s.series_text);
  EXPECT_EQ(bits(r.series_force_time), bits(s.series_force_time));
  EXPECT_EQ(bits(r.series_interval_time), bits(s.series_interval_time));
  EXPECT_EQ(bits(r.series_peak_force), bits(s.series_peak_force));
  EXPECT_EQ(r.snapshot_index, s.snapshot_index);
  EXPECT_EQ(r.snapshot_count, s.snapshot_count);
  EXPECT_EQ(r.pvd_entries, s.pvd_entries);
  EXPECT_EQ(r.last_snapshot_step, s.last_snapshot_step);
  EXPECT_EQ(r.profile_text, s.profile_text);
  EXPECT_EQ(bits(r.next_row), bits(s.next_row));
  EXPECT_EQ(bits(r.next_snapshot), bits(s.next_snapshot));
  EXPECT_EQ(bits(r.next_checkpoint), bits(s.next_checkpoint));
  EXPECT_EQ(r.floe_steps, s.floe_steps);
  EXPECT_EQ(r.overrun.floe_steps, s.overrun.floe_steps);
  EXPECT_EQ(bits(r.overrun.first_time), bits(s.overrun.first_time));
  EXPECT_EQ(r.overrun.first_floe, s.overrun.first_floe);
  EXPECT_EQ(bits(r.overrun.deepest), bits(s.overrun.deepest));
  EXPECT_EQ(bits(r.overrun.deepest_time), bits(s.overrun.deepest_time));
  EXPECT_EQ(r.overrun.deepest_floe, s.overrun.deepest_floe);
  // and encoding is a function of the state
  EXPECT_EQ(encode_checkpoint(r), encode_checkpoint(s));
}

TEST(Checkpoint, WrittenAtomicallyUnderCheckpointAndReadBack) {
  TempDir dir;
  const CheckpointState s = sample_state();
  write_checkpoint(dir.path(), s);
  EXPECT_EQ(checkpoint_file(dir.path()), dir.path() / "checkpoint" / "state.bin");
  EXPECT_EQ(read_file(dir / "checkpoint/state.bin"), encode_checkpoint(s));
  EXPECT_EQ(encode_checkpoint(read_checkpoint(dir.path())), encode_checkpoint(s));
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir / "checkpoint")) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1u);  // no temporary left
}

std::string refusal(const std::string& bytes) {
  try {
    decode_checkpoint(bytes, "some/state.bin");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Checkpoint, TruncatedFileIsRefusedAtEveryLength) {
  const std::string bytes = encode_checkpoint(sample_state());
  for (std::size_t n = 0; n < bytes.size(); n += (n < 64 ? 1 : 37)) {
    const std::string why = refusal(bytes.substr(0, n));
    EXPECT_TRUE(contains(why, "some/state.bin: not a valid checkpoint")) << n << ": " << why;
  }
  EXPECT_TRUE(contains(refusal(bytes.substr(0, bytes.size() - 1)), "truncated"));
  EXPECT_TRUE(contains(refusal(bytes.substr(0, bytes.size() / 2)), "truncated"));
}

TEST(Checkpoint, AnyFlippedByteIsRefused) {
  const std::string bytes = encode_checkpoint(sample_state());
  for (std::size_t i = 0; i < bytes.size(); i += 13) {
    std::string bad = bytes;
    bad[i] = static_cast<char>(bad[i] ^ 0x20);
    EXPECT_FALSE(refusal(bad).empty()) << "byte " << i;
  }
  std::string bad = bytes;
  bad[bytes.size() / 2] = static_cast<char>(bad[bytes.size() / 2] ^ 1);
  EXPECT_TRUE(contains(refusal(bad), "checksum"));
}

TEST(Checkpoint, ForeignFilesAndOtherVersionsAreRefused) {
  EXPECT_TRUE(contains(refusal("hello, world, this is not a checkpoint at all"), "header"));
  EXPECT_TRUE(contains(refusal(""), "header"));
  std::string other = encode_checkpoint(sample_state());
  other[8] = static_cast<char>(checkpoint_version + 1);  // the version follows the magic
  EXPECT_TRUE(contains(refusal(other), "version"));
  std::string longer = encode_checkpoint(sample_state()) + "x";
  EXPECT_FALSE(refusal(longer).empty());
}

// the payload of version 6 from that of version 7: without the contacts' closest directions
// (three floats after each record's twist). The history is found by its count (u64) and its
// first record's keys, which sample_state makes unlike anything before them
std::string without_closest(const std::string& v7, const CheckpointState& s) {
  std::string head;
  auto put = [&head](const auto& v) { head.append(reinterpret_cast<const char*>(&v), sizeof v); };
  put(static_cast<std::uint64_t>(s.world.contact_history.size()));
  put(s.world.contact_history[0].key_a);
  put(s.world.contact_history[0].key_b);
  const std::size_t at = v7.find(head);
  EXPECT_NE(at, std::string::npos);
  EXPECT_EQ(v7.find(head, at + 1), std::string::npos);
  constexpr std::size_t v6_record = 4 + 4 + 8 + 24 + 8;
  std::string out = v7.substr(0, at + 8);
  std::size_t from = at + 8;
  for (std::size_t k = 0; k < s.world.contact_history.size(); ++k, from += v6_record + 12) out += v7.substr(from, v6_record);
  return out + v7.substr(from);
}

// Version 6 had everything of 7 but the contacts' closest directions: it is read, with none
TEST(Checkpoint, Version6IsReadWithoutClosestDirections) {
  const CheckpointState s = sample_state();
  const std::string v7 = encode_checkpoint(s);
  const std::size_t header = 8 + 4 + 8;
  const std::string v6 = without_closest(v7.substr(header, v7.size() - header - 32), s);
  const CheckpointState r = decode_checkpoint(checkpoint_bytes(6, v6), "v6");
  expect_same(r.world.floes, s.world.floes);
  ASSERT_EQ(r.world.contact_history.size(), s.world.contact_history.size());
  for (std::size_t k = 0; k < s.world.contact_history.size(); ++k) {
    EXPECT_EQ(r.world.contact_history[k].key_b, s.world.contact_history[k].key_b);
    expect_same(r.world.contact_history[k].tangential, s.world.contact_history[k].tangential);
    EXPECT_TRUE(r.world.contact_history[k].closest.isZero(0.0f));
  }
  EXPECT_EQ(r.profile_text, s.profile_text);
  EXPECT_EQ(r.overrun.deepest_floe, s.overrun.deepest_floe);
  // the other way round, each layout ends early or runs over
  EXPECT_THROW(decode_checkpoint(checkpoint_bytes(7, v6), "v7"), InputError);
  EXPECT_THROW(decode_checkpoint(checkpoint_bytes(6, v7.substr(header, v7.size() - header - 32)), "v6"), InputError);
}

// the payload of version 5 from that of version 6: without the floes' keys, which it did not
// have (the next key, u32, before the floe count, and each floe's, u32, after its id). The
// floes follow the scene's digest (u64 length and its text) and dt, time, steps and next_id
std::string without_keys(const std::string& v6, const CheckpointState& s) {
  const std::size_t floes_at = 8 + s.scene_sha256.size() + 8 + 8 + 8 + 4;
  const std::size_t floe_bytes = 4 + 4 + 8 * (3 + 4 + 3 + 3 + 3 + 3) + 1;
  std::string out = v6.substr(0, floes_at);
  out += v6.substr(floes_at + 4, 8);  // the count
  std::size_t at = floes_at + 4 + 8;
  for (std::size_t i = 0; i < s.world.floes.size(); ++i, at += floe_bytes) {
    out += v6.substr(at, 4);                   // the id
    out += v6.substr(at + 8, floe_bytes - 8);  // the rest, past the key
  }
  return out + v6.substr(at);
}

// Version 5 had no floe keys: its floes are in id order and its contacts keyed by ids, which
// become the keys (the next key: the next id). Version 4 had everything of 5 but the barrier
// overrun tally (u64, f64, u32, f64, f64, u32 at the payload's end): it is read, with an
// empty tally; version 3 is refused
TEST(Checkpoint, Versions4And5AreReadWithTheIdsAsKeys) {
  CheckpointState s = sample_state();
  const std::string v7 = encode_checkpoint(s);
  const std::size_t header = 8 + 4 + 8, tally = 8 + 8 + 4 + 8 + 8 + 4;
  const std::string v6 = without_closest(v7.substr(header, v7.size() - header - 32), s);
  const std::string v5 = without_keys(v6, s);
  // what the old versions mean: keys are ids
  for (std::size_t i = 0; i < s.world.floes.size(); ++i) s.world.floes.key[i] = s.world.floes.id[i];
  s.world.floes.next_key = s.world.next_id;
  const CheckpointState r5 = decode_checkpoint(checkpoint_bytes(5, v5), "v5");
  expect_same(r5.world.floes, s.world.floes);
  EXPECT_EQ(r5.overrun.floe_steps, s.overrun.floe_steps);
  ASSERT_EQ(r5.world.contact_history.size(), s.world.contact_history.size());
  EXPECT_EQ(r5.world.contact_history[0].key_b, s.world.contact_history[0].key_b);

  const std::string payload = v5.substr(0, v5.size() - tally);
  const CheckpointState r = decode_checkpoint(checkpoint_bytes(4, payload), "v4");
  EXPECT_EQ(r.floe_steps, s.floe_steps);
  EXPECT_EQ(r.profile_text, s.profile_text);
  expect_same(r.world.floes, s.world.floes);
  EXPECT_EQ(r.overrun.floe_steps, 0u);
  EXPECT_EQ(r.overrun.first_time, -1.0);
  EXPECT_EQ(r.overrun.deepest, 0.0);
  // the same payload as version 5 ends early, as version 6 is another layout, and as version
  // 3 another format
  EXPECT_THROW(decode_checkpoint(checkpoint_bytes(5, payload), "v5"), InputError);
  EXPECT_THROW(decode_checkpoint(checkpoint_bytes(6, v5), "v6"), InputError);
  EXPECT_TRUE(contains(refusal(checkpoint_bytes(3, payload)), "version"));
  // the helper writes what encode_checkpoint writes
  EXPECT_EQ(checkpoint_bytes(7, v7.substr(header, v7.size() - header - 32)), v7);
}

TEST(Checkpoint, FloeKeysOutOfOrderAreRefused) {
  CheckpointState s = sample_state();
  std::swap(s.world.floes.key[0], s.world.floes.key[1]);
  EXPECT_TRUE(contains(refusal(encode_checkpoint(s)), "keys do not increase"));
  s = sample_state();
  s.world.floes.next_key = s.world.floes.key.back();
  EXPECT_TRUE(contains(refusal(encode_checkpoint(s)), "next floe key"));
}

TEST(Checkpoint, ReadingAMissingOrCorruptFileIsAnInputError) {
  TempDir dir;
  EXPECT_THROW(read_checkpoint(dir.path()), InputError);
  write_file(dir / "checkpoint/state.bin", "PANCKPT\ngarbage");
  try {
    read_checkpoint(dir.path());
    FAIL() << "accepted a corrupt checkpoint";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "state.bin")) << e.what();
  }
}

// a world saved mid-run, written, read back and restored into a fresh world steps exactly as
// the original: nothing the trajectory depends on is missing from the checkpoint
void expect_restored_world_continues(const std::string& scene_name, int steps_before, int steps_after) {
  const Scene scene = load_scene(test_scene(scene_name), {});
  World original(scene);
  for (int i = 0; i < steps_before; ++i) original.step();
  CheckpointState s;
  s.world = original.save();
  const CheckpointState r = decode_checkpoint(encode_checkpoint(s), scene_name);
  World resumed(scene);
  resumed.restore(r.world);
  for (int i = 0; i < steps_after; ++i) {
    original.step();
    resumed.step();
  }
  EXPECT_EQ(bits(resumed.time()), bits(original.time()));
  EXPECT_EQ(resumed.steps(), original.steps());
  expect_same(resumed.floes(), original.floes());
  const World::Snapshot a = resumed.save(), b = original.save();
  CheckpointState sa, sb;
  sa.world = a;
  sb.world = b;
  EXPECT_EQ(encode_checkpoint(sa), encode_checkpoint(sb));
}

TEST(CheckpointWorld, RestoredPileStepsBitForBit) {
  // the pile's floes are in contact at the save: tangential springs travel in the history
  const Scene scene = load_scene(test_scene("pile.toml"), {});
  World w(scene);
  for (int i = 0; i < 400; ++i) w.step();
  ASSERT_FALSE(w.save().contact_history.empty());
  expect_restored_world_continues("pile.toml", 400, 400);
}

TEST(CheckpointWorld, RestoredWaveLayerStepsBitForBit) {
  expect_restored_world_continues("wave_layer.toml", 300, 300);
}

}  // namespace
