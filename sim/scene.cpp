#include "sim/scene.hpp"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "estimator/detail/yaml_reader.hpp"
#include "estimator/error.hpp"
#include "sim/rng.hpp"

namespace mrio::sim {

namespace fs = std::filesystem;
using detail::YamlReader;

void Scene::add_triangle(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c, int object) {
  const int base = static_cast<int>(vertices.size());
  vertices.push_back(a);
  vertices.push_back(b);
  vertices.push_back(c);
  triangles.emplace_back(base, base + 1, base + 2);
  triangle_object.push_back(object);
}

namespace {

void add_quad(Scene& s, const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
              const Eigen::Vector3f& d, int object) {
  s.add_triangle(a, b, c, object);
  s.add_triangle(a, c, d, object);
}

// An oriented box: centre, full sizes, yaw about z.
void add_box(Scene& s, const Eigen::Vector3d& center, const Eigen::Vector3d& size, double yaw, int object) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Vector3f c[8];
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(),
                                 (i & 4 ? 0.5 : -0.5) * size.z());
    c[i] = (center + R * corner).cast<float>();
  }
  const int faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  for (const auto& f : faces) add_quad(s, c[f[0]], c[f[1]], c[f[2]], c[f[3]], object);
}

void add_cylinder(Scene& s, const Eigen::Vector2d& center, double radius, double z0, double z1, int segments,
                  int object) {
  for (int i = 0; i < segments; ++i) {
    const double a0 = 2.0 * M_PI * i / segments, a1 = 2.0 * M_PI * (i + 1) / segments;
    const Eigen::Vector3f p0(static_cast<float>(center.x() + radius * std::cos(a0)),
                             static_cast<float>(center.y() + radius * std::sin(a0)), static_cast<float>(z0));
    const Eigen::Vector3f p1(static_cast<float>(center.x() + radius * std::cos(a1)),
                             static_cast<float>(center.y() + radius * std::sin(a1)), static_cast<float>(z0));
    const Eigen::Vector3f q0(p0.x(), p0.y(), static_cast<float>(z1)), q1(p1.x(), p1.y(), static_cast<float>(z1));
    add_quad(s, p0, p1, q1, q0, object);
    const Eigen::Vector3f b(static_cast<float>(center.x()), static_cast<float>(center.y()), static_cast<float>(z0));
    const Eigen::Vector3f t(b.x(), b.y(), static_cast<float>(z1));
    s.add_triangle(b, p1, p0, object);
    s.add_triangle(t, q0, q1, object);
  }
}

class SceneLoader {
 public:
  explicit SceneLoader(const std::string& path) : y_(path), dir_(fs::path(path).parent_path()) { scene_.file = path; }

  Scene load() {
    const YAML::Node& root = y_.root();
    y_.check_keys(root, "", {"name", "description", "materials", "floor", "ceiling", "objects", "scatterer_seed"});
    const long long seed = y_.get_int(root, "scatterer_seed", "", 1);
    scene_.name = y_.get_string(root, "name", "", "", true);
    load_materials(y_.child(root, "materials", "", true));
    if (YAML::Node objs = y_.child(root, "objects", "", true)) {
      if (!objs.IsSequence()) {
        y_.error(objs, "objects", "expected a list of objects");
      } else {
        for (std::size_t i = 0; i < objs.size(); ++i) load_object(objs[i], "objects[" + std::to_string(i) + "]");
      }
    }
    // Floor and ceiling span the objects' footprint with a margin, so they never end inside the room.
    compute_bounds();
    const Eigen::Vector3d lo = scene_.bounds_min - Eigen::Vector3d(1.0, 1.0, 0.0);
    const Eigen::Vector3d hi = scene_.bounds_max + Eigen::Vector3d(1.0, 1.0, 0.0);
    for (const char* key : {"floor", "ceiling"}) {
      if (YAML::Node n = y_.child(root, key, "", false)) {
        y_.check_keys(n, key, {"material", "z"});
        const int mat = material_ref(n, key);
        const double z = y_.get_double(n, "z", key, std::string(key) == "floor" ? 0.0 : 3.0, true);
        const int obj = add_object(key, key, mat);
        const Eigen::Vector3f a(static_cast<float>(lo.x()), static_cast<float>(lo.y()), static_cast<float>(z));
        const Eigen::Vector3f b(static_cast<float>(hi.x()), static_cast<float>(lo.y()), static_cast<float>(z));
        const Eigen::Vector3f c(static_cast<float>(hi.x()), static_cast<float>(hi.y()), static_cast<float>(z));
        const Eigen::Vector3f d(static_cast<float>(lo.x()), static_cast<float>(hi.y()), static_cast<float>(z));
        add_quad(scene_, a, b, c, d, obj);
      }
    }
    y_.finish();
    if (scene_.triangles.empty()) throw ParseError(scene_.file, 0, "scene has no geometry");
    compute_bounds();
    place_scatterers(static_cast<std::uint64_t>(seed));
    return std::move(scene_);
  }

