#pragma once
// Test support: synthetic cameras and analytic shapes rendered by ray casting, so tests know the
// ground truth exactly (silhouettes, labels, volumes) without going through the code under test.

#include "voxcap/core/voxel_grid.h"
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "voxcap/core/body_model.h"
#include "voxcap/core/camera.h"

namespace voxcap::test {

// A fresh folder under the system temp dir, removed with the object.
class TempDir {
 public:
  explicit TempDir(const std::string& tag = "voxcap");
  ~TempDir();
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

// Camera at `position` looking at `target`, world Z up.
Camera lookAtCamera(const std::string& name, const Eigen::Vector3d& position,
                    const Eigen::Vector3d& target, double focal_px, int width, int height);
// n cameras on a circle of `radius` at height `height`, looking at (0, 0, 1); the odd ones get lens
// distortion when `distort` is set.
Rig ringRig(int n, double radius = 4.0, double height = 2.0, int width = 656, int height_px = 490,
            bool distort = false);

// A solid that a ray can hit.
struct Shape {
  virtual ~Shape() = default;
  // Distance along the ray to the first hit, or a negative number for a miss.
  virtual double hit(const Ray& ray) const = 0;
  virtual bool contains(const Eigen::Vector3d& x) const = 0;
  int label = 1;
};
struct Sphere : Shape {
  Sphere(const Eigen::Vector3d& c, double r, int l = 1) : centre(c), radius(r) { label = l; }
  double hit(const Ray& ray) const override;
  bool contains(const Eigen::Vector3d& x) const override { return (x - centre).norm() <= radius; }
  Eigen::Vector3d centre;
  double radius;
};
// A capped cylinder with a vertical (world Z) axis.
struct VerticalCylinder : Shape {
  VerticalCylinder(const Eigen::Vector2d& c, double r, double z0, double z1, int l = 1)
      : centre(c), radius(r), z_min(z0), z_max(z1) {
    label = l;
  }
  double hit(const Ray& ray) const override;
  bool contains(const Eigen::Vector3d& x) const override;
  Eigen::Vector2d centre;
  double radius, z_min, z_max;
};
struct Box : Shape {
  Box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int l = 1) : min(lo), max(hi) {
    label = l;
  }
  double hit(const Ray& ray) const override;
  bool contains(const Eigen::Vector3d& x) const override {
    return (x.array() >= min.array()).all() && (x.array() <= max.array()).all();
  }
  Eigen::Vector3d min, max;
};

using Scene = std::vector<std::shared_ptr<Shape>>;

// Mask (CV_8UC1, 255 where a pixel centre's ray hits the scene) and label image (label of the first
// hit).
cv::Mat renderMask(const Camera& camera, const Scene& scene);
cv::Mat renderLabels(const Camera& camera, const Scene& scene);

// Voxel centres (on a grid of `size` metres) inside the capped cylinder from a to b of radius r.
std::vector<Eigen::Vector3f> solidCylinder(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                           double r, double size);

// The grid whose cells `cloud`'s voxels (or `centres`) are centred in (VoxelGrid::around), 2 cm.
VoxelGrid gridOf(const LabelledCloud& cloud, double size = 0.02);
VoxelGrid gridOf(const std::vector<Eigen::Vector3f>& centres, double size = 0.02);
// The grid of `size` whose cell centres lie at the multiples of `size` (solidCylinder's voxels),
// and a point's cell on it as one number, for sets of distinct cells.
VoxelGrid centredGrid(double size = 0.02);
std::int64_t cellKey(const Eigen::Vector3f& p, double size = 0.02);

// Voxels (2 cm, on centredGrid) filling every cylinder of `model` at `pose`: a subject that is
// exactly the model.
std::vector<Eigen::Vector3f> modelVoxels(const BodyModel& model, const Skeleton& pose);

// Writes a dataset per the spec: rig.yaml and <camera>/silhouette/NNNNNN.png for each frame.
// masks[frame][camera]; an empty Mat leaves that file out (a dropped frame).
void writeDataset(const std::string& dir, Rig rig, const std::vector<std::vector<cv::Mat>>& masks);

}  // namespace voxcap::test

namespace voxcap::test {
// The repository root, and the shared data folder (../shared) or "" when it is absent.
std::string sourceDir();
std::string sharedDir();
}  // namespace voxcap::test
