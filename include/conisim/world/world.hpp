#pragma once
// The obstacle world: primitives from a seeded random forest, an explicit list, or an OctoMap
// file; built once per run and immutable afterwards.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "conisim/core/fields.hpp"
#include "conisim/math/rng.hpp"
#include "conisim/world/primitives.hpp"

namespace octomap {
class OcTree;
}

namespace conisim {

enum class WorldSource { none, random_forest, primitives, octomap };
inline constexpr EnumLabel<WorldSource> kWorldSourceLabels[] = {{WorldSource::none, "none"},
                                                                {WorldSource::random_forest, "random_forest"},
                                                                {WorldSource::primitives, "primitives"},
                                                                {WorldSource::octomap, "octomap"}};
inline std::span<const EnumLabel<WorldSource>> enum_labels(WorldSource) { return kWorldSourceLabels; }

/// The paper's comparison maps: a 26 x 20 x 3 m forest of N pillars (sparse/medium/dense =
/// 100/150/200). Pillar diameter U[0.5, 0.7] x U[0.5, 1.5] and the 0.8 m minimum centre spacing
/// follow FAST-Lab's public random-forest generator (ego-planner-swarm, single_run_in_sim), whose
/// map size the paper uses; unlike that generator, the seed is honoured.
struct RandomForestParams {
  Eigen::Vector2d size_xy_m{26.0, 20.0};       // map extent (m), centred on centre_xy_m
  Eigen::Vector2d centre_xy_m{0.0, 0.0};       // (m)
  double height_m = 3.0;                       // map height (m)
  int pillars = 150;                           // number of pillars
  Eigen::Vector2d diameter_base_m{0.5, 0.7};   // diameter = U[base] * U[scale] (m)
  Eigen::Vector2d diameter_scale{0.5, 1.5};    // (-)
  double min_centre_spacing_m = 0.8;           // between pillar centres (m)
  bool full_height = true;                     // pillars from 0 to height_m, else a random top
  Eigen::Vector2d top_range_m{1.0, 3.0};       // pillar top when not full height (m)
  std::vector<std::vector<double>> keep_out;   // rows [x, y, radius] (m): no pillar surface inside
  int rings = 0;                               // optional elliptical rings (vertical plane, random yaw)
  Eigen::Vector2d ring_centre_z_m{1.0, 2.0};   // (m)
  Eigen::Vector2d ring_semi_axis_m{0.5, 0.9};  // both semi-axes drawn from this range (m)
  double ring_tube_radius_m = 0.05;            // (m)
  int max_attempts = 200000;                   // placement attempts before giving up

  template <class A> void visit(A& a) {
    a("size_xy_m", size_xy_m, "m", Check{0.0, 1.0e5, true, false});  // limits: docs/robustness.md
    a("centre_xy_m", centre_xy_m, "m", Check::any());
    a("height_m", height_m, "m", Check{0.0, 1.0e3, true, false});
    a("pillars", pillars, "", Check::closed(0.0, 1.0e6));
    a("diameter_base_m", diameter_base_m, "m", Check::positive());
    a("diameter_scale", diameter_scale, "-", Check::positive());
    a("min_centre_spacing_m", min_centre_spacing_m, "m", Check::non_negative());
    a("full_height", full_height, "", Check::any());
    a("top_range_m", top_range_m, "m", Check::positive());
    a("keep_out", keep_out, "[x, y, radius] m", Check::any());
    a("rings", rings, "", Check::closed(0.0, 1.0e5));
    a("ring_centre_z_m", ring_centre_z_m, "m", Check::any());
    a("ring_semi_axis_m", ring_semi_axis_m, "m", Check::positive());
    a("ring_tube_radius_m", ring_tube_radius_m, "m", Check::positive());
    a("max_attempts", max_attempts, "", Check::closed(1.0, 1.0e9));
  }
  void validate() const;
};

/// Explicit obstacles, one row each.
struct PrimitiveListParams {
  std::vector<std::vector<double>> cylinders;  // [x, y, z_lo, z_hi, radius] (m), vertical
  std::vector<std::vector<double>> boxes;      // [cx, cy, cz, size_x, size_y, size_z, yaw_deg]
  std::vector<std::vector<double>> spheres;    // [x, y, z, radius]
  std::vector<std::vector<double>>
      rings;  // [cx, cy, cz, yaw_deg, semi_axis_horizontal, semi_axis_vertical, tube_radius]
  std::vector<std::vector<double>> capsules;  // [ax, ay, az, bx, by, bz, radius]

