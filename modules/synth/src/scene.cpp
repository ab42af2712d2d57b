#include "voxcap/synth/scene.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "voxcap/core/body_model.h"
#include "voxcap/core/error.h"

namespace voxcap {
namespace {

// The room: its walls this far beyond the farthest camera, its ceiling above the highest one.
constexpr double kRoomMargin = 1.5, kMinCeiling = 3.0;
// Floor tiles and wall panels, metres; posters per wall.
constexpr double kTile = 0.5, kPanel = 0.6;
constexpr int kPostersPerWall = 2;
// The lamp: its image size and focal length (pixels), and how much light its shadow takes.
constexpr int kLampSize = 400;
constexpr double kLampFocal = 250.0, kShadowDepth = 0.5;
// The shadow's penumbra: the lamp view's mask blurred by this many lamp pixels.
constexpr double kPenumbraPx = 4.0;
// A point is behind the subject, as the lamp sees it, when it lies farther from the lamp than the
// subject's centre less this (metres): the body's half depth.
constexpr double kBehindMargin = 0.4;
// The exposure drift's period, frames.
constexpr double kDriftPeriod = 150.0;

using Colour = cv::Vec3f;  // BGR, 0..255

// The plain look (the original one): a colour gradient, floor tiles and fine noise.
cv::Mat plainBackground(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> c(60, 200);
  const cv::Vec3b a(c(rng), c(rng), c(rng)), b(c(rng), c(rng), c(rng));
  cv::Mat img(h, w, CV_8UC3);
  std::normal_distribution<float> n(0, 6);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float t = static_cast<float>(y) / h;
      const bool tile = ((x / 32) + (y / 32)) % 2 == 0 && y > h / 2;
      for (int k = 0; k < 3; ++k) {
        const float v = (1 - t) * a[k] + t * b[k] + (tile ? 25.f : 0.f) + n(rng);
        img.at<cv::Vec3b>(y, x)[k] = cv::saturate_cast<uchar>(v);
      }
    }
  return img;
}

Colour plainClothing(int part) {
  switch (static_cast<BodyPart>(part)) {
    case BodyPart::Head:
      return {120, 150, 205};  // skin (BGR)
    case BodyPart::Torso:
      return {170, 90, 40};
    case BodyPart::LUpperArm:
    case BodyPart::RUpperArm:
      return {160, 85, 40};
    case BodyPart::LLowerArm:
    case BodyPart::RLowerArm:
      return {115, 145, 200};
    default:
      return {60, 50, 45};  // trousers
  }
}

double fraction(double x) { return x - std::floor(x); }

struct Poster {
  double from, to, bottom, top;  // along the wall and in height, metres
  Colour a, b;                   // its two stripe colours
};

}  // namespace

SceneOptions parseScene(const std::string& spec) {
  SceneOptions o;
  const auto colon = spec.find(':');
  const std::string look = spec.substr(0, colon);
  const std::string valid_looks =
      "plain, room[:skin=0..1,clothes=any|dark|wall|bright,"
      "shadow=0|1,noise=N,drift=D]";
  if (look == "plain") {
    if (colon != std::string::npos) throw Error("the plain scene takes no options (" + spec + ")");
    return o;
  }
  if (look != "room") throw Error("unknown scene '" + look + "' (valid: " + valid_looks + ")");
  o.room = true;
  std::stringstream ss(colon == std::string::npos ? "" : spec.substr(colon + 1));
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    const std::string key = item.substr(0, eq);
    const std::string value = eq == std::string::npos ? "" : item.substr(eq + 1);
    auto number = [&](double lo, double hi) {
      char* end = nullptr;
      const double v = std::strtod(value.c_str(), &end);
      if (value.empty() || end != value.c_str() + value.size() || v < lo || v > hi)
        throw Error("scene option '" + item + "' must be " + key + "=" + std::to_string(lo) + ".." +
                    std::to_string(hi));
      return v;
    };
    if (key == "skin") {
      o.skin = number(0, 1);
    } else if (key == "clothes") {
      if (value != "any" && value != "dark" && value != "wall" && value != "bright")
        throw Error("scene option '" + item + "': clothes must be any, dark, wall or bright");
      o.clothes = value;
    } else if (key == "shadow") {
      o.shadow = number(0, 1) > 0.5;
    } else if (key == "noise") {
      o.noise = number(0, 50);
    } else if (key == "drift") {
      o.drift = number(0, 0.5);
    } else {
      throw Error("unknown scene option '" + key +
                  "' (valid: skin, clothes, shadow, noise, drift)");
    }
  }
  return o;
}

