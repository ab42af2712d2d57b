#pragma once
// Link against voxcap::pcl_types to use these PCL templates with voxcap::VoxelPoint; they are
// compiled once, in src/pcl_instantiations.cpp:
//   pcl::PCLBase, pcl::Filter, pcl::FilterIndices, pcl::KdTreeFLANN, pcl::search::Search,
//   pcl::search::KdTree.
// (Registration templates - ICP, LM estimation - are instantiated by their one user, tracking's
// limb_icp.cpp, since PCL defines them in their headers.)
#include "voxcap/core/voxel_point.h"
