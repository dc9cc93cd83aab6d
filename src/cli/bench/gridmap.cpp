// `conisim bench gridmap`: the baselines' local grid map against OctoMap on a dense-forest frame.
#include <octomap/OcTree.h>

#include <chrono>
#include <ostream>
#include <sstream>

#include "bench.hpp"
#include "conisim/math/rng.hpp"
#include "conisim/math/stats.hpp"
#include "conisim/planning/grid_map.hpp"
#include "support.hpp"

namespace conisim::cli {

BenchResult bench_gridmap(const BenchOptions& o, std::ostream& log) {
  const int repeats = o.repeats;
  // The baselines' local map from one dense-forest frame: conisim's dense grid (build with
  // inflation, then occupancy queries) against OctoMap's OcTree at the same resolution (insert the
  // frame's points as occupied leaves, then searches), 3D and planar.
  const auto [f0, f1] = dense_forest_frames();
  (void)f1;
  const Eigen::Vector3d centre = f0.x_hat.p_NB_N;
  Rng rng(13, "bench_gridmap");
  std::vector<Eigen::Vector3d> queries;
  for (int i = 0; i < 20000; ++i) {  // z, y, x: one draw per statement (a call's argument order is unspecified)
    const double z = rng.uniform(-0.5, 1.5), y = rng.uniform(-7.5, 7.5), x = rng.uniform(-7.5, 7.5);
    queries.emplace_back(centre + Eigen::Vector3d(x, y, z));
  }
  struct Map {
    const char* name;
    double build_us, query_ns;
  };
  std::vector<Map> maps;
  for (bool planar : {false, true}) {
    GridMapParams gp;
    gp.planar = planar;
    LocalGridMap map(gp);
    std::vector<double> build, query;
    volatile int sink = 0;
    for (int r = 0; r < std::max(repeats, 5) * 4; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      map.build(f0.points_N, centre);
      const auto t1 = std::chrono::steady_clock::now();
      int hits = 0;
      for (const auto& q : queries) hits += map.occupied(q);
      const auto t2 = std::chrono::steady_clock::now();
      sink = sink + hits;
      build.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      query.push_back(std::chrono::duration<double, std::nano>(t2 - t1).count() / static_cast<double>(queries.size()));
    }
    maps.push_back({planar ? "dense_grid_planar" : "dense_grid_3d", percentile(build, 0.5), percentile(query, 0.5)});
  }
  {
    std::vector<double> build, query;
    volatile int sink = 0;
    for (int r = 0; r < std::max(repeats, 5) * 4; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      octomap::OcTree tree(GridMapParams{}.resolution_m);
      for (const auto& q : f0.points_N) tree.updateNode(octomap::point3d(q.x(), q.y(), q.z()), true, true);
      tree.updateInnerOccupancy();
      const auto t1 = std::chrono::steady_clock::now();
      int hits = 0;
      for (const auto& q : queries) {
        const octomap::OcTreeNode* n = tree.search(q.x(), q.y(), q.z());
        hits += n && tree.isNodeOccupied(n);
      }
      const auto t2 = std::chrono::steady_clock::now();
      sink = sink + hits;
      build.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      query.push_back(std::chrono::duration<double, std::nano>(t2 - t1).count() / static_cast<double>(queries.size()));
    }
    maps.push_back({"octomap_no_inflation", percentile(build, 0.5), percentile(query, 0.5)});
  }
  BenchResult result;
  const auto points = static_cast<std::int64_t>(f0.points_N.size());
  for (const Map& m : maps) {
    BenchRecord rec;
    rec.add("benchmark", std::string("gridmap")).add("map", std::string(m.name)).add("points", points);
    rec.add({"median_build_us", m.build_us, "us"}).add({"median_query_ns", m.query_ns, "ns"});
    std::ostringstream text;
    text << m.name << ": build " << m.build_us << " us per " << points << "-point frame, query " << m.query_ns
         << " ns\n";
    rec.text = text.str();
    result.records.push_back(std::move(rec));
  }
  log << "bench gridmap: done\n";
  return result;
}

}  // namespace conisim::cli
