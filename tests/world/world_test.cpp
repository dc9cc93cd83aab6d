#include "conisim/world/world.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <filesystem>
#include <fstream>

#include "conisim/config/loader.hpp"

namespace conisim {
namespace {
namespace fs = std::filesystem;

RandomForestParams dense() {
  RandomForestParams p;
  p.pillars = 200;
  p.keep_out = {{0.0, 0.0, 2.0}, {5.0, -3.0, 1.5}};
  return p;
}

TEST(World, RandomForestRespectsCountSpacingKeepOutAndSizes) {
  Rng rng(1, "map");
  const RandomForestParams p = dense();
  const World w = generate_random_forest(p, 24, rng);
  ASSERT_EQ(w.obstacles().size(), 200u);
  const auto prims = w.primitives();
  for (std::size_t i = 0; i < prims.size(); ++i) {
    const Primitive& a = prims[i];
    EXPECT_EQ(a.type, ShapeType::cylinder);
    EXPECT_GE(2 * a.radius, 0.5 * 0.5 - 1e-12);
    EXPECT_LE(2 * a.radius, 0.7 * 1.5 + 1e-12);
    EXPECT_LE(std::abs(a.centre.x()), 13.0);
    EXPECT_LE(std::abs(a.centre.y()), 10.0);
    EXPECT_NEAR(a.centre.z() - a.half_height, 0.0, 1e-12);
    EXPECT_NEAR(a.centre.z() + a.half_height, 3.0, 1e-12);
    for (const auto& k : p.keep_out)
      EXPECT_GE(std::hypot(a.centre.x() - k[0], a.centre.y() - k[1]) - a.radius, k[2] - 1e-12);
    for (std::size_t j = i + 1; j < prims.size(); ++j)
      EXPECT_GE(std::hypot(a.centre.x() - prims[j].centre.x(), a.centre.y() - prims[j].centre.y()), 0.8);
  }
}

TEST(World, SameSeedSameMapDifferentSeedDifferentMap) {
  Rng a(7, "map"), b(7, "map"), c(8, "map");
  const World wa = generate_random_forest(dense(), 24, a), wb = generate_random_forest(dense(), 24, b),
              wc = generate_random_forest(dense(), 24, c);
  for (std::size_t i = 0; i < wa.primitives().size(); ++i) {
    ASSERT_EQ(wa.primitives()[i].centre, wb.primitives()[i].centre);
    ASSERT_EQ(wa.primitives()[i].radius, wb.primitives()[i].radius);
  }
  EXPECT_NE(wa.primitives()[0].centre, wc.primitives()[0].centre);
}

TEST(World, InfeasibleForestIsReportedNotLooped) {
  RandomForestParams p;
  p.size_xy_m = Eigen::Vector2d(2.0, 2.0);
  p.pillars = 100;
  p.max_attempts = 5000;
  Rng rng(1);
  EXPECT_THROW(generate_random_forest(p, 24, rng), InputError);
}

TEST(World, RingsAreClosedCapsuleChains) {
  RandomForestParams p;
  p.pillars = 10;
  p.rings = 3;
  Rng rng(2);
  const World w = generate_random_forest(p, 24, rng);
  EXPECT_EQ(w.obstacles().size(), 13u);
  EXPECT_EQ(w.primitives().size(), 10u + 3u * 24u);
  const auto prims = w.primitives();
  for (std::size_t k = 10; k < prims.size(); ++k) {
    EXPECT_EQ(prims[k].type, ShapeType::capsule);
    EXPECT_TRUE(w.obstacles()[prims[k].obstacle].ring);
    const Primitive& next = (k + 1 - 10) % 24 == 0 ? prims[k + 1 - 24] : prims[k + 1];
    EXPECT_LT((prims[k].end - next.centre).norm(), 1e-12);  // segments join up
  }
}

TEST(World, PrimitivesExportLoadsBackAsTheSameWorld) {
  WorldParams params;
  params.source = WorldSource::primitives;
  params.primitives.cylinders = {{1, 2, 0, 3, 0.4}};
  params.primitives.boxes = {{-1, 0.5, 1, 1, 0.4, 1.6, 30}};
  params.primitives.spheres = {{0.3, -1, 1.5, 0.7}};
  params.primitives.rings = {{2, 2, 1.5, 45, 0.6, 0.4, 0.05}};
  Rng rng(1);
  const World w = build_world(params, rng);
  const fs::path f = fs::temp_directory_path() / "conisim_world_export.yaml";
  std::ofstream(f) << primitives_yaml(w);
  LoadOptions o;
  const LoadedScenario l = load_scenario_text("include: [" + f.string() + "]\n", "export_check.yaml", o);
  Rng rng2(1);
  const World back = build_world(l.scenario.world, rng2);
  ASSERT_EQ(back.primitives().size(), w.primitives().size());
  Rng probe(3);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d p = probe.normal3(2.0) + Eigen::Vector3d(0.5, 0.5, 1.5);
    EXPECT_NEAR(back.brute_force_distance(p, nullptr), w.brute_force_distance(p, nullptr), 1e-9);
  }
  fs::remove(f);
}

TEST(World, VoxelizedMapRoundTripsThroughABtFile) {
  WorldParams params;
  params.source = WorldSource::primitives;
  params.primitives.cylinders = {{0, 0, 0, 2, 0.5}};
  Rng rng(1);
  const World w = build_world(params, rng);
  const auto tree = voxelize(w, 0.1);
  // Every occupied voxel centre is inside the pillar.
  for (auto it = tree->begin_leafs(); it != tree->end_leafs(); ++it)
    if (tree->isNodeOccupied(*it)) {
      EXPECT_LE(w.brute_force_distance({it.getX(), it.getY(), it.getZ()}, nullptr), 1e-9);
    }
  const fs::path f = fs::temp_directory_path() / "conisim_world.bt";
  ASSERT_TRUE(tree->writeBinary(f.string()));
  WorldParams from_file;
  from_file.source = WorldSource::octomap;
  from_file.octomap_file = f.string();
  const World back = build_world(from_file, rng);
  ASSERT_TRUE(back.octree());
  EXPECT_EQ(back.octree()->getNumLeafNodes(), tree->getNumLeafNodes());
  EXPECT_NEAR(back.bounds().hi.z(), 2.0, 0.1);
  fs::remove(f);
}

TEST(World, MalformedOctomapFilesGetAClearError) {
  const fs::path f = fs::temp_directory_path() / "conisim_bad.bt";
  std::ofstream(f) << "# Octomap OcTree binary file\nthis is not a tree\n";
  WorldParams p;
  p.source = WorldSource::octomap;
  p.octomap_file = f.string();
  Rng rng(1);
  try {
    build_world(p, rng);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(f.string()), std::string::npos) << e.what();
  }
  p.octomap_file = (fs::temp_directory_path() / "conisim_missing.bt").string();
  EXPECT_THROW(build_world(p, rng), InputError);
  p.octomap_file = "map.pcd";
  EXPECT_THROW(build_world(p, rng), InputError);
  fs::remove(f);
}

