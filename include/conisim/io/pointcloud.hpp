#pragma once
// Point-cloud files: PCD v0.7 (ASCII and binary; what CloudCompare and pcl_viewer read) and CSV
// "x,y,z". Readers throw conisim::InputError naming the file and the line (or byte offset).
#include <Eigen/Core>
#include <filesystem>
#include <vector>

namespace conisim::io {

void write_pcd(const std::filesystem::path& file, const std::vector<Eigen::Vector3f>& points, bool binary);
std::vector<Eigen::Vector3f> read_pcd(const std::filesystem::path& file);
std::vector<Eigen::Vector3f> read_xyz_csv(const std::filesystem::path& file);

}  // namespace conisim::io