 private:
  void load_materials(const YAML::Node& mats) {
    if (!mats) return;
    if (!mats.IsMap() || mats.size() == 0) {
      y_.error(mats, "materials", "expected a non-empty mapping of material names to properties");
      return;
    }
    for (const auto& kv : mats) {
      const auto key = y_.key_name(kv.first, "materials");
      if (!key) continue;
      const std::string& name = *key;
      const std::string path = "materials." + name;
      Material m;
      m.name = name;
      y_.check_keys(
          kv.second, path,
          {"reflectivity", "specular", "roughness_deg", "roughness_mm", "scatterers_per_m2", "scatterer_rcs_dbsm"});
      m.reflectivity = y_.get_double(kv.second, "reflectivity", path, m.reflectivity, true);
      m.specular = y_.get_double(kv.second, "specular", path, m.specular, true);
      m.roughness_deg = y_.get_double(kv.second, "roughness_deg", path, m.roughness_deg);
      m.roughness_mm = y_.get_double(kv.second, "roughness_mm", path, m.roughness_mm);
      if (m.roughness_mm < 0.0) y_.error(YamlReader::at(kv.second, "roughness_mm"), path + ".roughness_mm", "must be >= 0");
      m.scatterers_per_m2 = y_.get_double(kv.second, "scatterers_per_m2", path, 0.0);
      m.scatterer_rcs_dbsm = y_.get_double(kv.second, "scatterer_rcs_dbsm", path, m.scatterer_rcs_dbsm);
      if (m.scatterers_per_m2 < 0.0 || m.scatterers_per_m2 > 100.0)
        y_.error(YamlReader::at(kv.second, "scatterers_per_m2"), path + ".scatterers_per_m2", "must be in [0, 100]");
      if (m.reflectivity < 0.0) y_.error(YamlReader::at(kv.second, "reflectivity"), path + ".reflectivity", "must be >= 0");
      if (m.specular < 0.0 || m.specular > 1.0)
        y_.error(YamlReader::at(kv.second, "specular"), path + ".specular", "must be in [0, 1]");
      if (m.roughness_deg <= 0.0 && YamlReader::at(kv.second, "roughness_deg"))
        y_.error(YamlReader::at(kv.second, "roughness_deg"), path + ".roughness_deg", "must be > 0");
      material_index_[name] = static_cast<int>(scene_.materials.size());
      scene_.materials.push_back(m);
    }
  }

  // The index of the material `n` names; on any error (recorded) 0, which finish() never lets be used.
  int material_ref(const YAML::Node& n, const std::string& path) {
    if (!YamlReader::at(n, "material")) {
      y_.get_string(n, "material", path, "", true);  // records the missing key
      return 0;
    }
    const std::string name = y_.get_string(n, "material", path, "");
    auto it = material_index_.find(name);
    if (it == material_index_.end()) {
      y_.error(YamlReader::at(n, "material"), path + ".material", "unknown material '" + name + "'");
      return 0;
    }
    return it->second;
  }

  int add_object(const std::string& name, const std::string& type, int material) {
    scene_.objects.push_back({name, type, material});
    return static_cast<int>(scene_.objects.size()) - 1;
  }

