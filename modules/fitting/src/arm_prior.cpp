#include "voxcap/fitting/arm_prior.h"

#include <flann/flann.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "voxcap/core/error.h"

namespace voxcap {
namespace {

constexpr const char* kHeader = "upper_left,upper_forward,upper_up,fore_left,fore_forward,fore_up";
// How far from unit length a direction read from a file may be (written with 4 digits).
constexpr double kUnitTolerance = 1e-3;
// Points per leaf of the FLANN k-d tree: exact search over a few thousand 6-D points.
constexpr int kLeafSize = 10;

}  // namespace

// The features and the k-d tree over them; the tree reads the features' floats in place (an
// ArmFeature is six packed floats).
struct ArmPosePrior::Index {
  std::vector<ArmFeature> samples;
  std::unique_ptr<flann::Index<flann::L2<float>>> tree;
};

std::array<ArmFeature, 2> armFeatures(const Skeleton& pose) {
  std::array<ArmFeature, 2> out;
  out[0].setConstant(std::numeric_limits<float>::quiet_NaN());
  out[1] = out[0];
  const Eigen::Vector3d left = torsoLeft(pose), forward = torsoForward(pose);
  const Eigen::Vector3d up = (pose[Joint::Neck] - pose[Joint::Pelvis]).normalized();
  if (!left.allFinite() || !forward.allFinite() || !up.allFinite()) return out;
  const Joint arms[2][3] = {{Joint::LShoulder, Joint::LElbow, Joint::LWrist},
                            {Joint::RShoulder, Joint::RElbow, Joint::RWrist}};
  for (int i = 0; i < 2; ++i) {
    const double side = i == 0 ? 1.0 : -1.0;
    for (int k = 0; k < 2; ++k) {
      const Joint a = arms[i][k], b = arms[i][k + 1];
      if (!pose.has(a) || !pose.has(b)) return out;
      const Eigen::Vector3d d = (pose[b] - pose[a]).normalized();
      out[i].segment<3>(3 * k) =
          Eigen::Vector3d(side * d.dot(left), d.dot(forward), d.dot(up)).cast<float>();
    }
  }
  return out;
}

ArmPosePrior::ArmPosePrior(std::vector<ArmFeature> samples) {
  static_assert(sizeof(ArmFeature) == 6 * sizeof(float),
                "the tree reads features as packed floats");
  if (samples.empty()) return;
  auto index = std::make_shared<Index>();
  index->samples = std::move(samples);
  flann::Matrix<float> m(index->samples.front().data(), index->samples.size(), 6);
  index->tree = std::make_unique<flann::Index<flann::L2<float>>>(
      m, flann::KDTreeSingleIndexParams(kLeafSize));
  index->tree->buildIndex();
  index_ = std::move(index);
}

std::size_t ArmPosePrior::size() const { return index_ ? index_->samples.size() : 0; }

ArmPosePrior ArmPosePrior::fromPoses(const std::vector<Skeleton>& poses, double spacing) {
  std::vector<ArmFeature> kept;
  const float spacing2 = static_cast<float>(spacing * spacing);
  for (const Skeleton& pose : poses)
    for (const ArmFeature& f : armFeatures(pose)) {
      if (!f.allFinite()) continue;
      bool near = false;
      for (const ArmFeature& k : kept)
        if ((k - f).squaredNorm() < spacing2) {
          near = true;
          break;
        }
      if (!near) kept.push_back(f);
    }
  return ArmPosePrior(std::move(kept));
}

ArmPosePrior ArmPosePrior::read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw fileError(path, "cannot open the arm pose prior");
  std::string line;
  if (!std::getline(in, line) || line != kHeader)
    throw fileError(path, std::string("the first line must be the header ") + kHeader);
  std::vector<ArmFeature> samples;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    std::stringstream row(line);
    std::string cell;
    ArmFeature f;
    int count = 0;
    try {
      while (std::getline(row, cell, ',')) {
        if (count < 6) f[count] = std::stof(cell);
        ++count;
      }
    } catch (const std::exception&) {
      throw fileError(path, "line " + std::to_string(number) + ": not a number: '" + cell + "'");
    }
    if (count != 6)
      throw fileError(path, "line " + std::to_string(number) + ": " + std::to_string(count) +
                                " values, expected 6");
    if (std::abs(f.head<3>().norm() - 1) > kUnitTolerance ||
        std::abs(f.tail<3>().norm() - 1) > kUnitTolerance)
      throw fileError(path, "line " + std::to_string(number) +
                                ": the upper arm's and the forearm's directions must be unit "
                                "vectors");
    samples.push_back(f);
  }
  if (samples.empty()) throw fileError(path, "holds no arm poses");
  return ArmPosePrior(std::move(samples));
}

void ArmPosePrior::write(const std::string& path) const {
  std::ofstream out(path);
  if (!out) throw fileError(path, "cannot write the arm pose prior");
  out << kHeader << '\n';
  out.precision(4);
  if (index_)
    for (const ArmFeature& f : index_->samples)
      out << f[0] << ',' << f[1] << ',' << f[2] << ',' << f[3] << ',' << f[4] << ',' << f[5]
          << '\n';
  if (!out) throw fileError(path, "writing failed");
}

double ArmPosePrior::distance(const ArmFeature& f) const {
  if (!index_) return std::numeric_limits<double>::infinity();
  ArmFeature query = f;
  std::size_t nearest = 0;
  float d2 = std::numeric_limits<float>::infinity();
  flann::Matrix<float> q(query.data(), 1, 6);
  flann::Matrix<std::size_t> indices(&nearest, 1, 1);
  flann::Matrix<float> dists(&d2, 1, 1);
  const int found = index_->tree->knnSearch(q, indices, dists, 1,
                                            flann::SearchParams(flann::FLANN_CHECKS_UNLIMITED));
  return found < 1 ? std::numeric_limits<double>::infinity() : std::sqrt(double(d2));
}

}  // namespace voxcap
