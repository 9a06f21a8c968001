#include "sim/raycaster.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <string>
#include <vector>

#include "estimator/error.hpp"

namespace mrio::sim {

struct RayCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<int> triangle_object;
};

RayCaster::RayCaster(const Scene& s) : impl_(std::make_unique<Impl>()) {
  // One thread for the build: the simulator parallelises over frames itself, and the build is tiny.
  impl_->device = rtcNewDevice("threads=1");
  if (!impl_->device)
    throw Error("Embree: cannot create a device (error " + std::to_string(rtcGetDeviceError(nullptr)) + ")");
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), s.vertices.size()));
  for (std::size_t i = 0; i < s.vertices.size(); ++i) {
    v[3 * i + 0] = s.vertices[i].x();
    v[3 * i + 1] = s.vertices[i].y();
    v[3 * i + 2] = s.vertices[i].z();
  }
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), s.triangles.size()));
  for (std::size_t i = 0; i < s.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) idx[3 * i + k] = static_cast<unsigned>(s.triangles[i][k]);
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(impl_->scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(impl_->scene);
  if (rtcGetDeviceError(impl_->device) != RTC_ERROR_NONE) throw Error("Embree: scene build failed for " + s.file);
  impl_->triangle_object = s.triangle_object;
}

RayCaster::~RayCaster() {
  if (impl_->scene) rtcReleaseScene(impl_->scene);
  if (impl_->device) rtcReleaseDevice(impl_->device);
}

namespace {

inline void fill_ray(RTCRayHit& rh, const Eigen::Vector3f& o, const Eigen::Vector3f& d, float tmax) {
  rh.ray.org_x = o.x();
  rh.ray.org_y = o.y();
  rh.ray.org_z = o.z();
  rh.ray.dir_x = d.x();
  rh.ray.dir_y = d.y();
  rh.ray.dir_z = d.z();
  rh.ray.tnear = 1e-4f;
  rh.ray.tfar = tmax;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.flags = 0;
  rh.ray.time = 0.0f;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

inline RayHit to_hit(const RTCRayHit& rh, const Eigen::Vector3f& d, const std::vector<int>& objects) {
  RayHit h;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return h;
  h.hit = true;
  h.distance = rh.ray.tfar;
  Eigen::Vector3f n(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
  n.normalize();
  if (n.dot(d) > 0.0f) n = -n;  // face the ray: surfaces are two-sided
  h.normal = n;
  h.object = objects[rh.hit.primID];
  return h;
}

// Rays in 16-wide packets (SoA, as Embree's packet kernels take them): ray i of n has origin org(i),
// unit direction dir(i) and range [1e-4, tmax(i)]. The packets take the rays in `order` (null: 0..n-1);
// lanes past n are masked off. done(valid, packet, ray, m) gets lane k's ray index in ray[k]. The
// intersection is the same test as for one ray; results differ from rtcIntersect1's, and with the packet's
// other rays, by an ulp of distance now and then, and at ties in which surface is reported.
template <class Org, class Dir, class Tmax, class Done>
void for_packets(int n, const int* order, Org org, Dir dir, Tmax tmax, Done done) {
  alignas(64) RTCRayHit16 packet;
  alignas(64) int valid[16];
  int ray[16];
  for (int start = 0; start < n; start += 16) {
    const int m = std::min(16, n - start);
    for (int k = 0; k < 16; ++k) {
      const int slot = start + std::min(k, m - 1);
      const int i = order ? order[slot] : slot;
      ray[k] = i;
      const Eigen::Vector3f& o = org(i);
      const Eigen::Vector3f& d = dir(i);
      valid[k] = k < m ? -1 : 0;
      packet.ray.org_x[k] = o.x();
      packet.ray.org_y[k] = o.y();
      packet.ray.org_z[k] = o.z();
      packet.ray.dir_x[k] = d.x();
      packet.ray.dir_y[k] = d.y();
      packet.ray.dir_z[k] = d.z();
      packet.ray.tnear[k] = 1e-4f;
      packet.ray.tfar[k] = tmax(i);
      packet.ray.mask[k] = 0xFFFFFFFFu;
      packet.ray.flags[k] = 0;
      packet.ray.time[k] = 0.0f;
      packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      packet.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    done(valid, packet, ray, m);
  }
}

// Lane k of a packet as one ray's result.
RTCRayHit lane(const RTCRayHit16& packet, int k) {
  RTCRayHit rh;
  rh.ray.tfar = packet.ray.tfar[k];
  rh.hit.geomID = packet.hit.geomID[k];
  rh.hit.primID = packet.hit.primID[k];
  rh.hit.Ng_x = packet.hit.Ng_x[k];
  rh.hit.Ng_y = packet.hit.Ng_y[k];
  rh.hit.Ng_z = packet.hit.Ng_z[k];
  return rh;
}

// The rays' indices sorted by group key (counting sort, stable), or null where there are no keys.
const int* group_order(const int* groups, int n_groups, int n) {
  if (!groups || n_groups <= 0) return nullptr;
  thread_local std::vector<int> order, start;
  start.assign(static_cast<std::size_t>(n_groups) + 1, 0);
  for (int i = 0; i < n; ++i) {
    if (groups[i] < 0 || groups[i] >= n_groups)
      throw Error("ray caster: group " + std::to_string(groups[i]) + " of ray " + std::to_string(i) +
                  " is outside [0, " + std::to_string(n_groups) + ")");
    ++start[static_cast<std::size_t>(groups[i]) + 1];
  }
  for (std::size_t g = 1; g < start.size(); ++g) start[g] += start[g - 1];
  order.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) order[static_cast<std::size_t>(start[static_cast<std::size_t>(groups[i])]++)] = i;
  return order.data();
}

// The nearest hits of n rays, cast as coherent 16-wide packets in `order`.
template <class Org, class Tmax>
void intersect_packets(RTCScene scene, const std::vector<int>& objects, int n, const int* order, Org org,
                       const Eigen::Vector3f* directions, Tmax tmax, RayHit* hits) {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  for_packets(
      n, order, org, [&](int i) -> const Eigen::Vector3f& { return directions[i]; }, tmax,
      [&](int* valid, RTCRayHit16& packet, const int* ray, int m) {
        rtcIntersect16(valid, scene, &ctx, &packet);
        for (int k = 0; k < m; ++k) hits[ray[k]] = to_hit(lane(packet, k), directions[ray[k]], objects);
      });
}

}  // namespace

RayHit RayCaster::cast(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float max_distance) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  fill_ray(rh, origin, direction, max_distance);
  rtcIntersect1(impl_->scene, &ctx, &rh);
  return to_hit(rh, direction, impl_->triangle_object);
}

bool RayCaster::occluded(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float max_distance) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  fill_ray(rh, origin, direction, max_distance);
  rtcOccluded1(impl_->scene, &ctx, &rh.ray);
  return rh.ray.tfar < 0.0f;  // Embree marks an occluded ray with tfar = -inf
}