TEST(World, MovingCylindersFollowTheStaticObstaclesAndMoveAtTheirVelocity) {
  WorldParams p;
  p.source = WorldSource::primitives;
  p.primitives.cylinders = {{0.0, 0.0, 0.0, 3.0, 0.25}};
  p.moving_cylinders = {{9.0, 0.9, 0.0, 3.0, 0.25, -1.5, 0.5}};
  p.validate();
  Rng rng(1);
  const World w = build_world(p, rng);
  ASSERT_EQ(w.obstacles().size(), 2u);
  ASSERT_EQ(w.moving().size(), 1u);
  EXPECT_FALSE(w.is_moving(0));
  EXPECT_TRUE(w.is_moving(1));
  EXPECT_EQ(w.primitives().size(), 1u);  // the static geometry alone: FCL and the ray tracer's grid
  const Primitive at2 = w.moving()[0].at(2.0);
  EXPECT_NEAR((at2.centre - Eigen::Vector3d(6.0, 1.9, 1.5)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(signed_distance(at2, Eigen::Vector3d(6.0, 2.9, 1.0)), 0.75, 1e-12);
}

TEST(World, MalformedMovingCylindersAreRejectedWithTheirRow) {
  for (const auto& [row, what] : std::vector<std::pair<std::vector<double>, std::string>>{
           {{9.0, 0.9, 0.0, 3.0, 0.25, -1.5}, "expected 7 numbers"},
           {{9.0, 0.9, 0.0, 3.0, 0.0, -1.5, 0.0}, "radius"},
           {{9.0, 0.9, 3.0, 1.0, 0.25, -1.5, 0.0}, "z_hi"},
           {{9.0, 0.9, 0.0, 3.0, 0.25, std::nan(""), 0.0}, "finite"}}) {
    WorldParams p;
    p.moving_cylinders = {{0.0, 0.0, 0.0, 1.0, 0.1, 0.0, 0.0}, row};
    try {
      p.validate();
      ADD_FAILURE() << what;
    } catch (const ValidationError& e) {
      EXPECT_EQ(e.key, "moving_cylinders[1]");
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace conisim