  template <class A> void visit(A& a) {
    a("cylinders", cylinders, "[x, y, z_lo, z_hi, r] m", Check::any());
    a("boxes", boxes, "[cx, cy, cz, sx, sy, sz] m, yaw deg", Check::any());
    a("spheres", spheres, "[x, y, z, r] m", Check::any());
    a("rings", rings, "[cx, cy, cz] m, yaw deg, [a, b, tube r] m", Check::any());
    a("capsules", capsules, "[ax, ay, az, bx, by, bz, r] m", Check::any());
  }
  void validate() const;
};

struct WorldParams {
  WorldSource source = WorldSource::none;
  RandomForestParams random_forest;
  PrimitiveListParams primitives;
  std::string octomap_file;      // .bt or .ot, for source: octomap (relative to the working directory)
  bool ground_in_lidar = false;  // LiDAR returns from the ground plane z = 0 (the paper's comparison had none)
  int ring_segments = 24;        // capsules per ring (chord error r (1 - cos(pi/n)))
  /// Obstacles moving at constant velocity in W, beside any source: vertical cylinders, rows
  /// [x, y, z_lo, z_hi, radius, vx, vy] at t = 0 (m, m/s). The LiDAR sees them and they count in
  /// the clearance; the UGV's driver and body check do not see them.
  std::vector<std::vector<double>> moving_cylinders;

  template <class A> void visit(A& a) {
    a("source", source, "", Check::any());
    a("random_forest", random_forest);
    a("primitives", primitives);
    a("octomap_file", octomap_file, "", Check::any());
    a("ground_in_lidar", ground_in_lidar, "", Check::any());
    a("ring_segments", ring_segments, "", Check{6.0, 1000.0, false, false});
    a("moving_cylinders", moving_cylinders, "[x, y, z_lo, z_hi, r] m, [vx, vy] m/s", Check::any());
  }
  void validate() const;
};

/// What an obstacle is, for reports ("obstacle 17: cylinder").
struct ObstacleInfo {
  ShapeType kind;
  bool ring = false;
};

/// An obstacle moving at constant velocity in W: its primitive at t = 0 and its velocity.
struct MovingPrimitive {
  Primitive at_zero;
  Eigen::Vector3d velocity_W = Eigen::Vector3d::Zero();  // (m/s)
  /// The primitive at time t (s).
  Primitive at(double t) const {
    Primitive p = at_zero;
    p.centre += t * velocity_W, p.end += t * velocity_W;
    return p;
  }
};

class World {
 public:
  World() = default;
  std::span<const Primitive> primitives() const { return primitives_; }
  std::span<const ObstacleInfo> obstacles() const { return obstacles_; }
  /// Bounds of all static geometry (empty for a world with nothing in it).
  const Aabb& bounds() const { return bounds_; }
  /// Obstacles that move (world.moving_cylinders); their obstacle indices follow the static ones'.
  std::span<const MovingPrimitive> moving() const { return moving_; }
  bool is_moving(int obstacle) const { return !moving_.empty() && obstacle >= moving_.front().at_zero.obstacle; }
  void add_moving(const MovingPrimitive& m) { moving_.push_back(m); }
  bool ground_in_lidar() const { return ground_in_lidar_; }
  /// The occupancy tree of an OctoMap world (null otherwise).
  const std::shared_ptr<const octomap::OcTree>& octree() const { return octree_; }

  void add(const Primitive& p);
  int add_obstacle(ShapeType kind, bool ring);
  void add_ring(const Eigen::Vector3d& centre, double yaw, double a, double b, double tube, int segments);
  void set_ground_in_lidar(bool on) { ground_in_lidar_ = on; }
  void set_octree(std::shared_ptr<const octomap::OcTree> tree);

  /// Brute-force signed distance over all primitives (reference for tests), with the obstacle.
  double brute_force_distance(const Eigen::Vector3d& p, int* obstacle) const;

 private:
  std::vector<Primitive> primitives_;
  std::vector<ObstacleInfo> obstacles_;
  std::vector<MovingPrimitive> moving_;
  Aabb bounds_;
  bool ground_in_lidar_ = false;
  std::shared_ptr<const octomap::OcTree> octree_;
};

/// Builds the configured world; random forests draw from `rng` (the run's "map" stream).
/// Throws std::runtime_error for an unreadable OctoMap file or an unplaceable forest.
World build_world(const WorldParams& params, Rng& rng);
World generate_random_forest(const RandomForestParams& params, int ring_segments, Rng& rng);

/// OctoMap of the primitives at `resolution` (m): every voxel whose centre is inside a primitive.
std::unique_ptr<octomap::OcTree> voxelize(const World& world, double resolution);
/// Primitives as YAML rows in the `world.primitives` format (a loadable parameter set).
std::string primitives_yaml(const World& world);

}  // namespace conisim
