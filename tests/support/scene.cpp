#include "scene.h"

#include <unistd.h>

#include <Eigen/Geometry>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <unordered_set>
#include <opencv2/imgcodecs.hpp>

#include "voxcap/io/dataset.h"
#include "voxcap/io/rig_io.h"

namespace fs = std::filesystem;

namespace voxcap::test {

TempDir::TempDir(const std::string& tag) {
  static std::atomic<int> counter{0};
  path_ = (fs::temp_directory_path() /
           (tag + "-" + std::to_string(getpid()) + "-" + std::to_string(counter++)))
              .string();
  fs::remove_all(path_);
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

Camera lookAtCamera(const std::string& name, const Eigen::Vector3d& position,
                    const Eigen::Vector3d& target, double focal_px, int width, int height) {
  return Camera::lookAt(name, position, target, focal_px, width, height);
}

Rig ringRig(int n, double radius, double height, int width, int height_px, bool distort) {
  Rig rig;
  rig.fps = 60;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n + 0.3;
    Camera cam = lookAtCamera("C" + std::to_string(i + 1),
                              {radius * std::cos(a), radius * std::sin(a), height}, {0, 0, 1.0},
                              0.9 * width, width, height_px);
    if (distort && i % 2 == 1) cam.dist = {-0.12, 0.05, 0.001, -0.0008, 0.0};
    rig.cameras.push_back(cam);
  }
  return rig;
}

double Sphere::hit(const Ray& ray) const {
  const Eigen::Vector3d oc = ray.origin - centre;
  const double b = oc.dot(ray.direction);
  const double c = oc.squaredNorm() - radius * radius;
  const double disc = b * b - c;
  if (disc < 0) return -1;
  const double s = -b - std::sqrt(disc);
  return s >= 0 ? s : -1;
}

double VerticalCylinder::hit(const Ray& ray) const {
  double best = -1;
  auto consider = [&](double s) {
    if (s < 0) return;
    const Eigen::Vector3d p = ray.origin + s * ray.direction;
    if (p.z() < z_min - 1e-9 || p.z() > z_max + 1e-9) return;
    if ((p.head<2>() - centre).norm() > radius + 1e-9) return;
    if (best < 0 || s < best) best = s;
  };
  // Side.
  const Eigen::Vector2d o = ray.origin.head<2>() - centre;
  const Eigen::Vector2d d = ray.direction.head<2>();
  const double a = d.squaredNorm();
  if (a > 1e-15) {
    const double b = o.dot(d), c = o.squaredNorm() - radius * radius;
    const double disc = b * b - a * c;
    if (disc >= 0) {
      consider((-b - std::sqrt(disc)) / a);
      consider((-b + std::sqrt(disc)) / a);
    }
  }
  // Caps.
  if (std::fabs(ray.direction.z()) > 1e-15) {
    consider((z_min - ray.origin.z()) / ray.direction.z());
    consider((z_max - ray.origin.z()) / ray.direction.z());
  }
  return best;
}

bool VerticalCylinder::contains(const Eigen::Vector3d& x) const {
  return x.z() >= z_min && x.z() <= z_max && (x.head<2>() - centre).norm() <= radius;
}

double Box::hit(const Ray& ray) const {
  double t0 = 0, t1 = 1e30;
  for (int i = 0; i < 3; ++i) {
    if (std::fabs(ray.direction[i]) < 1e-15) {
      if (ray.origin[i] < min[i] || ray.origin[i] > max[i]) return -1;
      continue;
    }
    double a = (min[i] - ray.origin[i]) / ray.direction[i];
    double b = (max[i] - ray.origin[i]) / ray.direction[i];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return -1;
  }
  return t0;
}

namespace {

template <typename F>
cv::Mat castRays(const Camera& camera, F&& per_pixel) {
  cv::Mat out(camera.height, camera.width, CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x)
      out.at<uchar>(y, x) = per_pixel(camera.ray({static_cast<double>(x), static_cast<double>(y)}));
  return out;
}

}  // namespace

// Pixel (x, y) is centred at (x, y) (core/camera.h); a voxel projecting to u lands in the nearest
// pixel. The sample point of a pixel is its centre.
cv::Mat renderMask(const Camera& camera, const Scene& scene) {
  return castRays(camera, [&](const Ray& ray) -> uchar {
    for (const auto& s : scene)
      if (s->hit(ray) >= 0) return 255;
    return 0;
  });
}

cv::Mat renderLabels(const Camera& camera, const Scene& scene) {
  return castRays(camera, [&](const Ray& ray) -> uchar {
    double best = -1;
    int label = 0;
    for (const auto& s : scene) {
      const double t = s->hit(ray);
      if (t >= 0 && (best < 0 || t < best)) best = t, label = s->label;
    }
    return static_cast<uchar>(label);
  });
}

void writeDataset(const std::string& dir, Rig rig, const std::vector<std::vector<cv::Mat>>& masks) {
  rig.frame_count = static_cast<int>(masks.size());
  fs::create_directories(dir);
  writeRig((fs::path(dir) / "rig.yaml").string(), rig);
  for (size_t c = 0; c < rig.cameras.size(); ++c)
    fs::create_directories(fs::path(dir) / rig.cameras[c].name / "silhouette");
  for (size_t f = 0; f < masks.size(); ++f)
    for (size_t c = 0; c < masks[f].size(); ++c)
      if (!masks[f][c].empty())
        cv::imwrite((fs::path(dir) / rig.cameras[c].name / "silhouette" /
                     frameFileName(static_cast<int>(f)))
                        .string(),
                    masks[f][c]);
}

}  // namespace voxcap::test