struct Scene::Impl {
  SceneOptions options;
  Rig rig;
  Camera lamp;
  std::vector<cv::Mat> radiance;    // CV_32FC3: the empty room's light, before white balance
  std::vector<cv::Mat> background;  // CV_8UC3: the plate, white-balanced
  std::vector<cv::Mat> lamp_pixel;  // CV_32FC2: where each pixel's room point lies in the lamp
  std::vector<cv::Mat> lamp_depth;  // CV_32FC1: its distance from the lamp (0: lit regardless)
  std::vector<Colour> white_balance;
  std::vector<double> phase;
  Colour skin, shirt, trousers;
  unsigned seed = 1;
  double half_size = 4.0, ceiling = 3.0;
  Colour wall, floor_a, floor_b;
  std::vector<Poster> posters;  // kPostersPerWall per wall, walls in the order -x, +x, -y, +y

  // The colour of the room's surface at p, whose wall index is `wall_index` (-1 floor, 4 ceiling).
  Colour texel(const Eigen::Vector3d& p, int wall_index) const {
    if (wall_index < 0) {
      const double u = p.x() / kTile, v = p.y() / kTile;
      if (fraction(u) < 0.04 || fraction(v) < 0.04) return floor_a * 0.55f;  // grout
      const bool dark = (static_cast<long>(std::floor(u)) + static_cast<long>(std::floor(v))) & 1;
      return dark ? floor_b : floor_a;
    }
    if (wall_index == 4) return {235, 235, 235};
    const double along = wall_index < 2 ? p.y() : p.x();
    for (int k = 0; k < kPostersPerWall; ++k) {
      const Poster& q = posters[wall_index * kPostersPerWall + k];
      if (along >= q.from && along <= q.to && p.z() >= q.bottom && p.z() <= q.top)
        return fraction(p.z() / 0.12) < 0.5 ? q.a : q.b;
    }
    Colour c = wall;
    if (fraction(along / kPanel) < 0.025) c *= 0.7f;  // the seam between two panels
    if (p.z() < 1.0) c *= 0.9f;                       // the wainscot
    if (p.z() >= 0.95 && p.z() < 1.0) c *= 0.8f;      // its rail
    return c;
  }

  // Where camera `cam`'s ray through pixel (x, y) meets the room, and which surface it meets.
  bool hit(const Camera& cam, int x, int y, Eigen::Vector3d& p, int& wall_index) const {
    const Ray ray = cam.ray({static_cast<double>(x), static_cast<double>(y)});
    double best = 1e18;
    auto consider = [&](double t, int index) {
      if (t > 1e-6 && t < best) best = t, wall_index = index;
    };
    const Eigen::Vector3d& o = ray.origin;
    const Eigen::Vector3d& d = ray.direction;
    if (d.z() < 0) consider(-o.z() / d.z(), -1);
    if (d.z() > 0) consider((ceiling - o.z()) / d.z(), 4);
    if (d.x() < 0) consider((-half_size - o.x()) / d.x(), 0);
    if (d.x() > 0) consider((half_size - o.x()) / d.x(), 1);
    if (d.y() < 0) consider((-half_size - o.y()) / d.y(), 2);
    if (d.y() > 0) consider((half_size - o.y()) / d.y(), 3);
    if (best >= 1e18) return false;
    p = o + best * d;
    return true;
  }

