#include "engine/io/xdmf.h"

#include <H5Cpp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <optional>
#include <sstream>
#include <system_error>
#include <vector>

#include "engine/io/h5.h"

namespace graindem {
namespace {

namespace fs = std::filesystem;

struct DataInfo {
  std::vector<hsize_t> dims;
  bool integer = false;
  size_t precision = 8;
};

std::string Join(const std::vector<hsize_t>& v) {
  std::ostringstream o;
  for (size_t k = 0; k < v.size(); ++k) o << (k ? " " : "") << v[k];
  return o.str();
}

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// Builds DataItems that point into one HDF5 file; shapes and types come from the file itself.
class Items {
 public:
  Items(const H5::H5File& file, std::string file_ref) : file_(file), ref_(std::move(file_ref)) {}

  std::optional<DataInfo> Inspect(const std::string& path) const {
    if (!Exists(path)) return std::nullopt;
    H5::DataSet ds = file_.openDataSet(path);
    H5::DataSpace space = ds.getSpace();
    DataInfo info;
    info.dims.resize(static_cast<size_t>(space.getSimpleExtentNdims()));
    space.getSimpleExtentDims(info.dims.data());
    const H5T_class_t cls = ds.getTypeClass();
    if (cls != H5T_INTEGER && cls != H5T_FLOAT) return std::nullopt;
    info.integer = cls == H5T_INTEGER;
    info.precision = ds.getDataType().getSize();
    return info;
  }

  bool Exists(const std::string& path) const {
    return path != "/" && !path.empty() && h5::PathExists(file_, path) &&
           file_.childObjType(path) == H5O_TYPE_DATASET;
  }

  // The whole dataset.
  std::string Whole(const std::string& path, const DataInfo& info) const {
    return Heavy(path, info);
  }

  // A hyperslab: `start` and `count` per dimension of the dataset; the item has `result` dims.
  std::string Slab(const std::string& path, const DataInfo& info, const std::vector<hsize_t>& start,
                   const std::vector<hsize_t>& count, const std::vector<hsize_t>& result) const {
    std::vector<hsize_t> stride(start.size(), 1);
    std::ostringstream o;
    o << "<DataItem ItemType=\"HyperSlab\" Dimensions=\"" << Join(result)
      << "\" Type=\"HyperSlab\">"
      << "<DataItem Dimensions=\"3 " << start.size() << "\" Format=\"XML\">" << Join(start) << " "
      << Join(stride) << " " << Join(count) << "</DataItem>" << Heavy(path, info) << "</DataItem>";
    return o.str();
  }

  // Row `row` of the first dimension (e.g. frame f of [F, N, 3] → [N, 3]).
  std::string Row(const std::string& path, const DataInfo& info, hsize_t row) const {
    std::vector<hsize_t> start(info.dims.size(), 0), count = info.dims;
    start[0] = row;
    count[0] = 1;
    std::vector<hsize_t> result;
    for (size_t k = 1; k < info.dims.size(); ++k) result.push_back(info.dims[k]);
    if (result.empty()) result.push_back(1);
    return Slab(path, info, start, count, result);
  }

  // Rows [first, first + n) of the first dimension.
  std::string Rows(const std::string& path, const DataInfo& info, hsize_t first, hsize_t n) const {
    std::vector<hsize_t> start(info.dims.size(), 0), count = info.dims;
    start[0] = first;
    count[0] = n;
    return Slab(path, info, start, count, count);
  }

 private:
  std::string Heavy(const std::string& path, const DataInfo& info) const {
    std::ostringstream o;
    o << "<DataItem Dimensions=\"" << Join(info.dims) << "\" NumberType=\""
      << (info.integer ? "Int" : "Float") << "\" Precision=\"" << info.precision
      << "\" Format=\"HDF\">" << ref_ << ":" << path << "</DataItem>";
    return o.str();
  }

