// The PCL templates voxcap uses with its own point type, instantiated once here so that no other
// translation unit compiles them (PCL's precompiled library does not know VoxelPoint).

#include <pcl/impl/pcl_base.hpp>
#include <pcl/filters/impl/filter.hpp>
#include <pcl/filters/impl/filter_indices.hpp>
#include <pcl/kdtree/impl/kdtree_flann.hpp>
#include <pcl/search/impl/kdtree.hpp>
#include <pcl/search/impl/search.hpp>

#include "voxcap/core/voxel_point.h"

template class pcl::PCLBase<voxcap::VoxelPoint>;
template class pcl::Filter<voxcap::VoxelPoint>;
template class pcl::FilterIndices<voxcap::VoxelPoint>;
template class pcl::KdTreeFLANN<voxcap::VoxelPoint>;
template class pcl::search::Search<voxcap::VoxelPoint>;
template class pcl::search::KdTree<voxcap::VoxelPoint>;
