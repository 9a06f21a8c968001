#include "sim/raycaster.hpp"

#include <embree3/rtcore.h>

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

}  // namespace

RayHit RayCaster::cast(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float max_distance) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  fill_ray(rh, origin, direction, max_distance);
  rtcIntersect1(impl_->scene, &ctx, &rh);
  return to_hit(rh, direction, impl_->triangle_object);
}

void RayCaster::cast_many(const Eigen::Vector3f* origins, const Eigen::Vector3f* directions, const float* max_distances,
                          int n, RayHit* hits) const {
  thread_local std::vector<RTCRayHit> batch;
  batch.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) fill_ray(batch[static_cast<std::size_t>(i)], origins[i], directions[i], max_distances[i]);
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  if (n > 0) rtcIntersect1M(impl_->scene, &ctx, batch.data(), static_cast<unsigned>(n), sizeof(RTCRayHit));
  for (int i = 0; i < n; ++i)
    hits[i] = to_hit(batch[static_cast<std::size_t>(i)], directions[i], impl_->triangle_object);
}

void RayCaster::cast_fan(const Eigen::Vector3f& origin, const Eigen::Vector3f* directions, int n, float max_distance,
                         RayHit* hits) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  for (int i = 0; i < n; ++i) {
    RTCRayHit rh;
    fill_ray(rh, origin, directions[i], max_distance);
    rtcIntersect1(impl_->scene, &ctx, &rh);
    hits[i] = to_hit(rh, directions[i], impl_->triangle_object);
  }
}

}  // namespace mrio::sim
