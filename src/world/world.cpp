#include "conisim/world/world.hpp"

#include <octomap/OcTree.h>

#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "conisim/core/input_file.hpp"
#include "conisim/math/rotation.hpp"

namespace conisim {
namespace {

void check_rows(const std::vector<std::vector<double>>& rows, std::size_t width, const std::string& key,
                const char* layout) {
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string where = key + "[" + std::to_string(i) + "]";
    if (rows[i].size() != width)
      throw ValidationError(where, "expected " + std::to_string(width) + " numbers " + layout + ", got " +
                                       std::to_string(rows[i].size()));
    for (double x : rows[i])
      if (!std::isfinite(x)) throw ValidationError(where, "values must be finite");
  }
}

void check_range(const Eigen::Vector2d& r, const std::string& key) {
  if (r.x() > r.y()) throw ValidationError(key, "expected [low, high] with low <= high");
}

}  // namespace

void RandomForestParams::validate() const {
  check_range(diameter_base_m, "diameter_base_m");
  check_range(diameter_scale, "diameter_scale");
  check_range(top_range_m, "top_range_m");
  check_range(ring_centre_z_m, "ring_centre_z_m");
  check_range(ring_semi_axis_m, "ring_semi_axis_m");
  check_rows(keep_out, 3, "keep_out", "[x, y, radius]");
  for (std::size_t i = 0; i < keep_out.size(); ++i)
    if (keep_out[i][2] < 0.0) throw ValidationError("keep_out[" + std::to_string(i) + "]", "radius must be >= 0");
}

void PrimitiveListParams::validate() const {
  check_rows(cylinders, 5, "cylinders", "[x, y, z_lo, z_hi, radius]");
  check_rows(boxes, 7, "boxes", "[cx, cy, cz, size_x, size_y, size_z, yaw_deg]");
  check_rows(spheres, 4, "spheres", "[x, y, z, radius]");
  check_rows(rings, 7, "rings", "[cx, cy, cz, yaw_deg, a, b, tube_radius]");
  check_rows(capsules, 7, "capsules", "[ax, ay, az, bx, by, bz, radius]");
  auto positive = [](const std::vector<std::vector<double>>& rows, std::initializer_list<int> cols,
                     const std::string& key) {
    for (std::size_t i = 0; i < rows.size(); ++i)
      for (int c : cols)
        if (!(rows[i][c] > 0.0))
          throw ValidationError(key + "[" + std::to_string(i) + "]", "sizes and radii must be > 0");
  };
  positive(cylinders, {4}, "cylinders");
  positive(boxes, {3, 4, 5}, "boxes");
  positive(spheres, {3}, "spheres");
  positive(rings, {4, 5, 6}, "rings");
  positive(capsules, {6}, "capsules");
  for (std::size_t i = 0; i < cylinders.size(); ++i)
    if (!(cylinders[i][3] > cylinders[i][2]))
      throw ValidationError("cylinders[" + std::to_string(i) + "]", "z_hi must be above z_lo");
}

void WorldParams::validate() const {
  auto within = [](const std::string& prefix, auto&& f) {
    try {
      f();
    } catch (const ValidationError& e) {
      throw ValidationError(prefix + "." + e.key, e.what());
    }
  };
  within("random_forest", [&] { random_forest.validate(); });
  within("primitives", [&] { primitives.validate(); });
  if (source == WorldSource::octomap && octomap_file.empty())
    throw ValidationError("octomap_file", "source: octomap needs a .bt or .ot file");
  check_rows(moving_cylinders, 7, "moving_cylinders", "[x, y, z_lo, z_hi, radius, vx, vy]");
  for (std::size_t i = 0; i < moving_cylinders.size(); ++i) {
    const auto& r = moving_cylinders[i];
    if (!(r[4] > 0.0)) throw ValidationError("moving_cylinders[" + std::to_string(i) + "]", "radius must be > 0");
    if (!(r[3] > r[2])) throw ValidationError("moving_cylinders[" + std::to_string(i) + "]", "z_hi must be above z_lo");
  }
}