  const H5::H5File& file_;
  std::string ref_;
};

struct Attr {
  std::string name, type, center, item;  // type: Scalar | Vector | Matrix
};

std::string AttributeXml(const Attr& a) {
  return "<Attribute Name=\"" + a.name + "\" AttributeType=\"" + a.type + "\" Center=\"" +
         a.center + "\">" + a.item + "</Attribute>";
}

// One uniform grid. `topology`: Polyvertex | Polyline | Quadrilateral; `time` < 0: none.
std::string Grid(const std::string& name, const std::string& topology, hsize_t elements,
                 int nodes_per_element, const std::string& connectivity,
                 const std::string& geometry, const std::vector<Attr>& attributes, double time) {
  std::ostringstream o;
  o << "<Grid Name=\"" << name << "\" GridType=\"Uniform\">";
  if (time >= 0.0) o << "<Time Value=\"" << Number(time) << "\"/>";
  o << "<Topology TopologyType=\"" << topology << "\" NumberOfElements=\"" << elements
    << "\" NodesPerElement=\"" << nodes_per_element << "\">" << connectivity << "</Topology>";
  o << "<Geometry GeometryType=\"XYZ\">" << geometry << "</Geometry>";
  for (const Attr& a : attributes) o << AttributeXml(a);
  o << "</Grid>\n";
  return o.str();
}

std::string Temporal(const std::string& name, const std::vector<std::string>& grids) {
  std::string s =
      "<Grid Name=\"" + name + "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const std::string& g : grids) s += g;
  return s + "</Grid>\n";
}

std::string Spatial(const std::string& name, const std::vector<std::string>& grids) {
  std::string s =
      "<Grid Name=\"" + name + "\" GridType=\"Collection\" CollectionType=\"Spatial\">\n";
  for (const std::string& g : grids) s += g;
  return s + "</Grid>\n";
}

std::string Format(const H5::H5File& file) {
  H5::Group root = file.openGroup("/");
  if (!root.attrExists("format")) return {};
  return h5::ReadStringAttribute(root, "format");
}

// Adds a per-frame (row f) or static attribute if the dataset exists.
void AddRowAttr(const Items& it, std::vector<Attr>& attrs, const std::string& name,
                const std::string& path, hsize_t row, const std::string& center) {
  const auto info = it.Inspect(path);
  if (!info || info->dims.empty() || row >= info->dims[0]) return;
  const size_t last = info->dims.size() >= 3 ? info->dims.back() : 1;
  const std::string type = last == 3 ? "Vector" : (last == 1 ? "Scalar" : "Matrix");
  attrs.push_back({name, type, center, it.Row(path, *info, row)});
}

void AddWholeAttr(const Items& it, std::vector<Attr>& attrs, const std::string& name,
                  const std::string& path, hsize_t expected_rows, const std::string& center) {
  const auto info = it.Inspect(path);
  if (!info || info->dims.empty() || info->dims[0] != expected_rows) return;
  const size_t last = info->dims.size() >= 2 ? info->dims.back() : 1;
  const std::string type = last == 3 ? "Vector" : (last == 1 ? "Scalar" : "Matrix");
  attrs.push_back({name, type, center, it.Whole(path, *info)});
}

void AddRowsAttr(const Items& it, std::vector<Attr>& attrs, const std::string& name,
                 const std::string& path, hsize_t first, hsize_t n, const std::string& center) {
  const auto info = it.Inspect(path);
  if (!info || info->dims.empty() || first + n > info->dims[0]) return;
  const size_t last = info->dims.size() >= 2 ? info->dims.back() : 1;
  const std::string type = last == 3 ? "Vector" : (last == 1 ? "Scalar" : "Matrix");
  attrs.push_back({name, type, center, it.Rows(path, *info, first, n)});
}

// Polyvertex connectivity: the first n entries of an index dataset (values 0..n-1).
std::optional<std::string> PointConnectivity(const Items& it, const std::string& path, hsize_t n) {
  const auto info = it.Inspect(path);
  if (!info || info->dims.size() != 1 || info->dims[0] < n || !info->integer) return std::nullopt;
  if (info->dims[0] == n) return it.Whole(path, *info);
  return it.Slab(path, *info, {0}, {n}, {n});
}

// ---- scene run files -------------------------------------------------------------------------

std::string RunFileGrids(const H5::H5File& file, const Items& it) {
  const auto pos = it.Inspect("/trajectory/position_m");
  const auto time = it.Inspect("/trajectory/time_s");
  if (!pos || !time || pos->dims.size() != 3) return {};
  const std::vector<double> times = h5::ReadDoubles(file, "/trajectory/time_s");
  const hsize_t frames = pos->dims[0], n = pos->dims[1];
  const auto radius = it.Inspect("/members/radius_m");
  const hsize_t m = radius ? radius->dims[0] : 0;
  const auto member_pos = it.Inspect("/trajectory/member_position_m");
  std::string out;

  // Member spheres: world positions of clump members, or the bodies themselves for spheres.
  const auto member_conn = PointConnectivity(it, "/members/point_index", m);
  if (member_conn && (member_pos || m == n)) {
    std::vector<std::string> grids;
    for (hsize_t f = 0; f < frames; ++f) {
      std::vector<Attr> attrs;
      AddWholeAttr(it, attrs, "radius_m", "/members/radius_m", m, "Node");
      AddWholeAttr(it, attrs, "body", "/members/body", m, "Node");
      AddWholeAttr(it, attrs, "template", "/members/template", m, "Node");
      std::string geometry;
      if (member_pos) {
        geometry = it.Row("/trajectory/member_position_m", *member_pos, f);
        AddRowAttr(it, attrs, "velocity_m_s", "/trajectory/member_velocity_m_s", f, "Node");
      } else {
        geometry = it.Row("/trajectory/position_m", *pos, f);
        AddRowAttr(it, attrs, "velocity_m_s", "/trajectory/velocity_m_s", f, "Node");
      }
      grids.push_back(
          Grid("particles", "Polyvertex", m, 1, *member_conn, geometry, attrs, times[f]));
    }
    out += Temporal("particles", grids);
  }

  // Bodies: centres with orientation (quaternion and rotation vector).
  if (const auto conn = PointConnectivity(it, "/bodies/point_index", n)) {
    std::vector<std::string> grids;
    for (hsize_t f = 0; f < frames; ++f) {
      std::vector<Attr> attrs;
      AddRowAttr(it, attrs, "orientation_wxyz", "/trajectory/orientation_wxyz", f, "Node");
      AddRowAttr(it, attrs, "rotation_vector_rad", "/trajectory/rotation_vector_rad", f, "Node");
      AddRowAttr(it, attrs, "velocity_m_s", "/trajectory/velocity_m_s", f, "Node");
      AddRowAttr(it, attrs, "angular_velocity_rad_s", "/trajectory/angular_velocity_rad_s", f,
                 "Node");
      AddWholeAttr(it, attrs, "radius_m", "/bodies/radius_m", n, "Node");
      AddWholeAttr(it, attrs, "template", "/bodies/clump_type", n, "Node");
      AddWholeAttr(it, attrs, "mass_kg", "/bodies/mass_kg", n, "Node");
      grids.push_back(Grid("bodies", "Polyvertex", n, 1, *conn,
                           it.Row("/trajectory/position_m", *pos, f), attrs, times[f]));
    }
    out += Temporal("bodies", grids);
  }

  // Walls and plates as quads.
  const auto corners = it.Inspect("/trajectory/wall_corner_m");
  const auto quads = it.Inspect("/walls/quad_index");
  if (corners && quads && corners->dims.size() == 4 && corners->dims[0] == frames &&
      corners->dims[1] > 0 && quads->dims.size() == 2 && quads->dims[0] == corners->dims[1]) {
    const hsize_t w = corners->dims[1];
    std::vector<std::string> grids;
    for (hsize_t f = 0; f < frames; ++f) {
      std::vector<Attr> attrs;
      AddWholeAttr(it, attrs, "kind", "/walls/kind", w, "Cell");
      std::vector<hsize_t> start{f, 0, 0, 0}, count{1, w, 4, 3};
      grids.push_back(Grid("walls", "Quadrilateral", w, 4, it.Whole("/walls/quad_index", *quads),
                           it.Slab("/trajectory/wall_corner_m", *corners, start, count, {4 * w, 3}),
                           attrs, times[f]));
    }
    out += Temporal("walls", grids);
  }

  // Contacts as segments between centres; frames without contacts are left out.
  const auto segment = it.Inspect("/contacts/segment_m");
  const auto seg_index = it.Inspect("/contacts/segment_index");
  if (segment && seg_index && it.Exists("/contacts/frame_offset")) {
    const std::vector<std::int64_t> offset = h5::ReadInt64s(file, "/contacts/frame_offset");
    std::vector<std::string> grids;
    for (hsize_t f = 0; f + 1 < offset.size() && f < frames; ++f) {
      const auto first = static_cast<hsize_t>(offset[f]);
      const auto c = static_cast<hsize_t>(offset[f + 1] - offset[f]);
      if (c == 0 || first + c > segment->dims[0]) continue;
      std::vector<Attr> attrs;
      AddRowsAttr(it, attrs, "normal_force_N", "/contacts/normal_force_N", first, c, "Cell");
      AddRowsAttr(it, attrs, "tangential_force_N", "/contacts/tangential_force_N", first, c,
                  "Cell");
      AddRowsAttr(it, attrs, "mobilisation", "/contacts/mobilisation", first, c, "Cell");
      AddRowsAttr(it, attrs, "overlap_m", "/contacts/overlap_m", first, c, "Cell");
      AddRowsAttr(it, attrs, "normal", "/contacts/normal", first, c, "Cell");
      grids.push_back(
          Grid("force_chains", "Polyline", c, 2,
               it.Rows("/contacts/segment_index", *seg_index, first, c),
               it.Slab("/contacts/segment_m", *segment, {first, 0, 0}, {c, 2, 3}, {2 * c, 3}),
               attrs, times[f]));
    }
    if (!grids.empty()) out += Temporal("force_chains", grids);
  }
  return out;
}

// ---- specimen files ---------------------------------------------------------------------------

std::string SpecimenGrids(const Items& it) {
  std::string out;
  const auto member_pos = it.Inspect("/members/position_m");
  if (member_pos && member_pos->dims.size() == 2) {
    const hsize_t m = member_pos->dims[0];
    if (const auto conn = PointConnectivity(it, "/members/point_index", m)) {
      std::vector<Attr> attrs;
      AddWholeAttr(it, attrs, "radius_m", "/members/radius_m", m, "Node");
      AddWholeAttr(it, attrs, "body", "/members/body", m, "Node");
      AddWholeAttr(it, attrs, "template", "/members/shape", m, "Node");
      AddWholeAttr(it, attrs, "velocity_m_s", "/members/velocity_m_s", m, "Node");
      out += Grid("particles", "Polyvertex", m, 1, *conn,
                  it.Whole("/members/position_m", *member_pos), attrs, -1.0);
    }
  }
  const auto pos = it.Inspect("/bodies/position_m");
  if (pos && pos->dims.size() == 2) {
    const hsize_t n = pos->dims[0];
    if (const auto conn = PointConnectivity(it, "/bodies/point_index", n)) {
      std::vector<Attr> attrs;
      AddWholeAttr(it, attrs, "orientation_wxyz", "/bodies/orientation_wxyz", n, "Node");
      AddWholeAttr(it, attrs, "rotation_vector_rad", "/bodies/rotation_vector_rad", n, "Node");
      AddWholeAttr(it, attrs, "velocity_m_s", "/bodies/velocity_m_s", n, "Node");
      AddWholeAttr(it, attrs, "template", "/bodies/shape", n, "Node");
      AddWholeAttr(it, attrs, "volume_m3", "/bodies/volume_m3", n, "Node");
      out += Grid("bodies", "Polyvertex", n, 1, *conn, it.Whole("/bodies/position_m", *pos), attrs,
                  -1.0);
    }
  }
  const auto corners = it.Inspect("/walls/corner_m");
  const auto quads = it.Inspect("/walls/quad_index");
  if (corners && quads && corners->dims.size() == 3 && corners->dims[0] > 0) {
    const hsize_t w = corners->dims[0];
    std::vector<Attr> attrs;
    AddWholeAttr(it, attrs, "kind", "/walls/kind", w, "Cell");
    out +=
        Grid("walls", "Quadrilateral", w, 4, it.Whole("/walls/quad_index", *quads),
             it.Slab("/walls/corner_m", *corners, {0, 0, 0}, {w, 4, 3}, {4 * w, 3}), attrs, -1.0);
  }
  return out;
}

// ---- direct shear results ---------------------------------------------------------------------

struct Snapshot {
  std::string name;
  double ratio = 0.0;
};

std::vector<Snapshot> Snapshots(const H5::H5File& file, const std::string& group) {
  std::vector<Snapshot> out;
  if (!file.nameExists(group)) return out;
  H5::Group g = file.openGroup(group);
  for (hsize_t k = 0; k < g.getNumObjs(); ++k) {
    const std::string name = g.getObjnameByIdx(k);
    H5::Group s = g.openGroup(name);
    if (!s.attrExists("shear_ratio")) continue;
    out.push_back({name, h5::ReadDoubleAttribute(s, "shear_ratio")});
  }
  std::sort(out.begin(), out.end(),
            [](const Snapshot& a, const Snapshot& b) { return a.ratio < b.ratio; });
  return out;
}

// The bodies and force chains of one snapshot (`base` = its force_chains group), or nothing.
std::vector<std::string> SnapshotGrids(const Items& it, const std::string& base,
                                       const std::string& tag, double time) {
  std::vector<std::string> out;
  const auto pos = it.Inspect(base + "/body_position_m");
  if (pos && pos->dims.size() == 2) {
    const hsize_t n = pos->dims[0];
    if (const auto conn = PointConnectivity(it, base + "/body_point_index", n)) {
      out.push_back(Grid("bodies" + tag, "Polyvertex", n, 1, *conn,
                         it.Whole(base + "/body_position_m", *pos), {}, time));
    }
  }
  const auto segment = it.Inspect(base + "/segment_m");
  const auto seg_index = it.Inspect(base + "/segment_index");
  if (segment && seg_index && segment->dims.size() == 3 && segment->dims[0] > 0) {
    const hsize_t c = segment->dims[0];
    std::vector<Attr> attrs;
    AddWholeAttr(it, attrs, "normal_force_N", base + "/normal_force_n", c, "Cell");
    AddWholeAttr(it, attrs, "tangential_force_N", base + "/tangential_force_n", c, "Cell");
    AddWholeAttr(it, attrs, "mobilisation", base + "/mobilisation", c, "Cell");
    AddWholeAttr(it, attrs, "strong", base + "/strong", c, "Cell");
    AddWholeAttr(it, attrs, "normal", base + "/normal", c, "Cell");
    out.push_back(Grid(
        "force_chains" + tag, "Polyline", c, 2, it.Whole(base + "/segment_index", *seg_index),
        it.Slab(base + "/segment_m", *segment, {0, 0, 0}, {c, 2, 3}, {2 * c, 3}), attrs, time));
  }
  return out;
}

// `prefix` is "" for a shear result file, "/tests/test_k" inside a campaign.
std::string ShearGrids(const H5::H5File& file, const Items& it, const std::string& prefix,
                       const std::string& tag) {
  std::string out;
  std::vector<std::string> bodies, chains;
  for (const Snapshot& s : Snapshots(file, prefix + "/snapshots")) {
    const std::string base = prefix + "/snapshots/" + s.name + "/force_chains";
    if (s.name == "peak") {
      // The peak is its own (static) block: its ratio may equal a saved ratio.
      const std::vector<std::string> g = SnapshotGrids(it, base, "", -1.0);
      if (!g.empty()) out += Spatial("peak" + tag, g);
      continue;
    }
    for (const std::string& g : SnapshotGrids(it, base, "", s.ratio)) {
      (g.find("Name=\"bodies") != std::string::npos ? bodies : chains).push_back(g);
    }
  }
  if (!bodies.empty()) out = Temporal("bodies" + tag, bodies) + out;
  if (!chains.empty()) out = Temporal("force_chains" + tag, chains) + out;
  return out;
}

// ---- template libraries -----------------------------------------------------------------------

std::string TemplateGrids(const H5::H5File& file, const Items& it) {
  std::vector<std::string> grids;
  if (!file.nameExists("/templates")) return {};
  H5::Group g = file.openGroup("/templates");
  for (hsize_t k = 0; k < g.getNumObjs(); ++k) {
    const std::string name = g.getObjnameByIdx(k);
    const std::string path = "/templates/" + name + "/spheres";
    const auto info = it.Inspect(path);
    if (!info || info->dims.size() != 2 || info->dims[1] != 4 || info->dims[0] == 0) continue;
    const hsize_t s = info->dims[0];
    // A template has tens of spheres: its point connectivity is written inline.
    std::string conn = "<DataItem Dimensions=\"" + std::to_string(s) +
                       "\" NumberType=\"Int\" Precision=\"8\" Format=\"XML\">";
    std::vector<hsize_t> iota(s);
    std::iota(iota.begin(), iota.end(), hsize_t{0});
    conn += Join(iota) + "</DataItem>";
    std::vector<Attr> attrs{
        {"radius_m", "Scalar", "Node", it.Slab(path, *info, {0, 3}, {s, 1}, {s})}};
    grids.push_back(Grid(name, "Polyvertex", s, 1, conn,
                         it.Slab(path, *info, {0, 0}, {s, 3}, {s, 3}), attrs, -1.0));
  }
  return grids.empty() ? std::string() : Spatial("templates", grids);
}

}  // namespace

std::string XdmfSidecarPath(const std::string& h5_path) {
  const fs::path p(h5_path);
  if (p.extension() == ".h5") return fs::path(p).replace_extension(".xdmf").string();
  return h5_path + ".xdmf";
}

Status WriteXdmfSidecar(const std::string& h5_path) {
  std::error_code ec;
  if (!fs::is_regular_file(h5_path, ec))
    return NotFound("xdmf: file '" + h5_path + "' does not exist");
  H5::Exception::dontPrint();
  std::string body, format;
  try {
    H5::H5File file(h5_path, H5F_ACC_RDONLY);
    format = Format(file);
    Items it(file, fs::path(h5_path).filename().string());
    if (format == "graindem.run") {
      body = RunFileGrids(file, it);
    } else if (format == "graindem.specimen") {
      body = SpecimenGrids(it);
    } else if (format == "graindem.direct_shear") {
      body = ShearGrids(file, it, "", "");
    } else if (format == "graindem.direct_shear_campaign") {
      if (file.nameExists("/tests")) {
        H5::Group tests = file.openGroup("/tests");
        for (hsize_t k = 0; k < tests.getNumObjs(); ++k) {
          const std::string name = tests.getObjnameByIdx(k);
          body += ShearGrids(file, it, "/tests/" + name, "_" + name);
        }
      }
    } else if (format == "graindem.template_library") {
      body = TemplateGrids(file, it);
    } else {
      return InvalidArgument("xdmf: '" + h5_path + "' is not a graindem result file (format '" +
                             format +
                             "'; expected graindem.run, graindem.specimen, graindem.direct_shear, "
                             "graindem.direct_shear_campaign or graindem.template_library)");
    }
  } catch (const H5::Exception& e) {
    return InvalidArgument("xdmf: cannot read '" + h5_path + "' as HDF5: " + e.getDetailMsg());
  }
  const std::string target = XdmfSidecarPath(h5_path);
  const std::string tmp = target + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) return Internal("xdmf: cannot write '" + tmp + "'");
    out << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
        << "<!-- ParaView sidecar of " << fs::path(h5_path).filename().string() << " (" << format
        << "); see docs/visualisation.md -->\n"
        << "<Xdmf Version=\"3.0\">\n<Domain>\n"
        << body << "</Domain>\n</Xdmf>\n";
    out.close();
    if (!out) {
      fs::remove(tmp, ec);
      return Internal("xdmf: writing '" + tmp + "' failed");
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    return Internal("xdmf: cannot rename to '" + target + "': " + ec.message());
  }
  return Status::Ok();
}

