#include "io/snapshot_reader.hpp"

#include <charconv>
#include <fstream>
#include <sstream>

#include "core/errors.hpp"

namespace pancake {

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

template <class T>
T number(std::string_view text, const fs::path& file, std::size_t line, std::string_view column) {
  T v{};
  const auto res = std::from_chars(text.data(), text.data() + text.size(), v);
  if (res.ec != std::errc() || res.ptr != text.data() + text.size())
    throw InputError(file.string() + ":" + std::to_string(line) + ": " + std::string(column) + ": '" +
                     std::string(text) + "' is not a number");
  return v;
}

// lines of a CSV without the trailing '\r' or empty last line
std::vector<std::string_view> lines_of(const std::string& text) {
  std::vector<std::string_view> lines;
  std::string_view rest(text);
  while (!rest.empty()) {
    const std::size_t nl = rest.find('\n');
    std::string_view line = rest.substr(0, nl);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    if (nl == std::string_view::npos) break;
    rest.remove_prefix(nl + 1);
  }
  while (!lines.empty() && lines.back().empty()) lines.pop_back();
  return lines;
}

// positions of the wanted columns in the header; a missing one is an error
std::vector<std::size_t> columns(std::string_view header, const std::vector<std::string_view>& wanted,
                                 const fs::path& file) {
  const auto names = split(header);
  std::vector<std::size_t> at;
  for (auto w : wanted) {
    std::size_t i = 0;
    while (i < names.size() && names[i] != w) ++i;
    if (i == names.size()) throw InputError(file.string() + ":1: no column '" + std::string(w) + "' in the header");
    at.push_back(i);
  }
  return at;
}

}  // namespace

std::vector<SnapshotEntry> read_snapshot_index(const fs::path& run_dir) {
  const fs::path index = run_dir / "snapshots" / "index.csv";
  if (!fs::exists(index)) throw InputError(index.string() + ": no snapshot index (is this a run folder?)");
  const std::string text = slurp(index);
  const auto lines = lines_of(text);
  if (lines.empty()) throw InputError(index.string() + ": empty file");
  const auto at = columns(lines[0], {"step", "t", "file"}, index);
  std::vector<SnapshotEntry> entries;
  for (std::size_t n = 1; n < lines.size(); ++n) {
    const auto cells = split(lines[n]);
    if (cells.size() < 3) throw InputError(index.string() + ":" + std::to_string(n + 1) + ": expected step,t,file");
    SnapshotEntry e;
    e.step = number<std::uint64_t>(cells.at(at[0]), index, n + 1, "step");
    e.t = number<double>(cells.at(at[1]), index, n + 1, "t");
    e.file = run_dir / "snapshots" / std::string(cells.at(at[2]));
    entries.push_back(std::move(e));
  }
  return entries;
}

std::vector<SnapshotFloe> read_snapshot(const fs::path& file) {
  const std::string text = slurp(file);
  const auto lines = lines_of(text);
  if (lines.empty()) throw InputError(file.string() + ": empty file");
  static const std::vector<std::string_view> names{"id", "x", "y", "z", "qw", "qx", "qy",
                                                   "qz", "vx", "vy", "vz", "wx", "wy", "wz"};
  const auto at = columns(lines[0], names, file);
  std::vector<SnapshotFloe> floes;
  floes.reserve(lines.size() - 1);
  for (std::size_t n = 1; n < lines.size(); ++n) {
    const auto cells = split(lines[n]);
    if (cells.size() < names.size())
      throw InputError(file.string() + ":" + std::to_string(n + 1) + ": expected " + std::to_string(names.size()) +
                       " columns, found " + std::to_string(cells.size()));
    auto d = [&](std::size_t k) { return number<double>(cells[at[k]], file, n + 1, names[k]); };
    SnapshotFloe f;
    f.id = number<std::int64_t>(cells[at[0]], file, n + 1, "id");
    f.position = {d(1), d(2), d(3)};
    f.orientation = {d(4), d(5), d(6), d(7)};
    f.velocity = {d(8), d(9), d(10)};
    f.angular_velocity = {d(11), d(12), d(13)};
    floes.push_back(f);
  }
  return floes;
}

namespace {

// the JSON string whose opening quote is at text[quote]; `end` gets the index after it
std::string parse_json_string(const std::string& text, std::size_t quote, const fs::path& file, std::size_t& end) {
  std::string out;
  for (std::size_t i = quote + 1; i < text.size(); ++i) {
    char c = text[i];
    if (c == '"') {
      end = i + 1;
      return out;
    }
    if (c == '\\' && i + 1 < text.size()) {
      c = text[++i];
      switch (c) {
        case 'n': c = '\n'; break;
        case 't': c = '\t'; break;
        case 'r': c = '\r'; break;
        case 'b': c = '\b'; break;
        case 'f': c = '\f'; break;
        case 'u': {  // \u00XX only (what json_escape writes for control characters)
          if (i + 4 >= text.size()) throw InputError(file.string() + ": bad escape in a string");
          c = char(std::stoi(text.substr(i + 1, 4), nullptr, 16));
          i += 4;
          break;
        }
        default: break;  // \" \\ \/
      }
    }
    out += c;
  }
  throw InputError(file.string() + ": unterminated string");
}

// run.json's text and the position of a key inside its "scene" object (npos: absent)
std::size_t scene_key(const std::string& text, const char* key) {
  const std::size_t scene = text.find("\"scene\"");
  if (scene == std::string::npos) return scene;
  const std::size_t close = text.find('}', scene);
  const std::size_t k = text.find(key, scene);
  return k < close ? k : std::string::npos;
}

}  // namespace

std::string read_run_scene_path(const fs::path& run_dir) {
  const fs::path file = run_dir / "run.json";
  if (!fs::exists(file)) throw InputError(file.string() + ": missing (is this a run folder?)");
  const std::string text = slurp(file);
  // run.json is written by io/run_info.cpp: "scene": {"path": "...", "sha256": "...", ...}
  const std::size_t key = scene_key(text, "\"path\"");
  std::size_t quote = key == std::string::npos ? key : text.find(':', key);
  quote = quote == std::string::npos ? quote : text.find('"', quote);
  if (quote == std::string::npos) throw InputError(file.string() + ": no scene.path");
  std::size_t end = 0;
  return parse_json_string(text, quote, file, end);
}

std::vector<std::string> read_run_overrides(const fs::path& run_dir) {
  const fs::path file = run_dir / "run.json";
  const std::string text = slurp(file);
  std::vector<std::string> out;
  const std::size_t key = scene_key(text, "\"overrides\"");
  if (key == std::string::npos) return out;  // written before overrides were recorded
  std::size_t pos = text.find('[', key);
  if (pos == std::string::npos) throw InputError(file.string() + ": bad scene.overrides");
  // strings may hold brackets and commas themselves: walk the array token by token
  for (++pos; pos < text.size();) {
    const char c = text[pos];
    if (c == ']') return out;
    if (c == '"') {
      out.push_back(parse_json_string(text, pos, file, pos));
    } else if (c == ',' || c == ' ' || c == '\n' || c == '\t' || c == '\r') {
      ++pos;
    } else {
      throw InputError(file.string() + ": bad scene.overrides");
    }
  }
  throw InputError(file.string() + ": unterminated scene.overrides");
}

}  // namespace pancake