void RayCaster::cast_many(const Eigen::Vector3f* origins, const Eigen::Vector3f* directions, const float* max_distances,
                          int n, RayHit* hits, const int* groups, int n_groups) const {
  intersect_packets(
      impl_->scene, impl_->triangle_object, n, group_order(groups, n_groups, n),
      [&](int i) -> const Eigen::Vector3f& { return origins[i]; }, directions, [&](int i) { return max_distances[i]; },
      hits);
}

void RayCaster::occluded_many(const Eigen::Vector3f* origins, const Eigen::Vector3f* directions,
                              const float* max_distances, int n, std::uint8_t* blocked, const int* groups,
                              int n_groups) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  for_packets(
      n, group_order(groups, n_groups, n), [&](int i) -> const Eigen::Vector3f& { return origins[i]; },
      [&](int i) -> const Eigen::Vector3f& { return directions[i]; }, [&](int i) { return max_distances[i]; },
      [&](int* valid, RTCRayHit16& packet, const int* ray, int m) {
        rtcOccluded16(valid, impl_->scene, &ctx, &packet.ray);
        for (int k = 0; k < m; ++k) blocked[ray[k]] = packet.ray.tfar[k] < 0.0f ? 1 : 0;
      });
}

void RayCaster::cast_fan(const Eigen::Vector3f& origin, const Eigen::Vector3f* directions, int n, float max_distance,
                         RayHit* hits) const {
  intersect_packets(
      impl_->scene, impl_->triangle_object, n, nullptr, [&](int) -> const Eigen::Vector3f& { return origin; },
      directions, [&](int) { return max_distance; }, hits);
}

}  // namespace mrio::sim
