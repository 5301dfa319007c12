#include "vtk_output.hpp"

#include <map>
#include <string>
#include <system_error>

#include <fmt/format.h>

#include "outputs.hpp"

namespace cemcd::cli {
namespace fs = std::filesystem;

namespace {

const char* const kHead = "<?xml version=\"1.0\"?>\n";

std::string array_open(const char* type, const char* name, int components = 1) {
  if (components > 1)
    return fmt::format("        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"ascii\">\n",
                       type, name, components);
  return fmt::format("        <DataArray type=\"{}\" Name=\"{}\" format=\"ascii\">\n", type, name);
}
const char* const kArrayClose = "\n        </DataArray>\n";

// Values separated by spaces, a line break every 6.
template <class T, class F>
std::string values(const std::vector<T>& items, F f) {
  std::string out = "          ";
  for (std::size_t k = 0; k < items.size(); ++k) {
    if (k) out += (k % 6 == 0) ? "\n          " : " ";
    out += f(items[k]);
  }
  return out;
}

std::string num(double v) { return fmt::format("{}", v); }

// A PolyData file up to its piece's first data section.
std::string polydata_open(std::size_t points, std::size_t verts, std::size_t lines) {
  std::string s = kHead;
  s += "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <PolyData>\n";
  s += fmt::format(
      "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"{}\" NumberOfStrips=\"0\" "
      "NumberOfPolys=\"0\">\n",
      points, verts, lines);
  return s;
}
const char* const kPolyDataClose = "    </Piece>\n  </PolyData>\n</VTKFile>\n";

// The connectivity and offsets of n cells of `per` consecutive points each
// (cell k: points per k ... per k + per - 1).
std::string cells(std::size_t n, std::size_t per) {
  std::vector<std::size_t> index(n);
  for (std::size_t k = 0; k < n; ++k) index[k] = k;
  std::string s = array_open("Int32", "connectivity") + values(index, [per](std::size_t k) {
                    std::string c = std::to_string(per * k);
                    for (std::size_t q = 1; q < per; ++q) c += " " + std::to_string(per * k + q);
                    return c;
                  }) + kArrayClose;
  s += array_open("Int32", "offsets") + values(index, [per](std::size_t k) { return std::to_string(per * (k + 1)); }) +
       kArrayClose;
  return s;
}

std::string frame_name(const char* what, std::int64_t step) { return fmt::format("{}_{}.vtp", what, step); }

void write_file(const fs::path& path, const std::string& text) {
  AtomicFile f(path);
  f.stream() << text;
  f.commit();
}

std::string disks_vtp(const World& world) {
  const std::vector<DiskView> disks = world.disks();
  std::map<std::int32_t, int> bonds;
  for (const ContactView& c : world.contacts()) {
    if (!c.bonded) continue;
    ++bonds[c.i];
    if (c.j >= 0) ++bonds[c.j];
  }
  const std::size_t n = disks.size();
  std::string s = polydata_open(n, n, 0);
  s += "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  s += array_open("Float64", "radius") + values(disks, [](const DiskView& d) { return num(d.r); }) + kArrayClose;
  s += array_open("Int32", "id") + values(disks, [](const DiskView& d) { return std::to_string(d.id); }) +
       kArrayClose;
  s += array_open("Float64", "velocity", 3) +
       values(disks, [](const DiskView& d) { return num(d.vx) + " " + num(d.vy) + " 0"; }) + kArrayClose;
  s += array_open("Float64", "omega") + values(disks, [](const DiskView& d) { return num(d.w); }) + kArrayClose;
  s += array_open("Float64", "theta") + values(disks, [](const DiskView& d) { return num(d.theta); }) +
       kArrayClose;
  s += array_open("Int32", "n_bonds") + values(disks, [&](const DiskView& d) {
         const auto it = bonds.find(d.id);
         return std::to_string(it == bonds.end() ? 0 : it->second);
       }) + kArrayClose;
  s += "      </PointData>\n      <Points>\n";
  s += array_open("Float64", "points", 3) +
       values(disks, [](const DiskView& d) { return num(d.x) + " " + num(d.y) + " 0"; }) + kArrayClose;
  s += "      </Points>\n      <Verts>\n" + cells(n, 1) + "      </Verts>\n" + kPolyDataClose;
  return s;
}

std::string contacts_vtp(const World& world) {
  const std::vector<DiskView> disks = world.disks();  // by id
  std::map<std::int32_t, Vec2> centre;
  for (const DiskView& d : disks) centre[d.id] = {d.x, d.y};
  const std::vector<ContactView> contacts = world.contacts();
  const std::size_t m = contacts.size();
  std::string s = polydata_open(2 * m, 0, m);
  s += "      <CellData Scalars=\"fn\">\n";
  s += array_open("Float64", "fn") + values(contacts, [](const ContactView& c) { return num(c.fn); }) + kArrayClose;
  s += array_open("Float64", "ft") + values(contacts, [](const ContactView& c) { return num(c.ft); }) + kArrayClose;
  s += array_open("Float64", "m") + values(contacts, [](const ContactView& c) { return num(c.m); }) + kArrayClose;
  s += array_open("Int32", "bonded") +
       values(contacts, [](const ContactView& c) { return std::string(c.bonded ? "1" : "0"); }) + kArrayClose;
  s += array_open("Int32", "i") + values(contacts, [](const ContactView& c) { return std::to_string(c.i); }) +
       kArrayClose;
  s += array_open("Int32", "j") + values(contacts, [](const ContactView& c) { return std::to_string(c.j); }) +
       kArrayClose;
  s += "      </CellData>\n      <Points>\n";
  s += array_open("Float64", "points", 3) + values(contacts, [&](const ContactView& c) {
         const Vec2 a = centre.at(c.i);
         // Walls: branch = 2 (contact point - centre), so half of it ends at the contact point.
         const Vec2 b = c.j >= 0 ? a + c.branch : a + 0.5 * c.branch;
         return num(a.x) + " " + num(a.y) + " 0 " + num(b.x) + " " + num(b.y) + " 0";
       }) + kArrayClose;
  s += "      </Points>\n      <Lines>\n" + cells(m, 2) + "      </Lines>\n" + kPolyDataClose;
  return s;
}

std::string collection(const char* what, const std::vector<VtkFrame>& frames) {
  std::string s = kHead;
  s += "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n";
  for (const VtkFrame& f : frames)
    s += fmt::format("    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n", num(f.time_s),
                     frame_name(what, f.step));
  s += "  </Collection>\n</VTKFile>\n";
  return s;
}

}  // namespace

void write_vtk_frame(const fs::path& out_dir, const World& world) {
  const fs::path dir = out_dir / "vtk";
  fs::create_directories(dir);
  write_file(dir / frame_name("disks", world.step_index()), disks_vtp(world));
  write_file(dir / frame_name("contacts", world.step_index()), contacts_vtp(world));
}

void write_vtk_collections(const fs::path& out_dir, const std::vector<VtkFrame>& frames) {
  const fs::path dir = out_dir / "vtk";
  fs::create_directories(dir);
  write_file(dir / "disks.pvd", collection("disks", frames));
  write_file(dir / "contacts.pvd", collection("contacts", frames));
}

void remove_vtk_files(const fs::path& out_dir) {
  const fs::path dir = out_dir / "vtk";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  std::vector<fs::path> doomed;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    const bool frame = (name.rfind("disks_", 0) == 0 || name.rfind("contacts_", 0) == 0) &&
                       e.path().extension() == ".vtp";
    if (frame || name == "disks.pvd" || name == "contacts.pvd") doomed.push_back(e.path());
  }
  for (const fs::path& p : doomed) fs::remove(p, ec);
}

}  // namespace cemcd::cli
