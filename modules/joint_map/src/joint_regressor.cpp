#include "voxcap/joint_map/joint_regressor.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <fstream>
#include <sstream>

#include "voxcap/core/error.h"
#include "voxcap/io/number_text.h"

namespace voxcap {
namespace {

const char* const kAxisNames[3] = {"along", "left", "forward"};
// A bone shorter than this (metres) has no direction.
constexpr double kMinBone = 1e-9;

// The bones of the features, each by its distal joint: every joint but the pelvis and the neck.
Joint boneAt(int b) { return static_cast<Joint>(b < idx(Joint::Neck) ? b : b + 2); }
static_assert(idx(Joint::Head) == 0 && idx(Joint::Neck) == 1 && idx(Joint::Pelvis) == 2,
              "boneAt skips the neck and the pelvis, the second and third joints");

std::string header() {
  std::string out = "joint,axis";
  for (int b = 0; b < kRegressorBones; ++b)
    for (const char* a : kAxisNames) out += std::string(",") + jointName(boneAt(b)) + "_" + a;
  for (const char* a : kAxisNames) out += std::string(",up_") + a;
  return out + ",one";
}

}  // namespace

bool regressorFeatures(const Skeleton& pose, RegressorFeatures& features, Eigen::Matrix3d& axes) {
  if (!pose.complete() || !jointFrame(pose, Joint::Pelvis, axes)) return false;
  for (int b = 0; b < kRegressorBones; ++b) {
    const Joint j = boneAt(b);
    const Eigen::Vector3d bone = pose[j] - pose[jointParent(j)];
    if (bone.norm() < kMinBone) return false;
    features.segment<3>(3 * b) = axes * bone.normalized();
  }
  features.segment<3>(3 * kRegressorBones) = axes * Eigen::Vector3d::UnitZ();
  features(kRegressorFeatures - 1) = 1.0;
  return true;
}

Skeleton JointRegressor::apply(const Skeleton& pose) const {
  RegressorFeatures f;
  Eigen::Matrix3d axes;
  if (!regressorFeatures(pose, f, axes)) return pose;
  const Eigen::Matrix<double, 3 * kNumJoints, 1> offsets = weights * f;
  const double scale = torsoLength(pose);
  Skeleton out = pose;
  for (int k = 0; k < kNumJoints; ++k) {
    const Joint j = static_cast<Joint>(k);
    out.set(j, pose[j] + scale * axes.transpose() * offsets.segment<3>(3 * k));
  }
  return out;
}

JointRegressor JointRegressor::read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw fileError(path, "cannot open the joint regressor");
  std::string line;
  if (!std::getline(in, line) || line != header())
    throw fileError(path, "the first line must be the header " + header());
  JointRegressor out;
  int row = 0;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const std::string where = "line " + std::to_string(number) + ": ";
    if (row == 3 * kNumJoints) throw fileError(path, where + "more rows than 3 per joint");
    std::stringstream cells(line);
    std::string joint, axis, cell;
    std::getline(cells, joint, ',');
    std::getline(cells, axis, ',');
    const std::string expected_joint = jointName(static_cast<Joint>(row / 3));
    if (joint != expected_joint || axis != kAxisNames[row % 3])
      throw fileError(path, where + "expected the row " + expected_joint + "," +
                                kAxisNames[row % 3] + ", got " + joint + "," + axis);
    int count = 0;
    while (std::getline(cells, cell, ',')) {
      if (count < kRegressorFeatures) {
        double value = 0;
        if (!parseNumber(cell, value))
          throw fileError(path, where + "not a number: '" + cell + "'");
        out.weights(row, count) = value;
      }
      ++count;
    }
    if (count != kRegressorFeatures)
      throw fileError(path, where + std::to_string(count) + " weights, expected " +
                                std::to_string(kRegressorFeatures));
    ++row;
  }
  if (row != 3 * kNumJoints)
    throw fileError(path, std::to_string(row) + " rows, expected " +
                              std::to_string(3 * kNumJoints) + " (3 per joint)");
  return out;
}

void JointRegressor::write(const std::string& path) const {
  std::ofstream out(path);
  if (!out) throw fileError(path, "cannot write the joint regressor");
  out << header() << '\n';
  out.precision(6);
  for (int row = 0; row < 3 * kNumJoints; ++row) {
    out << jointName(static_cast<Joint>(row / 3)) << ',' << kAxisNames[row % 3];
    for (int c = 0; c < kRegressorFeatures; ++c) out << ',' << weights(row, c);
    out << '\n';
  }
  if (!out) throw fileError(path, "writing failed");
}

JointRegressor fitJointRegressor(const std::vector<PosePair>& pairs, double ridge,
                                 const std::vector<Joint>& moved) {
  using Normal = Eigen::Matrix<double, kRegressorFeatures, kRegressorFeatures>;
  Normal normal = Normal::Zero();
  Eigen::Matrix<double, kRegressorFeatures, 3 * kNumJoints> moments =
      Eigen::Matrix<double, kRegressorFeatures, 3 * kNumJoints>::Zero();
  int used = 0;
  for (const PosePair& p : pairs) {
    RegressorFeatures f;
    Eigen::Matrix3d axes;
    if (!p.truth.complete() || !regressorFeatures(p.estimate, f, axes)) continue;
    double error = 0;
    for (int k = 0; k < kNumJoints; ++k)
      error += (p.truth.position[k] - p.estimate.position[k]).norm() / kNumJoints;
    if (!(error < kRegressorLostFrame)) continue;
    const double scale = torsoLength(p.estimate);
    Eigen::Matrix<double, 3 * kNumJoints, 1> target;
    for (int k = 0; k < kNumJoints; ++k)
      target.segment<3>(3 * k) = axes * (p.truth.position[k] - p.estimate.position[k]) / scale;
    normal.selfadjointView<Eigen::Lower>().rankUpdate(f);
    moments += f * target.transpose();
    ++used;
  }
  if (used < kRegressorFeatures) {
    std::ostringstream m;
    m << "joint regressor: " << used << " usable frames (every joint in both poses, error under "
      << kRegressorLostFrame << " m), need at least " << kRegressorFeatures;
    throw Error(m.str());
  }
  Normal full = normal.selfadjointView<Eigen::Lower>();
  // The ridge on every weight but the constant's, in proportion to the frames.
  full.diagonal().head<kRegressorFeatures - 1>().array() += ridge * used;
  JointRegressor out;
  out.weights = full.ldlt().solve(moments).transpose();
  if (!moved.empty())
    for (int k = 0; k < kNumJoints; ++k)
      if (std::find(moved.begin(), moved.end(), static_cast<Joint>(k)) == moved.end())
        out.weights.middleRows<3>(3 * k).setZero();
  return out;
}

}  // namespace voxcap
