#pragma once
/// Ray casting against a Scene with Embree (kept out of this header: pimpl).

#include <Eigen/Core>
#include <cstdint>
#include <memory>

#include "sim/scene.hpp"

namespace mrio::sim {

/// The first surface a ray meets.
struct RayHit {
  bool hit = false;
  float distance = 0.0f;                             ///< along the (unit) direction [m]
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();  ///< unit geometric normal, facing the ray
  int object = -1;                                   ///< surface id
};

/// Builds the Embree scene once; casting is thread-safe.
class RayCaster {
 public:
  explicit RayCaster(const Scene& scene);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  /// Casts one ray from origin along the unit direction, up to max_distance.
  RayHit cast(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float max_distance) const;

  /// Whether anything lies along the ray from origin within max_distance (cheaper than cast: any hit ends it).
  bool occluded(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float max_distance) const;

  /// Casts n independent rays (origins, unit directions, max distances) in 16-wide packets, fastest where the
  /// rays of a packet travel together. `groups` (optional, each in [0, n_groups)): the packets take the rays
  /// group by group (in array order within one), for a caller who knows which rays are alike; hits[i] is
  /// ray i's either way. A lane's answer can depend on its packet-mates at the float level: its distance by
  /// an ulp, and at a tie (two surfaces at the same distance, a shared edge) which one it reports.
  void cast_many(const Eigen::Vector3f* origins, const Eigen::Vector3f* directions, const float* max_distances, int n,
                 RayHit* hits, const int* groups = nullptr, int n_groups = 0) const;

  /// occluded() for n rays, in packets (grouped as cast_many's): blocked[i] is 1 where ray i is blocked, else 0.
  void occluded_many(const Eigen::Vector3f* origins, const Eigen::Vector3f* directions, const float* max_distances,
                     int n, std::uint8_t* blocked, const int* groups = nullptr, int n_groups = 0) const;

  /// Casts n rays sharing an origin (directions unit length) in 16-wide packets; writes n hits. A hit's distance
  /// may differ from cast()'s by an ulp.
  void cast_fan(const Eigen::Vector3f& origin, const Eigen::Vector3f* directions, int n, float max_distance,
                RayHit* hits) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mrio::sim
