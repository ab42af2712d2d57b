#pragma once
// A prior on the arms' poses (issue 27 item 3): a database of arm poses seen in real motion, each
// arm as its upper arm's and forearm's directions in the torso's frame (its left, forward and up;
// a right arm mirrored onto a left one), and a pose's distance to the nearest of them (FLANN).
// Four cameras leave an arm held near the body ambiguous (the hull's phantom volume beside the
// chest fits an arm as well as the arm's own voxels); the articulated fit's cost then takes the
// distance (ArticulatedFitOptions::arm_prior_weight), capped, so that among poses the data rate
// alike the one people take wins, and a pose no database holds costs no more than the cap.
// Built from poses by `voxcap arm-prior` (scripts/build_arm_prior.sh: the bench's tune clips only).

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "voxcap/core/skeleton.h"

namespace voxcap {

// One arm: upper arm direction then forearm direction, each (left, forward, up) in the torso's
// frame (torsoLeft, torsoForward, pelvis to neck), a right arm's left component negated.
using ArmFeature = Eigen::Matrix<float, 6, 1>;

// The left arm's feature, then the right's; not finite where the pose lacks a joint or a bone.
std::array<ArmFeature, 2> armFeatures(const Skeleton& pose);

class ArmPosePrior {
 public:
  // The features of every complete pose's two arms, thinned so that no two kept lie closer than
  // `spacing` (the same units: a distance between two pairs of unit vectors).
  static ArmPosePrior fromPoses(const std::vector<Skeleton>& poses, double spacing);
  // A CSV written by write(): a header and six numbers a row. Throws voxcap::Error naming the file
  // and the line for a bad row (wrong count, not a number, not two unit vectors).
  static ArmPosePrior read(const std::string& path);
  void write(const std::string& path) const;

  std::size_t size() const;
  // The distance from `f` to the nearest feature held (infinite for an empty prior).
  double distance(const ArmFeature& f) const;

 private:
  explicit ArmPosePrior(std::vector<ArmFeature> samples);
  struct Index;
  std::shared_ptr<const Index> index_;  // null for an empty prior
};

}  // namespace voxcap
