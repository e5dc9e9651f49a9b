#include "io/checkpoint.hpp"

#include <bit>
#include <cstring>
#include <fstream>
#include <iterator>
#include <type_traits>

#include "core/errors.hpp"
#include "io/atomic_file.hpp"
#include "scene/sha256.hpp"

namespace pancake {

namespace {

static_assert(std::endian::native == std::endian::little, "checkpoints are written little-endian");

constexpr std::string_view magic = "PANCKPT\n";
constexpr std::size_t digest_size = 32;

class Writer {
 public:
  template <typename T>
  void pod(T v) {
    static_assert(std::is_trivially_copyable_v<T>);
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out.append(b, sizeof(T));
  }
  void u8(std::uint8_t v) { pod(v); }
  void u32(std::uint32_t v) { pod(v); }
  void u64(std::uint64_t v) { pod(v); }
  void f64(double v) { pod(std::bit_cast<std::uint64_t>(v)); }
  void str(std::string_view s) {
    u64(s.size());
    out.append(s);
  }
  void vec(const Vec3& v) {
    f64(v.x());
    f64(v.y());
    f64(v.z());
  }
  void quat(const Quat& q) {
    f64(q.w());
    f64(q.x());
    f64(q.y());
    f64(q.z());
  }
  std::string out;
};

class Reader {
 public:
  Reader(std::string_view bytes, const std::string& source) : in_(bytes), source_(source) {}
  template <typename T>
  T pod() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, in_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::uint8_t u8() { return pod<std::uint8_t>(); }
  std::uint32_t u32() { return pod<std::uint32_t>(); }
  std::uint64_t u64() { return pod<std::uint64_t>(); }
  double f64() { return std::bit_cast<double>(pod<std::uint64_t>()); }
  std::string str() {
    const std::uint64_t n = u64();
    need(n);
    std::string s(in_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  Vec3 vec() {
    const double x = f64(), y = f64(), z = f64();
    return Vec3(x, y, z);
  }
  Quat quat() {
    const double w = f64(), x = f64(), y = f64(), z = f64();
    return Quat(w, x, y, z);
  }
  // a count of items of at least `item_bytes` each that must fit in what is left
  std::size_t count(std::size_t item_bytes) {
    const std::uint64_t n = u64();
    if (item_bytes > 0 && n > (in_.size() - pos_) / item_bytes) bad("a count larger than the file");
    return static_cast<std::size_t>(n);
  }
  bool at_end() const { return pos_ == in_.size(); }
  [[noreturn]] void bad(const std::string& why) const {
    throw InputError(source_ + ": not a valid checkpoint (" + why + ")");
  }

 private:
  void need(std::uint64_t n) const {
    if (n > in_.size() - pos_) bad("it ends early");
  }
  std::string_view in_;
  std::size_t pos_ = 0;
  const std::string& source_;
};

void put_ledger(Writer& w, const EnergyLedger& l) {
  for (double v : {l.kinetic, l.potential, l.elastic, l.work_buoyancy, l.work_drag, l.work_boundary,
                   l.dissipated_normal, l.dissipated_friction, l.flowed, l.initial_total, l.damping_loss_ahead})
    w.f64(v);
}

EnergyLedger get_ledger(Reader& r) {
  EnergyLedger l;
  for (double* v : {&l.kinetic, &l.potential, &l.elastic, &l.work_buoyancy, &l.work_drag, &l.work_boundary,
                    &l.dissipated_normal, &l.dissipated_friction, &l.flowed, &l.initial_total,
                    &l.damping_loss_ahead})
    *v = r.f64();
  return l;
}

void put_floes(Writer& w, const FloeArrays& f) {
  w.u32(f.next_key);
  w.u64(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) {
    w.u32(f.id[i]);
    w.u32(f.key[i]);
    w.vec(f.position[i]);
    w.quat(f.orientation[i]);
    w.vec(f.velocity[i]);
    w.vec(f.angular_velocity[i]);
    w.vec(f.force[i]);
    w.vec(f.torque[i]);
    w.u8(f.fixed[i]);
  }
}

// with_keys: version 6 on; before, the slots were in id order and the ids were the keys
FloeArrays get_floes(Reader& r, bool with_keys, std::uint32_t next_id) {
  FloeArrays f;
  f.next_key = with_keys ? r.u32() : next_id;
  const std::size_t floe_bytes = 4 + (with_keys ? 4 : 0) + 8 * (3 + 4 + 3 + 3 + 3 + 3) + 1;
  const std::size_t n = r.count(floe_bytes);
  f.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    f.id.push_back(r.u32());
    f.key.push_back(with_keys ? r.u32() : f.id.back());
    f.position.push_back(r.vec());
    f.orientation.push_back(r.quat());
    f.velocity.push_back(r.vec());
    f.angular_velocity.push_back(r.vec());
    f.force.push_back(r.vec());
    f.torque.push_back(r.vec());
    f.fixed.push_back(r.u8());
    if (i > 0 && !(f.key[i - 1] < f.key[i])) r.bad("its floes' keys do not increase along the slots");
  }
  if (n > 0 && !(f.key.back() < f.next_key)) r.bad("its next floe key is not above the floes' keys");
  return f;
}

void put_history(Writer& w, const std::vector<ContactRecord>& h) {
  w.u64(h.size());
  for (const ContactRecord& c : h) {
    w.u32(c.key_a);
    w.u32(c.key_b);
    w.u64(c.touching);
    w.vec(c.tangential);
    w.f64(c.twist);
    for (int k = 0; k < 3; ++k) w.u32(std::bit_cast<std::uint32_t>(c.closest[k]));
  }
}

// with_closest: version 7 on; before, a record had no closest direction (a restored run's
// first step then searched without it)
std::vector<ContactRecord> get_history(Reader& r, bool with_closest) {
  const std::size_t record_bytes = 4 + 4 + 8 + 24 + 8 + (with_closest ? 12 : 0);
  const std::size_t n = r.count(record_bytes);
  std::vector<ContactRecord> h(n);
  for (ContactRecord& c : h) {
    c.key_a = r.u32();
    c.key_b = r.u32();
    c.touching = r.u64();
    c.tangential = r.vec();
    c.twist = r.f64();
    if (with_closest)
      for (int k = 0; k < 3; ++k) c.closest[k] = std::bit_cast<float>(r.u32());
  }
  return h;
}

std::string digest(std::string_view payload) {
  // sha256_hex gives hex text: turn it into the 32 raw bytes
  const std::string hex = sha256_hex(payload);
  std::string raw(digest_size, '\0');
  for (std::size_t i = 0; i < digest_size; ++i)
    raw[i] = static_cast<char>(std::stoi(hex.substr(2 * i, 2), nullptr, 16));
  return raw;
}

}  // namespace

std::string encode_checkpoint(const CheckpointState& s) {
  Writer p;
  p.str(s.scene_sha256);
  p.f64(s.dt);
  p.f64(s.world.time);
  p.u64(s.world.steps);
  p.u32(s.world.next_id);
  put_floes(p, s.world.floes);
  put_ledger(p, s.world.ledger);
  put_history(p, s.world.contact_history);
  p.u64(s.world.inflow_rng);
  p.f64(s.world.next_inflow);
  p.str(s.series_text);
  p.f64(s.series_force_time);
  p.f64(s.series_interval_time);
  p.f64(s.series_peak_force);
  p.str(s.snapshot_index);
  p.u64(s.snapshot_count);
  p.str(s.pvd_entries);
  p.u64(s.last_snapshot_step);
  p.str(s.profile_text);
  p.f64(s.next_row);
  p.f64(s.next_snapshot);
  p.f64(s.next_checkpoint);
  p.u64(s.floe_steps);
  p.u64(s.overrun.floe_steps);
  p.f64(s.overrun.first_time);
  p.u32(s.overrun.first_floe);
  p.f64(s.overrun.deepest);
  p.f64(s.overrun.deepest_time);
  p.u32(s.overrun.deepest_floe);

  Writer file;
  file.out.append(magic);
  file.u32(checkpoint_version);
  file.u64(p.out.size());
  file.out += p.out;
  file.out += digest(p.out);
  return std::move(file.out);
}

CheckpointState decode_checkpoint(std::string_view bytes, const std::string& source) {
  Reader head(bytes, source);
  if (bytes.size() < magic.size() || bytes.substr(0, magic.size()) != magic)
    head.bad("it does not start with the checkpoint header");
  const std::size_t header_size = magic.size() + 4 + 8;
  if (bytes.size() < header_size) head.bad("it ends early");
  Reader header(bytes.substr(magic.size(), 12), source);
  const std::uint32_t version = header.u32();
  const std::uint64_t length = header.u64();
  if (version < 4 || version > checkpoint_version)
    head.bad("format version " + std::to_string(version) + ", this pancake reads versions 4 to " +
             std::to_string(checkpoint_version));
  if (length > bytes.size() - header_size || bytes.size() - header_size - length != digest_size)
    head.bad(bytes.size() - header_size < length + digest_size ? "it ends early: truncated"
                                                               : "its length does not match its header");
  const std::string_view payload = bytes.substr(header_size, length);
  if (digest(payload) != bytes.substr(header_size + length))
    head.bad("its checksum does not match: the file is corrupt");

  Reader r(payload, source);
  CheckpointState s;
  s.scene_sha256 = r.str();
  s.dt = r.f64();
  s.world.time = r.f64();
  s.world.steps = r.u64();
  s.world.next_id = r.u32();
  s.world.floes = get_floes(r, version >= 6, s.world.next_id);
  s.world.ledger = get_ledger(r);
  s.world.contact_history = get_history(r, version >= 7);
  s.world.inflow_rng = r.u64();
  s.world.next_inflow = r.f64();
  s.series_text = r.str();
  s.series_force_time = r.f64();
  s.series_interval_time = r.f64();
  s.series_peak_force = r.f64();
  s.snapshot_index = r.str();
  s.snapshot_count = r.u64();
  s.pvd_entries = r.str();
  s.last_snapshot_step = r.u64();
  s.profile_text = r.str();
  s.next_row = r.f64();
  s.next_snapshot = r.f64();
  s.next_checkpoint = r.f64();
  s.floe_steps = r.u64();
  if (version >= 5) {
    s.overrun.floe_steps = r.u64();
    s.overrun.first_time = r.f64();
    s.overrun.first_floe = r.u32();
    s.overrun.deepest = r.f64();
    s.overrun.deepest_time = r.f64();
    s.overrun.deepest_floe = r.u32();
  }
  if (!r.at_end()) r.bad("bytes left over after the last field");
  return s;
}

std::filesystem::path checkpoint_file(const std::filesystem::path& run_dir) {
  return run_dir / "checkpoint" / "state.bin";
}

void write_checkpoint(const std::filesystem::path& run_dir, const CheckpointState& state) {
  const std::filesystem::path file = checkpoint_file(run_dir);
  std::filesystem::create_directories(file.parent_path());
  write_file_atomic(file, encode_checkpoint(state));
}

CheckpointState read_checkpoint(const std::filesystem::path& run_dir) {
  const std::filesystem::path file = checkpoint_file(run_dir);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot read the checkpoint");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(file.string() + ": cannot read the checkpoint");
  return decode_checkpoint(bytes, file.string());
}

}  // namespace pancake