void World::add(const Primitive& p) {
  primitives_.push_back(p);
  bounds_.extend(conisim::bounds(p));
}

int World::add_obstacle(ShapeType kind, bool ring) {
  obstacles_.push_back({kind, ring});
  return static_cast<int>(obstacles_.size()) - 1;
}

void World::add_ring(const Eigen::Vector3d& centre, double yaw, double a, double b, double tube, int segments) {
  // An ellipse in the vertical plane through `centre` whose horizontal axis points along yaw.
  const int id = add_obstacle(ShapeType::capsule, true);
  const Eigen::Vector3d u(std::cos(yaw), std::sin(yaw), 0.0), w(0.0, 0.0, 1.0);
  auto point = [&](int k) {
    const double th = 2.0 * kPi * k / segments;
    return Eigen::Vector3d(centre + a * std::cos(th) * u + b * std::sin(th) * w);
  };
  for (int k = 0; k < segments; ++k) add(Primitive::capsule(point(k), point(k + 1), tube, id));
}

void World::set_octree(std::shared_ptr<const octomap::OcTree> tree) {
  octree_ = std::move(tree);
  if (octree_) {
    double x0, y0, z0, x1, y1, z1;
    octree_->getMetricMin(x0, y0, z0);
    octree_->getMetricMax(x1, y1, z1);
    Aabb b;
    b.lo = Eigen::Vector3d(x0, y0, z0);
    b.hi = Eigen::Vector3d(x1, y1, z1);
    bounds_.extend(b);
  }
}

double World::brute_force_distance(const Eigen::Vector3d& p, int* obstacle) const {
  double best = std::numeric_limits<double>::infinity();
  int id = -1;
  for (const Primitive& s : primitives_) {
    const double d = signed_distance(s, p);
    if (d < best) best = d, id = s.obstacle;
  }
  if (obstacle) *obstacle = id;
  return best;
}

