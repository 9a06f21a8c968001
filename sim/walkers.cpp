#include "sim/walkers.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "estimator/error.hpp"
#include "sim/rng.hpp"

namespace mrio::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

Eigen::Vector3d WalkerPose::surface_velocity(const Eigen::Vector3d& p) const {
  Eigen::Vector3d v = speed_mps * heading;
  if (speed_mps <= 0.0) return v;
  const double h = p.z() - feet.z();
  const Eigen::Vector3d left(-heading.y(), heading.x(), 0.0);
  const double lateral = (p - feet).dot(left);
  // The left leg swings with the gait phase, the right one half a cycle later; each arm against its leg.
  const double leg_phase = gait_phase_rad + (lateral >= 0.0 ? 0.0 : kPi);
  const double hip = 0.5 * height_m, shoulder = 0.8 * height_m;
  if (h < hip) {
    v += heading * ((hip - h) * leg_swing_rad * gait_rate_rad_s * std::cos(leg_phase));
  } else if (h < shoulder && std::fabs(lateral) > 0.6 * radius_m) {
    v += heading * ((shoulder - h) * 0.6 * leg_swing_rad * gait_rate_rad_s * std::cos(leg_phase + kPi));
  }
  return v;
}

bool WalkerPose::intersect(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float max_t, float* t,
                           Eigen::Vector3f* normal) const {
  // A vertical cylinder from the feet up to the height; the caps are not seen from a radar at body height.
  const double dx = o.x() - feet.x(), dy = o.y() - feet.y();
  const double a = static_cast<double>(d.x()) * d.x() + static_cast<double>(d.y()) * d.y();
  if (a < 1e-12) return false;
  const double b = 2.0 * (dx * d.x() + dy * d.y());
  const double c = dx * dx + dy * dy - radius_m * radius_m;
  if (c <= 0.0) return false;  // the radar inside a person: nothing sensible to see
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return false;
  const double t1 = (-b - std::sqrt(disc)) / (2.0 * a);
  if (t1 <= 0.0 || t1 >= max_t) return false;
  const double z = o.z() + t1 * d.z();
  if (z < feet.z() || z > feet.z() + height_m) return false;
  *t = static_cast<float>(t1);
  const Eigen::Vector3d n(dx + t1 * d.x(), dy + t1 * d.y(), 0.0);
  *normal = (n / n.norm()).cast<float>();
  return true;
}