namespace voxcap::test {

std::string sourceDir() {
  const char* env = std::getenv("VOXCAP_SOURCE_DIR");
#ifdef VOXCAP_SOURCE_DIR_DEFAULT
  return env ? env : VOXCAP_SOURCE_DIR_DEFAULT;
#else
  return env ? env : ".";
#endif
}

std::string sharedDir() {
  const char* env = std::getenv("VOXCAP_SHARED_DIR");
  std::string dir = env ? env : "";
#ifdef VOXCAP_SHARED_DIR_DEFAULT
  if (dir.empty()) dir = VOXCAP_SHARED_DIR_DEFAULT;
#endif
  return fs::is_directory(dir) ? dir : "";
}

std::vector<Eigen::Vector3f> solidCylinder(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                           double r, double size) {
  std::vector<Eigen::Vector3f> out;
  const Eigen::Vector3d lo = a.cwiseMin(b) - Eigen::Vector3d::Constant(r),
                        hi = a.cwiseMax(b) + Eigen::Vector3d::Constant(r);
  const Eigen::Vector3d d = b - a;
  for (double z = std::floor(lo.z() / size) * size; z <= hi.z(); z += size)
    for (double y = std::floor(lo.y() / size) * size; y <= hi.y(); y += size)
      for (double x = std::floor(lo.x() / size) * size; x <= hi.x(); x += size) {
        const Eigen::Vector3d p(x, y, z);
        const double t = (p - a).dot(d) / d.squaredNorm();
        if (t < 0 || t > 1) continue;
        if ((p - (a + t * d)).norm() <= r) out.push_back(p.cast<float>());
      }
  return out;
}

VoxelGrid gridOf(const LabelledCloud& cloud, double size) { return VoxelGrid::around(cloud, size); }
VoxelGrid gridOf(const std::vector<Eigen::Vector3f>& centres, double size) {
  return VoxelGrid::around(centres, size);
}

VoxelGrid centredGrid(double size) {
  const double half = 0.5 * size, reach = 200 * size;
  return VoxelGrid(Box3d{Eigen::Vector3d(-reach - half, -reach - half, -reach - half),
                         Eigen::Vector3d(reach + half, reach + half, reach + half)},
                   size);
}

std::int64_t cellKey(const Eigen::Vector3f& p, double size) {
  const Eigen::Vector3i c = centredGrid(size).cellOf(p);
  return (static_cast<std::int64_t>(c.z()) * 100000 + c.y()) * 100000 + c.x();
}

std::vector<Eigen::Vector3f> modelVoxels(const BodyModel& model, const Skeleton& pose) {
  std::vector<Eigen::Vector3f> out;
  std::unordered_set<std::int64_t> seen;
  for (const Cylinder& c : model.cylinders()) {
    Eigen::Vector3d a, e;
    model.axis(c.part, pose, a, e);
    for (const auto& p : solidCylinder(a, e, c.radius, 0.02))
      if (seen.insert(cellKey(p)).second) out.push_back(p);
  }
  return out;
}

}  // namespace voxcap::test