World generate_random_forest(const RandomForestParams& p, int ring_segments, Rng& rng) {
  World w;
  struct Disc {
    double x, y, r;
  };
  std::vector<Disc> placed;
  const double x0 = p.centre_xy_m.x() - 0.5 * p.size_xy_m.x(), y0 = p.centre_xy_m.y() - 0.5 * p.size_xy_m.y();
  // The placed centres in a spatial hash of cells a hair wider than the spacing: every centre
  // closer than the spacing to a candidate is in the candidate's 3x3 cells (the margin covers
  // rounding at cell borders), so the accept decisions, and the forest, are exactly those of
  // comparing with every centre, in expected linear instead of quadratic time.
  const double spacing = p.min_centre_spacing_m, cell = spacing * (1.0 + 1e-9);
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> grid;
  auto cell_of = [&](double v, double v0) { return static_cast<std::int64_t>(std::floor((v - v0) / cell)); };
  auto key = [](std::int64_t i, std::int64_t j) {
    return (static_cast<std::uint64_t>(i) << 32) ^ static_cast<std::uint64_t>(static_cast<std::uint32_t>(j));
  };
  int attempts = 0;
  while (static_cast<int>(placed.size()) < p.pillars) {
    if (++attempts > p.max_attempts)
      throw InputError("random forest: placed only " + std::to_string(placed.size()) + " of " +
                       std::to_string(p.pillars) + " pillars in " + std::to_string(p.max_attempts) +
                       " attempts (map too small for this count and spacing)");
    const double x = rng.uniform(x0, x0 + p.size_xy_m.x()), y = rng.uniform(y0, y0 + p.size_xy_m.y());
    // One draw per statement: the operands of * are unsequenced too (GCC and clang draw the left first).
    const double d_base = rng.uniform(p.diameter_base_m.x(), p.diameter_base_m.y());
    const double d = d_base * rng.uniform(p.diameter_scale.x(), p.diameter_scale.y());
    const double top = p.full_height ? p.height_m : rng.uniform(p.top_range_m.x(), p.top_range_m.y());
    bool ok = true;
    for (const auto& k : p.keep_out) ok = ok && std::hypot(x - k[0], y - k[1]) >= k[2] + 0.5 * d;
    const std::int64_t ci = spacing > 0.0 ? cell_of(x, x0) : 0, cj = spacing > 0.0 ? cell_of(y, y0) : 0;
    if (spacing > 0.0)
      for (std::int64_t di = -1; di <= 1 && ok; ++di)
        for (std::int64_t dj = -1; dj <= 1 && ok; ++dj)
          if (const auto it = grid.find(key(ci + di, cj + dj)); it != grid.end())
            for (const std::size_t k : it->second) ok = ok && std::hypot(x - placed[k].x, y - placed[k].y) >= spacing;
    if (!ok) continue;
    if (spacing > 0.0) grid[key(ci, cj)].push_back(placed.size());
    placed.push_back({x, y, 0.5 * d});
    w.add(Primitive::cylinder(x, y, 0.0, top, 0.5 * d, w.add_obstacle(ShapeType::cylinder, false)));
  }
  for (int i = 0; i < p.rings; ++i) {
    // One draw per statement: the order of a call's arguments is unspecified (GCC draws the last
    // first, clang the first), so z, y, x, the order every result so far was drawn in.
    const double cz = rng.uniform(p.ring_centre_z_m.x(), p.ring_centre_z_m.y());
    const double cy = rng.uniform(y0, y0 + p.size_xy_m.y());
    const double cx = rng.uniform(x0, x0 + p.size_xy_m.x());
    const Eigen::Vector3d c(cx, cy, cz);
    const double yaw = rng.uniform(0.0, kPi);
    const double a = rng.uniform(p.ring_semi_axis_m.x(), p.ring_semi_axis_m.y());
    const double b = rng.uniform(p.ring_semi_axis_m.x(), p.ring_semi_axis_m.y());
    w.add_ring(c, yaw, a, b, p.ring_tube_radius_m, ring_segments);
  }
  return w;
}

World build_world(const WorldParams& params, Rng& rng) {
  World w;
  switch (params.source) {
    case WorldSource::none:
      break;
    case WorldSource::random_forest:
      w = generate_random_forest(params.random_forest, params.ring_segments, rng);
      break;
    case WorldSource::primitives: {
      const PrimitiveListParams& l = params.primitives;
      for (const auto& r : l.cylinders)
        w.add(Primitive::cylinder(r[0], r[1], r[2], r[3], r[4], w.add_obstacle(ShapeType::cylinder, false)));
      for (const auto& r : l.boxes)
        w.add(Primitive::box({r[0], r[1], r[2]}, 0.5 * Eigen::Vector3d(r[3], r[4], r[5]), deg2rad(r[6]),
                             w.add_obstacle(ShapeType::box, false)));
      for (const auto& r : l.spheres)
        w.add(Primitive::sphere({r[0], r[1], r[2]}, r[3], w.add_obstacle(ShapeType::sphere, false)));
      for (const auto& r : l.rings)
        w.add_ring({r[0], r[1], r[2]}, deg2rad(r[3]), r[4], r[5], r[6], params.ring_segments);
      for (const auto& r : l.capsules)
        w.add(Primitive::capsule({r[0], r[1], r[2]}, {r[3], r[4], r[5]}, r[6],
                                 w.add_obstacle(ShapeType::capsule, false)));
      break;
    }
    case WorldSource::octomap: {
      const std::string& f = params.octomap_file;
      require_input_file(f, "OctoMap file", kMaxOctomapFileBytes);  // octomap itself would read /dev/zero forever
      std::shared_ptr<octomap::OcTree> tree;
      if (f.ends_with(".bt")) {
        tree = std::make_shared<octomap::OcTree>(0.1);
        if (!tree->readBinary(f)) throw InputError(f + ": not a readable OctoMap binary (.bt) file");
      } else if (f.ends_with(".ot")) {
        std::unique_ptr<octomap::AbstractOcTree> t(octomap::AbstractOcTree::read(f));
        auto* oc = dynamic_cast<octomap::OcTree*>(t.get());
        if (!oc) throw InputError(f + ": not a readable OctoMap OcTree (.ot) file");
        t.release();
        tree.reset(oc);
      } else {
        throw InputError(f + ": expected an OctoMap .bt or .ot file");
      }
      if (tree->size() == 0) throw InputError(f + ": the OctoMap holds no nodes");
      w.set_octree(std::move(tree));
      break;
    }
  }
  w.set_ground_in_lidar(params.ground_in_lidar);
  for (const auto& r : params.moving_cylinders)
    w.add_moving({Primitive::cylinder(r[0], r[1], r[2], r[3], r[4], w.add_obstacle(ShapeType::cylinder, false)),
                  Eigen::Vector3d(r[5], r[6], 0.0)});
  return w;
}

