#pragma once
/// Scenes for the radar simulator: materials and objects (walls, boxes, cylinders, OBJ meshes, floor and
/// ceiling) turned into one triangle soup with a surface id per triangle. No Embree here.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace mrio::sim {

/// How a surface returns 77 GHz energy.
struct Material {
  std::string name;
  double reflectivity = 0.3;          ///< backscatter coefficient at normal incidence, diffuse part [m^2/m^2]
  double specular = 0.5;              ///< fraction of incident energy reflected specularly (0 = rough, 1 = mirror)
  double roughness_deg = 5.0;         ///< angular spread of the specular lobe [deg]
  double roughness_mm = 0.3;          ///< rms surface height: weakens mirror reflection near normal incidence [mm]
  double scatterers_per_m2 = 0.0;     ///< discrete point scatterers (edges, screws, fixtures) per area [1/m^2]
  double scatterer_rcs_dbsm = -10.0;  ///< median RCS of those scatterers [dBsm] (log-normal, 6 dB spread)
};

/// A point scatterer on a surface: returns like a small isolated reflector.
struct PointScatterer {
  Eigen::Vector3f p_world = Eigen::Vector3f::Zero();  ///< 1 cm off the surface [m]
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();   ///< of the surface it sits on
  float rcs_m2 = 0.0f;                                ///< [m^2]
  int object = -1;                                    ///< surface id
};

/// One named object of the scene; its index is the surface id carried by detections.
struct SceneObject {
  std::string name;
  std::string type;  ///< wall, box, cylinder, mesh, floor, ceiling
  int material = 0;  ///< index into Scene::materials
};

/// A scene ready to be ray cast.
struct Scene {
  std::string name;
  std::string file;
  std::vector<Material> materials;
  std::vector<SceneObject> objects;
  std::vector<Eigen::Vector3f> vertices;   ///< world frame [m]
  std::vector<Eigen::Vector3i> triangles;  ///< vertex indices
  std::vector<int> triangle_object;        ///< object (surface id) of each triangle
  std::vector<PointScatterer> scatterers;  ///< placed from the materials' densities, seeded by the file
  Eigen::Vector3d bounds_min = Eigen::Vector3d::Zero(), bounds_max = Eigen::Vector3d::Zero();

  /// Appends a triangle of object `object` (vertices in world frame).
  void add_triangle(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c, int object);
};

/// The scene seen from above: the edges of every non-horizontal triangle that reaches below `max_z` [m],
/// projected onto the ground (for top-view figures).
std::vector<std::array<Eigen::Vector2d, 2>> outline_edges(const Scene& scene, float max_z = 2.0f);

/// Loads a scene YAML file (format in docs/scene-format.md). Mesh files are resolved relative to it.
/// Point scatterers are placed by a generator seeded with the scene's `scatterer_seed` (default 1).
/// Throws Error naming file, line and key for every bad entry.
Scene load_scene(const std::string& path);

}  // namespace mrio::sim
