#pragma once
// Joint offsets that follow the pose (ours, after joint_offsets.h). The body model's joints miss
// a skeleton's joint centres by amounts that change with the pose, not only with the joint: a
// raised arm lifts the true shoulder (the clavicle turns with it), a bent trunk moves the neck
// along the torso's cylinder, a swinging thigh moves the hip the model cannot see. So after the
// fixed offsets, each joint moves by an offset linear in the whole pose: the directions of its
// bones and of the world's up, all seen in the torso's frame (jointFrame of the pelvis), the
// offset too in that frame and in torso lengths. The weights are a ridge regression of tracked
// poses onto true ones (fitJointRegressor, `voxcap offsets --regressor`).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "voxcap/core/skeleton.h"
#include "voxcap/joint_map/joint_offsets.h"

namespace voxcap {

// The features: 13 bones' unit directions (each named by its distal joint; the neck's bone is the
// torso's axis itself and tells nothing), the world's up, and 1.
constexpr int kRegressorBones = 13;
constexpr int kRegressorFeatures = 3 * kRegressorBones + 3 + 1;
using RegressorFeatures = Eigen::Matrix<double, kRegressorFeatures, 1>;

// A frame whose joints' mean error exceeds this (metres) is one the tracker lost: no evidence of
// how the model's joints sit in the body, so the fit leaves it out.
constexpr double kRegressorLostFrame = 0.15;
// The ridge's weight per frame (in squared feature units): it shrinks the weights of directions
// the training poses rarely take, which would otherwise grow large on poses never seen.
constexpr double kRegressorRidge = 0.03;

// `pose`'s features and its torso frame (rows: along the torso, left, forward); false when the
// pose lacks a joint or a frame (jointFrame).
bool regressorFeatures(const Skeleton& pose, RegressorFeatures& features, Eigen::Matrix3d& axes);

struct JointRegressor {
  // Row 3 k + a: joint k's offset along axis a of the torso frame, in torso lengths, as weights
  // of the features.
  Eigen::Matrix<double, 3 * kNumJoints, kRegressorFeatures> weights =
      Eigen::Matrix<double, 3 * kNumJoints, kRegressorFeatures>::Zero();

  // `pose` with every joint moved by its offset; unchanged when it has no features.
  Skeleton apply(const Skeleton& pose) const;

  // CSV: a header, then one row per joint and axis (`joint,axis,w...`). read throws
  // voxcap::Error naming the file and the line.
  static JointRegressor read(const std::string& path);
  void write(const std::string& path) const;
};

// The weights that carry the estimates onto the truths (least squares with the ridge above,
// the constant feature not shrunk), over the pairs that hold every joint in both poses and whose
// error is under kRegressorLostFrame. Only the joints of `moved` get weights (empty: all); the
// others keep zero rows and stay where the fixed offsets put them. Throws voxcap::Error when fewer
// pairs remain than features.
JointRegressor fitJointRegressor(const std::vector<PosePair>& pairs, double ridge = kRegressorRidge,
                                 const std::vector<Joint>& moved = {});

}  // namespace voxcap
