#include "conisim/perception/frame_assembly.hpp"

#include <cmath>

namespace conisim {

void VoxelGrid::filter(std::vector<Eigen::Vector3f>& points, double voxel) {
  if (voxel <= 0.0 || points.empty()) return;
  std::size_t cap = 1;
  while (cap < 2 * points.size()) cap <<= 1;
  if (table_.size() < cap) table_.resize(cap);
  const std::size_t mask = table_.size() - 1;
  for (auto& s : table_) s.index = -1;
  sums_.clear();
  const double inv = 1.0 / voxel;
  for (const Eigen::Vector3f& p : points) {
    // 21 bits per axis around an offset: +-104 km at 0.1 m voxels.
    const auto q = [&](float v) {
      return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v * inv)) + (1 << 20)) & 0x1FFFFF;
    };
    const std::uint64_t key = q(p.x()) | (q(p.y()) << 21) | (q(p.z()) << 42);
    std::size_t h = static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> 20) & mask;
    while (table_[h].index >= 0 && table_[h].key != key) h = (h + 1) & mask;
    if (table_[h].index < 0) {
      table_[h] = {key, static_cast<std::int32_t>(sums_.size())};
      sums_.emplace_back(0.0, 0.0, 0.0, 0.0);
    }
    sums_[table_[h].index] += Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
  }
  points.resize(sums_.size());
  for (std::size_t i = 0; i < sums_.size(); ++i) points[i] = (sums_[i].head<3>() / sums_[i][3]).cast<float>();
}

FrameAssembler::FrameAssembler(const PerceptionParams& params, const Eigen::Isometry3d& T_BS,
                               const Eigen::Vector3d& ugv_box_min_N, const Eigen::Vector3d& ugv_box_max_N)
    : params_(params), T_BS_(T_BS), box_min_(ugv_box_min_N), box_max_(ugv_box_max_N) {}

void FrameAssembler::push_estimate(double t, const RelativeState& x) {
  history_[history_head_] = {t, Pose{x.p_NB_N, x.q_NB}};
  history_head_ = (history_head_ + 1) % history_.size();
  history_size_ = std::min(history_size_ + 1, history_.size());
}

Pose FrameAssembler::estimate_at(double t) const {
  // Newest first; the history is short, so a linear walk is fine.
  const std::size_t n = history_.size();
  const auto& newest = history_[(history_head_ + n - 1) % n];
  if (!params_.deskew || t >= newest.first) return newest.second;
  for (std::size_t k = 1; k < history_size_; ++k) {
    const auto& later = history_[(history_head_ + n - k) % n];
    const auto& earlier = history_[(history_head_ + n - k - 1) % n];
    if (t >= earlier.first) {
      const double s = (t - earlier.first) / std::max(later.first - earlier.first, 1e-12);
      return interpolate(earlier.second, later.second, s);
    }
  }
  return history_[(history_head_ + n - history_size_) % n].second;  // older than the history: the oldest
}

void FrameAssembler::assemble(const LidarScan& frame, std::vector<Eigen::Vector3f>* out) {
  out->clear();
  if (history_size_ == 0) return;
  const Eigen::Vector3d lo = box_min_.array() - params_.ugv_filter_margin_m,
                        hi = box_max_.array() + params_.ugv_filter_margin_m;
  const double r2 = params_.self_filter_radius_m * params_.self_filter_radius_m;
  Pose pose = estimate_at(frame.t_end);
  for (std::size_t i = 0; i < frame.points_S.size(); ++i) {
    if (!frame.points_S[i].allFinite()) {
      ++nonfinite_points_;
      continue;
    }
    const Eigen::Vector3d p_B = T_BS_ * frame.points_S[i].cast<double>();
    if (p_B.squaredNorm() < r2) continue;  // the UAV's own body
    if (params_.deskew) pose = estimate_at(frame.t_start + frame.time_s[i]);
    const Eigen::Vector3d p_N = pose.p + pose.q * p_B;
    if (params_.filter_ugv_body && (p_N.array() >= lo.array()).all() && (p_N.array() <= hi.array()).all()) continue;
    out->push_back(p_N.cast<float>());
  }
  grid_.filter(*out, params_.voxel_size_m);
}

}  // namespace conisim
