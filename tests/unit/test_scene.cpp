#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <vector>

#include "estimator/error.hpp"
#include "sim/raycaster.hpp"
#include "sim/rng.hpp"
#include "sim/scene.hpp"

namespace mrio::sim {
namespace {

namespace fs = std::filesystem;
const std::string kScenes = std::string(MRIO_SOURCE_DIR) + "/scenes/";

TEST(Scene, ShippedScenesLoad) {
  for (const char* f : {"mocap_lab.yaml", "office_corridor.yaml", "cluttered_office.yaml"}) {
    const Scene s = load_scene(kScenes + f);
    EXPECT_GT(s.triangles.size(), 100u) << f;
    EXPECT_EQ(s.triangles.size(), s.triangle_object.size());
    EXPECT_GT(s.scatterers.size(), 50u) << f;
    EXPECT_FALSE(s.objects.empty());
  }
  const Scene lab = load_scene(kScenes + "mocap_lab.yaml");
  EXPECT_NEAR(lab.bounds_max.x() - lab.bounds_min.x(), 8.0 + 2.0, 1e-5);  // room plus the floor's 1 m margin
}

TEST(Scene, ScattererPlacementIsSeeded) {
  const Scene a = load_scene(kScenes + "mocap_lab.yaml"), b = load_scene(kScenes + "mocap_lab.yaml");
  ASSERT_EQ(a.scatterers.size(), b.scatterers.size());
  for (std::size_t i = 0; i < a.scatterers.size(); ++i) EXPECT_EQ(a.scatterers[i].p_world, b.scatterers[i].p_world);
}

TEST(RayCaster, HitsTheNearestSurfaceWithItsId) {
  // GIVEN the lab, a ray from the room centre heading +x
  const Scene s = load_scene(kScenes + "mocap_lab.yaml");
  const RayCaster caster(s);
  const RayHit h = caster.cast(Eigen::Vector3f(4.0f, 3.0f, 2.5f), Eigen::Vector3f(1, 0, 0), 50.0f);
  // THEN it meets the east wall 4 m away, head on, normal facing back
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.distance, 4.0f, 1e-4f);
  EXPECT_EQ(s.objects[h.object].name, "wall_east");
  EXPECT_NEAR(h.normal.x(), -1.0f, 1e-5f);
  // AND a ray straight down meets the floor
  const RayHit f = caster.cast(Eigen::Vector3f(4.0f, 3.0f, 0.5f), Eigen::Vector3f(0, 0, -1), 50.0f);
  ASSERT_TRUE(f.hit);
  EXPECT_EQ(s.objects[f.object].name, "floor");
  EXPECT_NEAR(f.distance, 0.5f, 1e-5f);
  EXPECT_FALSE(caster.cast(Eigen::Vector3f(4.0f, 3.0f, 2.5f), Eigen::Vector3f(1, 0, 0), 3.0f).hit);
}

TEST(RayCaster, PacketsAgreeWithSingleRays) {
  // GIVEN the lab and 1,000 rays in every direction from three places (a fan, and scattered rays with their
  // own origins and ranges, of which some end short of any surface)
  const Scene s = load_scene(kScenes + "mocap_lab.yaml");
  const RayCaster caster(s);
  std::vector<Eigen::Vector3f> origins, dirs;
  std::vector<float> tmax;
  for (int i = 0; i < 1000; ++i) {
    const double a = 0.37 * i, z = std::fmod(0.013 * i * i, 2.0) - 1.0;  // a spiral over the sphere
    const double r = std::sqrt(1.0 - z * z);
    dirs.emplace_back(static_cast<float>(r * std::cos(a)), static_cast<float>(r * std::sin(a)), static_cast<float>(z));
    origins.emplace_back(i % 3 == 0 ? Eigen::Vector3f(4.0f, 3.0f, 2.5f)
                                    : i % 3 == 1 ? Eigen::Vector3f(1.0f, 1.0f, 0.5f) : Eigen::Vector3f(6.5f, 4.0f, 1.2f));
    tmax.push_back(i % 7 == 0 ? 1.5f : 30.0f);
  }
  const int n = static_cast<int>(dirs.size());  // 1000: the last packet is partly empty
  std::vector<RayHit> fan(dirs.size()), many(dirs.size());
  std::vector<std::uint8_t> blocked(dirs.size());
  caster.cast_fan(origins[0], dirs.data(), n, 30.0f, fan.data());
  caster.cast_many(origins.data(), dirs.data(), tmax.data(), n, many.data());
  caster.occluded_many(origins.data(), dirs.data(), tmax.data(), n, blocked.data());
  int hits = 0, misses = 0;
  for (int i = 0; i < n; ++i) {
    // THEN each packet lane meets what the same ray cast alone meets, at its distance within float rounding
    const RayHit one_fan = caster.cast(origins[0], dirs[i], 30.0f);
    ASSERT_EQ(fan[i].hit, one_fan.hit) << i;
    if (one_fan.hit) {
      EXPECT_EQ(fan[i].object, one_fan.object) << i;
      EXPECT_NEAR(fan[i].distance, one_fan.distance, 1e-5f * one_fan.distance) << i;
      EXPECT_NEAR((fan[i].normal - one_fan.normal).norm(), 0.0f, 1e-5f) << i;
    }
    const RayHit one = caster.cast(origins[i], dirs[i], tmax[i]);
    ASSERT_EQ(many[i].hit, one.hit) << i;
    one.hit ? ++hits : ++misses;
    if (one.hit) {
      EXPECT_EQ(many[i].object, one.object) << i;
      EXPECT_NEAR(many[i].distance, one.distance, 1e-5f * one.distance) << i;
    }
    // AND the occlusion queries say whether anything is there, one ray or many
    EXPECT_EQ(static_cast<bool>(blocked[static_cast<std::size_t>(i)]), one.hit) << i;
    EXPECT_EQ(caster.occluded(origins[i], dirs[i], tmax[i]), one.hit) << i;
  }
  EXPECT_GT(hits, 500);
  EXPECT_GT(misses, 50);  // the short rays: the test sees both answers
}

TEST(RayCaster, GroupingThePacketsChangesAnswersOnlyAtTheFloatLevel) {
  // GIVEN 20,000 rays from anywhere in the lab in any direction, cast as they come and grouped by a key
  const Scene s = load_scene(kScenes + "mocap_lab.yaml");
  const RayCaster caster(s);
  Rng rng(5);
  const int n = 20000, n_groups = 7;
  std::vector<Eigen::Vector3f> origins, dirs;
  std::vector<float> tmax;
  std::vector<int> groups;
  for (int i = 0; i < n; ++i) {
    origins.emplace_back(static_cast<float>(0.5 + 7.0 * rng.uniform()), static_cast<float>(0.5 + 5.0 * rng.uniform()),
                         static_cast<float>(0.1 + 2.5 * rng.uniform()));
    dirs.push_back(Eigen::Vector3f(static_cast<float>(rng.normal()), static_cast<float>(rng.normal()),
                                   static_cast<float>(rng.normal()))
                       .normalized());
    tmax.push_back(i % 5 == 0 ? 0.8f : 20.0f);
    groups.push_back(static_cast<int>(rng.uniform() * n_groups));
  }
  std::vector<RayHit> plain(dirs.size()), grouped(dirs.size());
  std::vector<std::uint8_t> blocked(dirs.size()), blocked_grouped(dirs.size());
  caster.cast_many(origins.data(), dirs.data(), tmax.data(), n, plain.data());
  caster.cast_many(origins.data(), dirs.data(), tmax.data(), n, grouped.data(), groups.data(), n_groups);
  caster.occluded_many(origins.data(), dirs.data(), tmax.data(), n, blocked.data());
  caster.occluded_many(origins.data(), dirs.data(), tmax.data(), n, blocked_grouped.data(), groups.data(), n_groups);
  // THEN every ray hits or misses as before, at its distance within float rounding; a different surface is
  // reported only at a tie (the same distance, facing the same way) and rarely
  int other_surface = 0;
  for (int i = 0; i < n; ++i) {
    ASSERT_EQ(plain[i].hit, grouped[i].hit) << i;
    EXPECT_EQ(blocked[static_cast<std::size_t>(i)], blocked_grouped[static_cast<std::size_t>(i)]) << i;
    if (!plain[i].hit) continue;
    EXPECT_NEAR(plain[i].distance, grouped[i].distance, 1e-6f * plain[i].distance) << i;
    EXPECT_NEAR((plain[i].normal - grouped[i].normal).norm(), 0.0f, 1e-5f) << i;
    other_surface += plain[i].object != grouped[i].object;
  }
  EXPECT_LT(other_surface, n / 200);
  // AND a key outside [0, n_groups) is refused, naming the ray
  groups[17] = n_groups;
  try {
    caster.cast_many(origins.data(), dirs.data(), tmax.data(), n, grouped.data(), groups.data(), n_groups);
    FAIL() << "accepted group 7 of 7";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("group 7 of ray 17 is outside [0, 7)"), std::string::npos) << e.what();
  }
}

