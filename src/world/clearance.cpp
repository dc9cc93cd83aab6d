#include "conisim/world/clearance.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <octomap/OcTree.h>

#include <vector>

namespace conisim {

struct ClearanceQuery::Impl {
  const World* world = nullptr;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  std::vector<int> piece_of;  // object index -> primitive index (-1 for the octree)
  fcl::DynamicAABBTreeCollisionManagerd manager;
  std::shared_ptr<fcl::Sphered> query_sphere = std::make_shared<fcl::Sphered>(1.0);
  std::unique_ptr<fcl::CollisionObjectd> query_object;
  std::shared_ptr<fcl::Boxd> query_box = std::make_shared<fcl::Boxd>(1.0, 1.0, 1.0);
  std::unique_ptr<fcl::CollisionObjectd> box_object = std::make_unique<fcl::CollisionObjectd>(query_box);

  struct DistanceData {
    Impl* self;
    double radius;
    Eigen::Vector3d p;
    Clearance best;
  };

  static bool distance_callback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data, double& dist) {
    auto* d = static_cast<DistanceData*>(data);
    fcl::CollisionObjectd* other = o1 == d->self->query_object.get() ? o2 : o1;
    const int piece = static_cast<int>(reinterpret_cast<std::intptr_t>(other->getUserData()));
    double dd;
    if (piece >= 0) {
      const Primitive& s = d->self->world->primitives()[piece];
      fcl::DistanceRequestd req;
      fcl::DistanceResultd res;
      fcl::distance(d->self->query_object.get(), other, req, res);
      // FCL's sphere-primitive distances are exact; on penetration it returns -1: use the SDF.
      dd = res.min_distance > 0.0 ? res.min_distance : signed_distance(s, d->p) - d->radius;
      if (dd < d->best.distance_m) d->best = {dd, s.obstacle};
    } else {
      dd = d->self->octree_distance(other, d->p, d->radius);
      if (dd < d->best.distance_m) d->best = {dd, -1};
    }
    // The manager prunes subtrees whose AABB distance is >= dist; overlapping AABBs have distance
    // 0, so a negative best would prune deeper penetrations: never report below a hair above 0.
    dist = std::max(d->best.distance_m, 1e-12);
    return false;
  }

  /// Distance from p (inside occupied space) to the nearest free voxel, searched in growing
  /// shells of voxels up to 2 m (the depth reported beyond that is 2 m).
  double free_space_distance(const Eigen::Vector3d& p) const {
    const octomap::OcTree& tree = *world->octree();
    const double res = tree.getResolution();
    const octomap::OcTreeKey c = tree.coordToKey(p.x(), p.y(), p.z());
    const int max_shell = static_cast<int>(std::ceil(2.0 / res));
    double best = 2.0;
    for (int k = 1; k <= max_shell; ++k) {
      if (best <= (k - 1) * res) break;  // nothing in this shell or beyond can be closer
      for (int i = -k; i <= k; ++i)
        for (int j = -k; j <= k; ++j)
          for (int l = -k; l <= k; ++l) {
            if (std::max({std::abs(i), std::abs(j), std::abs(l)}) != k) continue;
            octomap::OcTreeKey key(c[0] + i, c[1] + j, c[2] + l);
            const octomap::OcTreeNode* n = tree.search(key);
            if (n && tree.isNodeOccupied(n)) continue;
            const octomap::point3d v = tree.keyToCoord(key);
            const Primitive voxel =
                Primitive::box({v.x(), v.y(), v.z()}, Eigen::Vector3d::Constant(0.5 * res), 0.0, -1);
            best = std::min(best, std::max(signed_distance(voxel, p), 0.0));
          }
    }
    return best;
  }

  double octree_distance(fcl::CollisionObjectd* tree_object, const Eigen::Vector3d& p, double radius) {
    fcl::DistanceRequestd req;
    fcl::DistanceResultd res;
    fcl::distance(query_object.get(), tree_object, req, res);
    if (res.min_distance > 0.0) return res.min_distance;
    const octomap::OcTree& tree = *world->octree();
    const octomap::OcTreeNode* here = tree.search(p.x(), p.y(), p.z());
    if (here && tree.isNodeOccupied(here)) return -free_space_distance(p) - radius;
    // The centre is free: exact distance to the occupied voxels around the sphere.
    const double reach = radius + 2.0 * tree.getResolution();
    double best = std::numeric_limits<double>::infinity();
    for (auto it = tree.begin_leafs_bbx(octomap::point3d(p.x() - reach, p.y() - reach, p.z() - reach),
                                        octomap::point3d(p.x() + reach, p.y() + reach, p.z() + reach));
         it != tree.end_leafs_bbx(); ++it) {
      if (!tree.isNodeOccupied(*it)) continue;
      const double h = 0.5 * it.getSize();
      const Primitive voxel = Primitive::box({it.getX(), it.getY(), it.getZ()}, Eigen::Vector3d::Constant(h), 0.0, -1);
      best = std::min(best, signed_distance(voxel, p) - radius);
    }
    return std::isfinite(best) ? best : 0.0;
  }
};