  void load_object(const YAML::Node& n, const std::string& path) {
    if (!n.IsMap()) {
      y_.error(n, path, "expected a mapping with a 'type'");
      return;
    }
    const std::string type = y_.get_string(n, "type", path, "", true);
    const std::string name = y_.get_string(n, "name", path, path);
    const int mat = material_ref(n, path);
    const std::size_t before = scene_.triangles.size();
    if (type == "wall") {
      y_.check_keys(n, path, {"type", "name", "material", "from", "to", "height", "z"});
      auto from = y_.get_vector(n, "from", path, 2, true);
      auto to = y_.get_vector(n, "to", path, 2, true);
      const double h = y_.get_double(n, "height", path, 3.0, true);
      const double z = y_.get_double(n, "z", path, 0.0);
      if (h <= 0.0) y_.error(YamlReader::at(n, "height"), path + ".height", "must be > 0");
      if (from && to) {
        if (((*from) - (*to)).norm() < 1e-6) y_.error(YamlReader::at(n, "to"), path + ".to", "wall has zero length");
        const int obj = add_object(name, type, mat);
        const auto P = [&](const Eigen::VectorXd& xy, double zz) {
          return Eigen::Vector3f(static_cast<float>(xy[0]), static_cast<float>(xy[1]), static_cast<float>(zz));
        };
        add_quad(scene_, P(*from, z), P(*to, z), P(*to, z + h), P(*from, z + h), obj);
      }
    } else if (type == "box") {
      y_.check_keys(n, path, {"type", "name", "material", "center", "size", "yaw_deg"});
      auto c = y_.get_vector(n, "center", path, 3, true);
      auto s = y_.get_vector(n, "size", path, 3, true);
      const double yaw = y_.get_double(n, "yaw_deg", path, 0.0) * M_PI / 180.0;
      if (s && (s->array() <= 0.0).any()) y_.error(YamlReader::at(n, "size"), path + ".size", "sizes must be > 0");
      if (c && s) add_box(scene_, *c, *s, yaw, add_object(name, type, mat));
    } else if (type == "cylinder") {
      y_.check_keys(n, path, {"type", "name", "material", "center", "radius", "z", "segments"});
      auto c = y_.get_vector(n, "center", path, 2, true);
      auto z = y_.get_vector(n, "z", path, 2, true);
      const double r = y_.get_double(n, "radius", path, 0.1, true);
      const long long seg = y_.get_int(n, "segments", path, 16);
      if (r <= 0.0) y_.error(YamlReader::at(n, "radius"), path + ".radius", "must be > 0");
      if (seg < 3 || seg > 256) y_.error(YamlReader::at(n, "segments"), path + ".segments", "must be in 3..256");
      if (z && (*z)[1] <= (*z)[0]) y_.error(YamlReader::at(n, "z"), path + ".z", "expected [z_min, z_max] with z_max > z_min");
      if (c && z && r > 0.0 && seg >= 3 && seg <= 256)
        add_cylinder(scene_, Eigen::Vector2d((*c)[0], (*c)[1]), r, (*z)[0], (*z)[1], static_cast<int>(seg),
                     add_object(name, type, mat));
    } else if (type == "mesh") {
      y_.check_keys(n, path, {"type", "name", "material", "file", "position", "yaw_deg", "scale"});
      const std::string file = y_.get_string(n, "file", path, "", true);
      auto pos = y_.get_vector(n, "position", path, 3, false);
      const double yaw = y_.get_double(n, "yaw_deg", path, 0.0) * M_PI / 180.0;
      const double scale = y_.get_double(n, "scale", path, 1.0);
      if (!file.empty())
        load_obj(n, path, file, pos ? Eigen::Vector3d(*pos) : Eigen::Vector3d::Zero(), yaw, scale, mat, name);
    } else if (!type.empty()) {
      y_.error(YamlReader::at(n, "type"), path + ".type", "unknown object type '" + type + "' (wall, box, cylinder, mesh)");
    }
    (void)before;
  }