struct BadScene {
  const char* name;
  const char* text;
  const char* expected;
};

class SceneErrors : public ::testing::TestWithParam<BadScene> {};

TEST_P(SceneErrors, NameFileLineAndKey) {
  const fs::path dir = fs::path(MRIO_BINARY_DIR) / "test_scene";
  fs::create_directories(dir);
  // A face that names vertex 9 of 3 (an out-of-bounds read before the loader checked it).
  std::ofstream(dir / "bad_face.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n";
  const fs::path f = dir / (std::string(GetParam().name) + ".yaml");
  std::ofstream(f) << GetParam().text;
  try {
    load_scene(f.string());
    FAIL() << "accepted " << GetParam().name;
  } catch (const Error& e) {
    const std::string want = f.string() + GetParam().expected;
    EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what() << "\nwanted: " << want;
  }
}

#define MATS "name: t\nmaterials:\n  m: {reflectivity: 0.1, specular: 0.2}\n"

INSTANTIATE_TEST_SUITE_P(
    Cases, SceneErrors,
    ::testing::Values(
        BadScene{"syntax", "name: [x\n", ":2: YAML syntax error"},
        BadScene{"type", MATS "objects:\n  - {type: sphere, material: m}\n",
                 ":5: 'objects[0].type': unknown object type 'sphere'"},
        BadScene{"material", MATS "objects:\n  - {type: wall, from: [0,0], to: [1,0], height: 2, material: gold}\n",
                 ":5: 'objects[0].material': unknown material 'gold'"},
        BadScene{"missing", MATS "objects:\n  - {type: box, center: [0,0,0], material: m}\n",
                 ":5: 'objects[0].size': missing required key"},
        BadScene{"vector", MATS "objects:\n  - {type: box, center: [0,0], size: [1,1,1], material: m}\n",
                 ":5: 'objects[0].center': expected a sequence of 3 numbers"},
        BadScene{"negative", MATS "objects:\n  - {type: box, center: [0,0,0], size: [1,-1,1], material: m}\n",
                 ":5: 'objects[0].size': sizes must be > 0"},
        BadScene{"specular", "name: t\nmaterials:\n  m: {reflectivity: 0.1, specular: 1.5}\nobjects: []\n",
                 ":3: 'materials.m.specular': must be in [0, 1]"},
        BadScene{"obj", MATS "objects:\n  - {type: mesh, file: nope.obj, material: m}\n",
                 ":5: 'objects[0].file': cannot load OBJ"},
        BadScene{"unknown_key",
                 MATS "objects:\n  - {type: wall, from: [0,0], to: [1,0], height: 2, material: m, colour: red}\n",
                 ":5: 'objects[0].colour': unknown key"},
        BadScene{"empty", MATS "objects: []\n", ": scene has no geometry"},
        BadScene{"no_materials", "name: t\nmaterials: {}\nobjects:\n  - {type: box, center: [0,0,0], size: [1,1,1], material: \"\"}\n",
                 ":2: 'materials': expected a non-empty mapping"},
        BadScene{"empty_material", MATS "objects:\n  - {type: box, center: [0,0,0], size: [1,1,1], material: \"\"}\n",
                 ":5: 'objects[0].material': unknown material ''"},
        BadScene{"complex_key", "name: t\nmaterials:\n  ? [m]\n  : {reflectivity: 0.1}\nobjects: []\n",
                 ":3: 'materials': a key must be a plain name"},
        BadScene{"obj_face", MATS "objects:\n  - {type: mesh, file: bad_face.obj, material: m}\n",
                 ":5: 'objects[0].file': OBJ"}),
    [](const ::testing::TestParamInfo<BadScene>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace mrio::sim