std::array<Vec3, 4> WallQuadCorners(const Wall& w, const Vec3& box_lo, const Vec3& box_hi) {
  Vec3 u = w.axis_u, c = w.point;
  double hu = w.half_u, hv = w.half_v;
  if (w.kind == WallKind::kPlane) {
    const Vec3 n = w.normal.normalized();
    const Vec3 centre = 0.5 * (box_lo + box_hi), half = 0.5 * (box_hi - box_lo);
    c = centre - (centre - w.point).dot(n) * n;
    int axis = -1;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(n[k]) > 1.0 - 1e-12) axis = k;
    }
    if (axis >= 0) {
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      u = Vec3::Unit(a);
      hu = half[a];
      // v = n × u lies along ±b.
      hv = half[b];
    } else {
      const Vec3 seed = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
      u = (seed - seed.dot(n) * n).normalized();
      hu = hv = half.norm();
    }
    if (!(hu > 0.0)) hu = std::max(half.norm(), 1e-9);
    if (!(hv > 0.0)) hv = std::max(half.norm(), 1e-9);
  }
  const Vec3 v = w.normal.normalized().cross(u);
  return {c - hu * u - hv * v, c + hu * u - hv * v, c + hu * u + hv * v, c - hu * u + hv * v};
}

Vec3 RotationVector(const Quat& q) {
  const Quat p = q.w() < 0.0 ? Quat(-q.w(), -q.x(), -q.y(), -q.z()) : q;
  const Eigen::AngleAxisd aa(p.normalized());
  return aa.axis() * aa.angle();
}

}  // namespace graindem