  void load_obj(const YAML::Node& n, const std::string& path, const std::string& file, const Eigen::Vector3d& pos,
                double yaw, double scale, int mat, const std::string& name) {
    const fs::path full = fs::path(file).is_absolute() ? fs::path(file) : dir_ / file;
    tinyobj::ObjReaderConfig cfg;
    cfg.triangulate = true;
    cfg.vertex_color = false;
    tinyobj::ObjReader reader;
    if (!reader.ParseFromFile(full.string(), cfg)) {
      y_.error(YamlReader::at(n, "file"), path + ".file", "cannot load OBJ '" + full.string() + "': " + reader.Error());
      return;
    }
    const auto& attrib = reader.GetAttrib();
    const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const int obj = add_object(name, "mesh", mat);
    std::size_t count = 0;
    const std::size_t n_vertices = attrib.vertices.size() / 3;
    for (const auto& shape : reader.GetShapes()) {
      const auto& idx = shape.mesh.indices;
      for (std::size_t f = 0; f + 2 < idx.size(); f += 3) {
        Eigen::Vector3f v[3];
        for (int k = 0; k < 3; ++k) {
          const int vi = idx[f + k].vertex_index;
          // tinyobjloader passes an index outside the vertex list through (resolved negative indices too).
          if (vi < 0 || static_cast<std::size_t>(vi) >= n_vertices) {
            y_.error(YamlReader::at(n, "file"), path + ".file",
                     "OBJ '" + full.string() + "': face " + std::to_string(f / 3 + 1) + " of shape '" + shape.name +
                         "' uses vertex " + std::to_string(vi + 1) + " of " + std::to_string(n_vertices));
            return;
          }
          const Eigen::Vector3d p(attrib.vertices[3 * vi], attrib.vertices[3 * vi + 1], attrib.vertices[3 * vi + 2]);
          v[k] = (pos + R * (scale * p)).cast<float>();
        }
        scene_.add_triangle(v[0], v[1], v[2], obj);
        ++count;
      }
    }
    if (count == 0) y_.error(YamlReader::at(n, "file"), path + ".file", "OBJ '" + full.string() + "' has no faces");
  }

  // Poisson-many scatterers per triangle, uniform on it, from one seeded stream in triangle order.
  void place_scatterers(std::uint64_t seed) {
    Rng rng(derive_seed(seed, 301));
    for (std::size_t i = 0; i < scene_.triangles.size(); ++i) {
      const Material& m = scene_.materials[scene_.objects[scene_.triangle_object[i]].material];
      if (m.scatterers_per_m2 <= 0.0) continue;
      const auto& t = scene_.triangles[i];
      const Eigen::Vector3f a = scene_.vertices[t[0]], b = scene_.vertices[t[1]], c = scene_.vertices[t[2]];
      const Eigen::Vector3f cr = (b - a).cross(c - a);
      const double area = 0.5 * cr.norm();
      if (area < 1e-9) continue;
      const int n = rng.poisson(area * m.scatterers_per_m2);
      for (int k = 0; k < n; ++k) {
        double u = rng.uniform(), v = rng.uniform();
        if (u + v > 1.0) u = 1.0 - u, v = 1.0 - v;
        PointScatterer ps;
        ps.normal = cr.normalized();
        ps.p_world = a + static_cast<float>(u) * (b - a) + static_cast<float>(v) * (c - a);
        ps.rcs_m2 = static_cast<float>(std::pow(10.0, (m.scatterer_rcs_dbsm + rng.normal(6.0)) / 10.0));
        ps.object = scene_.triangle_object[i];
        scene_.scatterers.push_back(ps);
      }
    }
  }

  void compute_bounds() {
    if (scene_.vertices.empty()) return;
    Eigen::Vector3d lo = scene_.vertices[0].cast<double>(), hi = lo;
    for (const auto& v : scene_.vertices) {
      lo = lo.cwiseMin(v.cast<double>());
      hi = hi.cwiseMax(v.cast<double>());
    }
    scene_.bounds_min = lo;
    scene_.bounds_max = hi;
  }

  YamlReader y_;
  fs::path dir_;
  Scene scene_;
  std::map<std::string, int> material_index_;
};

}  // namespace

std::vector<std::array<Eigen::Vector2d, 2>> outline_edges(const Scene& scene, float max_z) {
  std::vector<std::array<Eigen::Vector2d, 2>> out;
  for (const auto& t : scene.triangles) {
    const Eigen::Vector3f a = scene.vertices[t[0]], b = scene.vertices[t[1]], c = scene.vertices[t[2]];
    const Eigen::Vector3f n = (b - a).cross(c - a);
    if (n.norm() < 1e-9f || std::fabs(n.normalized().z()) > 0.9f) continue;  // floors, ceilings, table tops
    if (std::min({a.z(), b.z(), c.z()}) > max_z) continue;
    const Eigen::Vector3f* v[3] = {&a, &b, &c};
    for (int k = 0; k < 3; ++k)
      out.push_back({v[k]->head<2>().cast<double>(), v[(k + 1) % 3]->head<2>().cast<double>()});
  }
  return out;
}

Scene load_scene(const std::string& path) {
  return SceneLoader(path).load();
}

}  // namespace mrio::sim