  void build() {
    std::mt19937 rng(seed * 2246822519u + 3u);
    std::uniform_real_distribution<double> u(0, 1);
    for (const Camera& cam : rig.cameras) {
      half_size = std::max(half_size, cam.centre().head<2>().cwiseAbs().maxCoeff() + kRoomMargin);
      ceiling = std::max(ceiling, std::max(kMinCeiling, cam.centre().z() + 0.5));
    }
    // A light wall with a slight tint, a mid-toned floor.
    const float grey = static_cast<float>(175 + 40 * u(rng));
    for (int k = 0; k < 3; ++k) wall[k] = grey + static_cast<float>(16 * (u(rng) - 0.5));
    const float f = static_cast<float>(100 + 50 * u(rng));
    floor_a = Colour(f * 0.85f, f * 0.95f, f);
    floor_b = floor_a * 0.8f;
    for (int w = 0; w < 4; ++w)
      for (int k = 0; k < kPostersPerWall; ++k) {
        Poster q;
        q.from = -half_size + (k + 0.2 + 0.4 * u(rng)) * 2 * half_size / kPostersPerWall;
        q.to = q.from + 0.5 + 0.3 * u(rng);
        q.bottom = 1.2 + 0.2 * u(rng);
        q.top = q.bottom + 0.6 + 0.3 * u(rng);
        for (int c = 0; c < 3; ++c) {
          q.a[c] = static_cast<float>(40 + 200 * u(rng));
          q.b[c] = static_cast<float>(40 + 200 * u(rng));
        }
        posters.push_back(q);
      }
    // The subject: skin from light to dark, clothes as asked.
    const double tone = options.skin >= 0 ? options.skin : u(rng);
    const Colour light(175, 200, 240), dark(45, 62, 95);
    skin = light * static_cast<float>(1 - tone) + dark * static_cast<float>(tone);
    std::string clothes = options.clothes;
    if (clothes == "any") {
      const char* kinds[] = {"dark", "wall", "bright"};
      clothes = kinds[std::min(2, static_cast<int>(3 * u(rng)))];
    }
    if (clothes == "dark") {
      shirt = {38, 36, 40};
      trousers = {30, 30, 33};
    } else if (clothes == "wall") {
      shirt = wall * 0.72f;  // the wall's own colour, dimmer: what a shadow test takes for shadow
      trousers = floor_a * 0.6f;
    } else {
      for (int c = 0; c < 3; ++c) shirt[c] = static_cast<float>(30 + 200 * u(rng));
      trousers = {70, 50, 40};
    }
    // The lamp high in one corner of the room, looking at the capture area.
    const double azimuth = 2 * M_PI * u(rng);
    lamp = Camera::lookAt(
        "lamp",
        {0.6 * half_size * std::cos(azimuth), 0.6 * half_size * std::sin(azimuth), ceiling - 0.3},
        {0, 0, 0.9}, kLampFocal, kLampSize, kLampSize);

    std::normal_distribution<float> grain(0, 2.5f);
    for (const Camera& cam : rig.cameras) {
      Colour balance;
      for (int k = 0; k < 3; ++k) balance[k] = static_cast<float>(0.93 + 0.14 * u(rng));
      white_balance.push_back(balance);
      phase.push_back(2 * M_PI * u(rng));
      cv::Mat light_img(cam.height, cam.width, CV_32FC3, cv::Scalar(0, 0, 0));
      cv::Mat where(cam.height, cam.width, CV_32FC2, cv::Scalar(-1, -1));
      cv::Mat depth(cam.height, cam.width, CV_32FC1, cv::Scalar(0));
      for (int y = 0; y < cam.height; ++y)
        for (int x = 0; x < cam.width; ++x) {
          Eigen::Vector3d p;
          int wall_index = 0;
          if (!hit(cam, x, y, p, wall_index)) continue;
          Colour c = texel(p, wall_index);
          for (int k = 0; k < 3; ++k) c[k] += grain(rng);  // the surfaces' fine grain
          light_img.at<Colour>(y, x) = c;
          if (const auto q = lamp.project(p); q && lamp.inImage(*q)) {
            where.at<cv::Vec2f>(y, x) =
                cv::Vec2f(static_cast<float>(q->x()), static_cast<float>(q->y()));
            depth.at<float>(y, x) = static_cast<float>((p - lamp.centre()).norm());
          }
        }
      radiance.push_back(light_img);
      lamp_pixel.push_back(where);
      lamp_depth.push_back(depth);
      cv::Mat plate;
      cv::multiply(light_img, cv::Scalar(balance[0], balance[1], balance[2]), plate);
      plate.convertTo(plate, CV_8UC3);
      background.push_back(plate);
    }
  }
};

