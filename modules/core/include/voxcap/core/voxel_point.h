#pragma once
// The point type of voxel clouds: a voxel centre (metres, world frame), the body part it belongs to
// (`label`, so pcl_viewer colours by it) and its connectivity class (paper Sec. 4).

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/register_point_struct.h>

#include <cstdint>

namespace voxcap {

// Connectivity class of a voxel (paper Sec. 4): surface voxels have an empty 6-neighbour,
// interior voxels lie deep inside, middle voxels are in between.
enum class VoxelClass : std::uint8_t { Unclassified = 0, Surface = 1, Middle = 2, Interior = 3 };

struct EIGEN_ALIGN16 VoxelPoint {
  PCL_ADD_POINT4D;
  std::uint32_t label;       // BodyPart id, 0 = none
  std::uint8_t voxel_class;  // VoxelClass
  PCL_MAKE_ALIGNED_OPERATOR_NEW

  VoxelPoint() : x(0), y(0), z(0), label(0), voxel_class(0) { data[3] = 1.0f; }
  VoxelPoint(float px, float py, float pz, std::uint32_t l = 0)
      : x(px), y(py), z(pz), label(l), voxel_class(0) {
    data[3] = 1.0f;
  }
};

using LabelledCloud = pcl::PointCloud<VoxelPoint>;

}  // namespace voxcap

POINT_CLOUD_REGISTER_POINT_STRUCT(voxcap::VoxelPoint,
                                  (float, x, x)(float, y, y)(float, z, z)(std::uint32_t, label,
                                                                          label)(std::uint8_t,
                                                                                 voxel_class,
                                                                                 voxel_class))
