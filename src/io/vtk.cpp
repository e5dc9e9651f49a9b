#include "io/vtk.hpp"

#include "io/csv.hpp"

namespace pancake {

namespace {

// one DataArray of doubles, `components` values per floe given by get(i, out)
template <typename Get>
void data_array(std::string& o, const char* type, const char* name, int components, std::size_t n,
                Get get) {
  o += "        <DataArray type=\"";
  o += type;
  o += '"';
  if (name) {
    o += " Name=\"";
    o += name;
    o += '"';
  }
  o += " NumberOfComponents=\"" + std::to_string(components) + "\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) {
    o += "          ";
    get(i, o);
    o += '\n';
  }
  o += "        </DataArray>\n";
}

void numbers(std::string& o, std::initializer_list<double> values) {
  bool first = true;
  for (double v : values) {
    if (!first) o += ' ';
    first = false;
    append_number(o, v);
  }
}

}  // namespace

std::string snapshot_vtp(const FloeArrays& f) {
  const std::size_t n = f.size();
  // the floes in id order, as the CSV snapshots list them
  const std::vector<std::uint32_t> slot = slots_by_id(f);
  const std::string count = std::to_string(n);
  std::string o;
  o.reserve(512 + n * 400);
  o += "<?xml version=\"1.0\"?>\n";
  o += "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  o += "  <PolyData>\n";
  o += "    <Piece NumberOfPoints=\"" + count + "\" NumberOfVerts=\"" + count +
       "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  o += "      <PointData Scalars=\"height\" Vectors=\"velocity\" Normals=\"normal\">\n";
  data_array(o, "Float64", "velocity", 3, n, [&](std::size_t i, std::string& s) {
    const Vec3& v = f.velocity[slot[i]];
    numbers(s, {v.x(), v.y(), v.z()});
  });
  data_array(o, "Float64", "height", 1, n,
             [&](std::size_t i, std::string& s) { append_number(s, f.position[slot[i]].z()); });
  data_array(o, "UInt32", "id", 1, n, [&](std::size_t i, std::string& s) { s += std::to_string(f.id[slot[i]]); });
  data_array(o, "Float64", "orientation", 4, n, [&](std::size_t i, std::string& s) {
    const Quat& q = f.orientation[slot[i]];
    numbers(s, {q.w(), q.x(), q.y(), q.z()});
  });
  data_array(o, "Float64", "normal", 3, n, [&](std::size_t i, std::string& s) {
    const Vec3 a = floe_axis(f.orientation[slot[i]]);
    numbers(s, {a.x(), a.y(), a.z()});
  });
  data_array(o, "Float64", "angular_velocity", 3, n, [&](std::size_t i, std::string& s) {
    const Vec3& w = f.angular_velocity[slot[i]];
    numbers(s, {w.x(), w.y(), w.z()});
  });
  o += "      </PointData>\n";
  o += "      <Points>\n";
  data_array(o, "Float64", "position", 3, n, [&](std::size_t i, std::string& s) {
    const Vec3& x = f.position[slot[i]];
    numbers(s, {x.x(), x.y(), x.z()});
  });
  o += "      </Points>\n";
  o += "      <Verts>\n";
  data_array(o, "Int64", "connectivity", 1, n, [](std::size_t i, std::string& s) { s += std::to_string(i); });
  data_array(o, "Int64", "offsets", 1, n, [](std::size_t i, std::string& s) { s += std::to_string(i + 1); });
  o += "      </Verts>\n";
  o += "    </Piece>\n";
  o += "  </PolyData>\n";
  o += "</VTKFile>\n";
  return o;
}

std::string pvd_entry(double t, const std::string& file) {
  std::string o = "    <DataSet timestep=\"";
  append_number(o, t);
  o += "\" group=\"\" part=\"0\" file=\"" + file + "\"/>\n";
  return o;
}

std::string pvd_text(const std::string& entries) {
  return "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <Collection>\n" +
         entries +
         "  </Collection>\n"
         "</VTKFile>\n";
}

}  // namespace pancake