std::unique_ptr<octomap::OcTree> voxelize(const World& world, double resolution) {
  auto tree = std::make_unique<octomap::OcTree>(resolution);
  for (const Primitive& s : world.primitives()) {
    const Aabb b = bounds(s);
    const Eigen::Vector3i lo = (b.lo / resolution).array().floor().cast<int>();
    const Eigen::Vector3i hi = (b.hi / resolution).array().floor().cast<int>();
    for (int i = lo.x(); i <= hi.x(); ++i)
      for (int j = lo.y(); j <= hi.y(); ++j)
        for (int k = lo.z(); k <= hi.z(); ++k) {
          const Eigen::Vector3d c = (Eigen::Vector3d(i, j, k).array() + 0.5) * resolution;
          if (signed_distance(s, c) <= 0.0) tree->updateNode(octomap::point3d(c.x(), c.y(), c.z()), true, true);
        }
  }
  tree->updateInnerOccupancy();
  tree->prune();
  return tree;
}

std::string primitives_yaml(const World& world) {
  std::ostringstream cyl, box, sph, cap;
  cyl.precision(17), box.precision(17), sph.precision(17), cap.precision(17);
  for (const Primitive& s : world.primitives()) {
    switch (s.type) {
      case ShapeType::cylinder:
        cyl << "      - [" << s.centre.x() << ", " << s.centre.y() << ", " << s.centre.z() - s.half_height << ", "
            << s.centre.z() + s.half_height << ", " << s.radius << "]\n";
        break;
      case ShapeType::box:
        box << "      - [" << s.centre.x() << ", " << s.centre.y() << ", " << s.centre.z() << ", "
            << 2 * s.half_extents.x() << ", " << 2 * s.half_extents.y() << ", " << 2 * s.half_extents.z() << ", "
            << rad2deg(s.yaw) << "]\n";
        break;
      case ShapeType::sphere:
        sph << "      - [" << s.centre.x() << ", " << s.centre.y() << ", " << s.centre.z() << ", " << s.radius << "]\n";
        break;
      case ShapeType::capsule:
        cap << "      - [" << s.centre.x() << ", " << s.centre.y() << ", " << s.centre.z() << ", " << s.end.x() << ", "
            << s.end.y() << ", " << s.end.z() << ", " << s.radius << "]\n";
        break;
    }
  }
  auto section = [](const char* key, const std::ostringstream& rows) {
    const std::string r = rows.str();
    return std::string("    ") + key + ":" + (r.empty() ? " []\n" : "\n" + r);
  };
  return "# conisim world export: load with `include: [this_file.yaml]`\nworld:\n  source: primitives\n  "
         "primitives:\n" +
         section("cylinders", cyl) + section("boxes", box) + section("spheres", sph) + section("capsules", cap);
}

}  // namespace conisim
