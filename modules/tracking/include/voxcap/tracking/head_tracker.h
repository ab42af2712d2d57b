#pragma once
// Paper Sec. 4.1, head detection by spherical-crust fitting.
//  - A template of a ball of radius r_head (the head) inside a crust (the shell up to r_head +
//  crust)
//    is centred at P_head^{t-1}; C_0^t is the template centre near it that best separates voxels
//    inside the ball from voxels in the crust (a head is a ball with empty space around it, except
//    below).
//  - Eq. (4): N_i^t = P_head^{t-1} + i (C_0^t - P_head^{t-1}) / |C_0^t - P_head^{t-1}|, stepping i
//  by
//    one voxel; C_i^t is the centroid of the voxels inside the sphere at N_i^t; stop when
//    ||C_n^t - N_n^t|| < Thresh and take P_head^t = N_n^t. A few mean-shift steps (N <- C) then
//    settle the centre (our addition; the paper stops at N_n).
//  - The neck: the mean B^t of the junction voxels between the head and the body (the crust voxels
//    below the head), placed at the subject's head-to-neck distance along head -> B.

#include <Eigen/Core>
#include <vector>

namespace voxcap {

struct HeadOptions {
  double search_radius = 0.12;  // metres around the previous head for C_0
  double crust = 0.05;          // crust thickness, metres
  double thresh = 0.005;        // Eq. (4) stopping threshold, metres
  int mean_shift_steps = 3;
};

struct HeadFit {
  bool ok = false;
  Eigen::Vector3d head, neck, crust_centre;  // P_head^t, neck point, C_0^t
  int iterations = 0;
};

HeadFit fitHead(const std::vector<Eigen::Vector3f>& voxels, double voxel_size,
                const Eigen::Vector3d& prev_head, const Eigen::Vector3d& prev_neck,
                double head_radius, double head_to_neck, const HeadOptions& options = {});

}  // namespace voxcap
