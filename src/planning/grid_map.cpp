#include "conisim/planning/grid_map.hpp"

#include <cmath>

namespace conisim {

LocalGridMap::LocalGridMap(const GridMapParams& params) : params_(params) {
  const double res = params_.resolution_m;
  const int nxy = 2 * static_cast<int>(std::ceil(params_.half_extent_xy_m / res));
  const int nz = static_cast<int>(std::ceil((params_.z_max_m - params_.z_min_m) / res));
  dims_ = Eigen::Vector3i(nxy, nxy, nz);
  occ_.assign(static_cast<std::size_t>(params_.planar ? static_cast<std::int64_t>(nxy) * nxy : cell_count()), 0);
  // Inflation: every cell whose centre lies within the radius of the occupied cell's centre.
  const int k = static_cast<int>(std::ceil(params_.inflation_m / res - 1e-9));
  const int kz = params_.planar ? 0 : k;
  for (int dz = -kz; dz <= kz; ++dz)
    for (int dy = -k; dy <= k; ++dy)
      for (int dx = -k; dx <= k; ++dx)
        if ((dx * dx + dy * dy + dz * dz) * res * res <= params_.inflation_m * params_.inflation_m + 1e-9)
          stencil_.emplace_back(dx, dy, dz);
}

bool LocalGridMap::in_box(const Eigen::Vector3i& c) const {
  return c.x() >= 0 && c.y() >= 0 && c.z() >= 0 && c.x() < dims_.x() && c.y() < dims_.y() && c.z() < dims_.z();
}

Eigen::Vector3i LocalGridMap::cell_of(const Eigen::Vector3d& p) const {
  // Clamped before the cast (out-of-range float to int is undefined); far cells are out of box anyway.
  const Eigen::Vector3d u = ((p - origin_N_) / params_.resolution_m).cwiseMax(-1e9).cwiseMin(1e9);
  return Eigen::Vector3i(static_cast<int>(std::floor(u.x())), static_cast<int>(std::floor(u.y())),
                         static_cast<int>(std::floor(u.z())));
}

Eigen::Vector3d LocalGridMap::centre_of(const Eigen::Vector3i& c) const {
  return origin_N_ + (c.cast<double>() + Eigen::Vector3d::Constant(0.5)) * params_.resolution_m;
}

bool LocalGridMap::occupied(const Eigen::Vector3i& c) const {
  if (c.z() < 0 || c.z() >= dims_.z()) return true;  // below the floor or above the ceiling
  if (!in_box(c)) return false;
  return occ_[static_cast<std::size_t>(slot(c))] != 0;
}

bool LocalGridMap::occupied(const Eigen::Vector3d& p) const {
  if (!p.allFinite()) return true;
  return occupied(cell_of(p));
}

void LocalGridMap::build(std::span<const Eigen::Vector3f> points, const Eigen::Vector3d& centre) {
  for (const std::int64_t i : touched_) occ_[static_cast<std::size_t>(i)] = 0;
  touched_.clear();
  voxels_.clear();
  const double res = params_.resolution_m;
  // Snap the box to the grid so a voxel's cell does not depend on where the UAV is.
  const Eigen::Vector3d corner(centre.x() - 0.5 * dims_.x() * res, centre.y() - 0.5 * dims_.y() * res, params_.z_min_m);
  origin_N_ = Eigen::Vector3d(std::floor(corner.x() / res) * res, std::floor(corner.y() / res) * res, params_.z_min_m);
  for (const Eigen::Vector3f& q : points) {
    if (!q.allFinite()) continue;
    const Eigen::Vector3i c = cell_of(q.cast<double>());
    if (!in_box(c)) continue;
    std::uint8_t& cell = occ_[static_cast<std::size_t>(slot(c))];
    if (cell == 2) continue;
    if (cell == 0) touched_.push_back(slot(c));
    cell = 2;
    voxels_.push_back(centre_of(c).cast<float>());
    for (const Eigen::Vector3i& d : stencil_) {
      const Eigen::Vector3i n = c + d;
      if (!in_box(n)) continue;
      std::uint8_t& nb = occ_[static_cast<std::size_t>(slot(n))];
      if (nb == 0) nb = 1, touched_.push_back(slot(n));
    }
  }
}

}  // namespace conisim