Scene::Scene(const SceneOptions& options, const Rig& rig, unsigned seed)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  impl_->rig = rig;
  impl_->seed = seed;
  if (options.room) {
    impl_->build();
    return;
  }
  for (std::size_t c = 0; c < rig.cameras.size(); ++c)
    impl_->background.push_back(plainBackground(rig.cameras[c].width, rig.cameras[c].height,
                                                seed * 7919u + static_cast<unsigned>(c)));
}

Scene::~Scene() = default;

bool Scene::needsLampView() const { return impl_->options.room && impl_->options.shadow; }
const Camera& Scene::lamp() const { return impl_->lamp; }
const cv::Mat& Scene::background(std::size_t c) const { return impl_->background[c]; }

cv::Mat Scene::compose(std::size_t c, int frame, const cv::Mat& mask, const cv::Mat& part_labels,
                       const cv::Mat& shade, const cv::Mat& lamp_mask,
                       const Eigen::Vector3d& subject_centre, std::mt19937& rng) const {
  const Impl& s = *impl_;
  if (!s.options.room) {
    cv::Mat img = s.background[c].clone();
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) {
        if (!mask.at<uchar>(y, x)) continue;
        const Colour base = plainClothing(part_labels.at<uchar>(y, x));
        const float k = 0.35f + 0.65f * shade.at<float>(y, x);
        img.at<cv::Vec3b>(y, x) =
            cv::Vec3b(cv::saturate_cast<uchar>(base[0] * k), cv::saturate_cast<uchar>(base[1] * k),
                      cv::saturate_cast<uchar>(base[2] * k));
      }
    return img;
  }
  cv::Mat img = s.radiance[c].clone();
  // The lamp's shadow: the room points the subject hides from the lamp, softened at its edge.
  if (!lamp_mask.empty()) {
    cv::Mat occluder;
    lamp_mask.convertTo(occluder, CV_32FC1, 1.0 / 255.0);
    cv::GaussianBlur(occluder, occluder, cv::Size(), kPenumbraPx);
    const float subject_depth = static_cast<float>((s.lamp.centre() - subject_centre).norm());
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) {
        const float depth = s.lamp_depth[c].at<float>(y, x);
        if (depth <= subject_depth - static_cast<float>(kBehindMargin)) continue;
        const cv::Vec2f q = s.lamp_pixel[c].at<cv::Vec2f>(y, x);
        const int qx = static_cast<int>(std::lround(q[0])),
                  qy = static_cast<int>(std::lround(q[1]));
        if (qx < 0 || qy < 0 || qx >= occluder.cols || qy >= occluder.rows) continue;
        img.at<Colour>(y, x) *=
            1.0f - static_cast<float>(kShadowDepth) * occluder.at<float>(qy, qx);
      }
  }
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      if (!mask.at<uchar>(y, x)) continue;
      const BodyPart part = static_cast<BodyPart>(part_labels.at<uchar>(y, x));
      const bool bare =
          part == BodyPart::Head || part == BodyPart::LLowerArm || part == BodyPart::RLowerArm;
      const bool leg = part == BodyPart::LUpperLeg || part == BodyPart::RUpperLeg ||
                       part == BodyPart::LLowerLeg || part == BodyPart::RLowerLeg;
      const Colour base = bare ? s.skin : leg ? s.trousers : s.shirt;
      img.at<Colour>(y, x) = base * (0.35f + 0.65f * shade.at<float>(y, x));
    }
  // The camera: its white balance, the exposure of this frame, sensor noise.
  const float gain = static_cast<float>(
      1.0 + s.options.drift * std::sin(2 * M_PI * frame / kDriftPeriod + s.phase[c]));
  const Colour wb = s.white_balance[c] * gain;
  std::normal_distribution<float> noise(0, static_cast<float>(s.options.noise));
  cv::Mat out(img.size(), CV_8UC3);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const Colour v = img.at<Colour>(y, x);
      cv::Vec3b& o = out.at<cv::Vec3b>(y, x);
      for (int k = 0; k < 3; ++k) o[k] = cv::saturate_cast<uchar>(v[k] * wb[k] + noise(rng));
    }
  return out;
}

}  // namespace voxcap