ClearanceQuery::ClearanceQuery(const World& world) : impl_(std::make_unique<Impl>()) {
  impl_->world = &world;
  std::vector<fcl::CollisionObjectd*> raw;
  const auto& prims = world.primitives();
  for (std::size_t i = 0; i < prims.size(); ++i) {
    const Primitive& s = prims[i];
    std::shared_ptr<fcl::CollisionGeometryd> geom;
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    switch (s.type) {
      case ShapeType::cylinder:
        geom = std::make_shared<fcl::Cylinderd>(s.radius, 2.0 * s.half_height);
        tf.translation() = s.centre;
        break;
      case ShapeType::box:
        geom = std::make_shared<fcl::Boxd>(2.0 * s.half_extents);
        tf.translation() = s.centre;
        tf.linear() = Eigen::AngleAxisd(s.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        break;
      case ShapeType::sphere:
        geom = std::make_shared<fcl::Sphered>(s.radius);
        tf.translation() = s.centre;
        break;
      case ShapeType::capsule: {
        const Eigen::Vector3d ab = s.end - s.centre;
        geom = std::make_shared<fcl::Capsuled>(s.radius, ab.norm());
        tf.translation() = 0.5 * (s.centre + s.end);
        tf.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), ab).toRotationMatrix();
        break;
      }
    }
    auto obj = std::make_unique<fcl::CollisionObjectd>(geom, tf);
    obj->computeAABB();
    obj->setUserData(reinterpret_cast<void*>(static_cast<std::intptr_t>(i)));
    raw.push_back(obj.get());
    impl_->objects.push_back(std::move(obj));
  }
  if (world.octree()) {
    auto geom = std::make_shared<fcl::OcTreed>(world.octree());
    auto obj = std::make_unique<fcl::CollisionObjectd>(geom, fcl::Transform3d::Identity());
    obj->computeAABB();
    obj->setUserData(reinterpret_cast<void*>(static_cast<std::intptr_t>(-1)));
    raw.push_back(obj.get());
    impl_->objects.push_back(std::move(obj));
  }
  impl_->manager.registerObjects(raw);
  impl_->manager.setup();
  impl_->query_object = std::make_unique<fcl::CollisionObjectd>(impl_->query_sphere);
}

ClearanceQuery::~ClearanceQuery() = default;

Clearance ClearanceQuery::sphere(const Eigen::Vector3d& p_W, double radius) {
  if (impl_->objects.empty()) return {};
  if (impl_->query_sphere->radius != radius) {
    impl_->query_sphere->radius = radius;
    impl_->query_sphere->computeLocalAABB();
  }
  impl_->query_object->setTranslation(p_W);
  impl_->query_object->computeAABB();  // FCL 0.7: stale AABBs otherwise
  Impl::DistanceData data{impl_.get(), radius, p_W, {}};
  impl_->manager.distance(impl_->query_object.get(), &data, &Impl::distance_callback);
  return data.best;
}

bool ClearanceQuery::box_collides(const Eigen::Vector3d& size, const Eigen::Vector3d& centre_W,
                                  const Eigen::Quaterniond& q_W, int* obstacle) {
  if (impl_->objects.empty()) return false;
  // Reused query object: no allocation per call (the simulation asks at the UGV driver rate).
  if (impl_->query_box->side != size) {
    impl_->query_box->side = size;
    impl_->query_box->computeLocalAABB();
  }
  fcl::CollisionObjectd& box = *impl_->box_object;
  box.setTranslation(centre_W);
  box.setRotation(q_W.toRotationMatrix());
  box.computeAABB();
  struct Data {
    const World* world;
    bool hit = false;
    int obstacle = -1;
    fcl::CollisionObjectd* self;
  } data{impl_->world, false, -1, &box};
  impl_->manager.collide(&box, &data, [](fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* d) {
    auto* cd = static_cast<Data*>(d);
    fcl::CollisionObjectd* other = o1 == cd->self ? o2 : o1;
    fcl::CollisionRequestd req;
    fcl::CollisionResultd res;
    if (fcl::collide(o1, o2, req, res) > 0) {
      cd->hit = true;
      const int piece = static_cast<int>(reinterpret_cast<std::intptr_t>(other->getUserData()));
      cd->obstacle = piece >= 0 ? cd->world->primitives()[piece].obstacle : -1;
      return true;  // done
    }
    return false;
  });
  if (obstacle) *obstacle = data.obstacle;
  return data.hit;
}

}  // namespace conisim