WalkerPaths::WalkerPaths(const Scene& scene, const RayCaster& caster, const WalkerConfig& config, double duration_s,
                         std::uint64_t seed)
    : config_(config) {
  if (config.count <= 0) return;
  Rng rng(derive_seed(seed, 0x3A1C));
  std::vector<bool> is_floor(scene.objects.size(), false);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) is_floor[i] = scene.objects[i].type == "floor";
  const Eigen::Vector3d lo = scene.bounds_min + Eigen::Vector3d(0.3, 0.3, 0.0);
  const Eigen::Vector3d hi = scene.bounds_max - Eigen::Vector3d(0.3, 0.3, 0.0);
  const float clearance = static_cast<float>(config.radius_m + 0.25);
  // A place to stand: the floor straight below (not a table or a box), walls all round (inside the scene),
  // none of them nearer than the body and a margin, at knee and chest height. Gives the floor's height.
  auto free_at = [&](double x, double y, double* z_floor) {
    const RayHit down = caster.cast(Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), 1.9f),
                                    -Eigen::Vector3f::UnitZ(), 10.0f);
    if (!down.hit || !is_floor[static_cast<std::size_t>(down.object)]) return false;
    *z_floor = 1.9 - down.distance;
    for (double h : {0.3, 1.2}) {
      for (int k = 0; k < 8; ++k) {
        const double a = k * kPi / 4;
        const RayHit r = caster.cast(Eigen::Vector3d(x, y, *z_floor + h).cast<float>(),
                                     Eigen::Vector3f(static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)), 0.0f),
                                     50.0f);
        if (!r.hit || r.distance < clearance) return false;
      }
    }
    return true;
  };
  // A clear straight walk from a to b: nothing across the body's width at knee and chest height (three lines
  // along the walk, a quick rejection), then nothing within the body and 5 cm all round, every 5 cm of the way
  // (16 directions at ankle, knee and chest height: table and chair legs are thin).
  auto clear = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const Eigen::Vector3d ab = b - a;
    const double len = ab.norm();
    const Eigen::Vector3f dir = (ab / len).cast<float>();
    const Eigen::Vector3d side = Eigen::Vector3d(-ab.y(), ab.x(), 0.0).normalized() * (config.radius_m + 0.05);
    for (double h : {0.3, 1.2})
      for (double s : {-1.0, 0.0, 1.0})
        if (caster.cast((a + s * side + Eigen::Vector3d(0, 0, h)).cast<float>(), dir, static_cast<float>(len + 0.25)).hit)
          return false;
    const float reach = static_cast<float>(config.radius_m + 0.05);
    for (double s = 0.0; s <= len + 1e-9; s += 0.05) {
      const Eigen::Vector3d c = a + ab * (s / len);
      for (double h : {0.1, 0.45, 1.2})
        for (int k = 0; k < 16; ++k) {
          const double an = k * kPi / 8;
          const Eigen::Vector3f u(static_cast<float>(std::cos(an)), static_cast<float>(std::sin(an)), 0.0f);
          if (caster.cast((c + Eigen::Vector3d(0, 0, h)).cast<float>(), u, reach).hit) return false;
        }
    }
    return true;
  };
  auto draw_free = [&](Eigen::Vector3d* p) {
    for (int attempt = 0; attempt < 400; ++attempt) {
      const double x = rng.uniform(lo.x(), hi.x()), y = rng.uniform(lo.y(), hi.y());
      double z = 0.0;
      if (free_at(x, y, &z)) {
        *p = Eigen::Vector3d(x, y, z);
        return true;
      }
    }
    return false;
  };
  for (int w = 0; w < config.count; ++w) {
    Walker walker;
    walker.speed = config.speed_mps * rng.uniform(0.8, 1.2);
    Eigen::Vector3d at;
    if (!draw_free(&at))
      throw Error("walkers: no free place to stand in scene '" + scene.name + "' for walker " + std::to_string(w) +
                  " (400 tries: the floor below, walls all round, " + std::to_string(clearance) + " m clear)");
    double t = 0.0, phase = rng.uniform(0.0, 2.0 * kPi);
    while (t <= duration_s + 1.0) {
      Leg leg;
      leg.t0 = t;
      leg.a = at;
      leg.b = at;
      leg.phase0 = phase;
      for (int attempt = 0; attempt < 100; ++attempt) {
        Eigen::Vector3d b;
        if (!draw_free(&b)) break;
        if ((b - at).head<2>().norm() >= 1.0 && clear(at, b)) {
          leg.b = b;
          break;
        }
      }
      const double len = (leg.b - leg.a).norm();
      leg.walk_s = len / walker.speed;
      leg.pause_s = len > 0.0 ? rng.uniform(0.0, config.max_pause_s) : 1.0;  // stuck: stand a second, try again
      phase += 2.0 * kPi * len / config.stride_m;
      t += leg.walk_s + leg.pause_s;
      at = leg.b;
      walker.legs.push_back(leg);
    }
    walkers_.push_back(std::move(walker));
  }
}

std::vector<WalkerPose> WalkerPaths::at(double t) const {
  std::vector<WalkerPose> out;
  out.reserve(walkers_.size());
  for (const Walker& w : walkers_) {
    WalkerPose p;
    p.height_m = config_.height_m;
    p.radius_m = config_.radius_m;
    p.leg_swing_rad = config_.leg_swing_rad;
    p.reflectivity = config_.reflectivity;
    // The leg under way: the last one started by t.
    auto it = std::upper_bound(w.legs.begin(), w.legs.end(), t, [](double x, const Leg& l) { return x < l.t0; });
    const Leg& leg = it == w.legs.begin() ? w.legs.front() : *(it - 1);
    const Eigen::Vector3d ab = leg.b - leg.a;
    const double len = ab.norm();
    if (len > 0.0) p.heading = Eigen::Vector3d(ab.x(), ab.y(), 0.0).normalized();
    const double into = std::clamp(t - leg.t0, 0.0, leg.walk_s);
    p.feet = leg.walk_s > 0.0 ? leg.a + ab * (into / leg.walk_s) : leg.a;
    p.gait_phase_rad = leg.phase0 + 2.0 * kPi * w.speed * into / config_.stride_m;
    if (t >= leg.t0 && t < leg.t0 + leg.walk_s) {
      p.speed_mps = w.speed;
      p.gait_rate_rad_s = 2.0 * kPi * w.speed / config_.stride_m;
    }
    out.push_back(p);
  }
  return out;
}

}  // namespace mrio::sim
