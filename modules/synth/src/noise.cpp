#include "voxcap/synth/noise.h"

#include <opencv2/imgproc.hpp>

#include "voxcap/core/error.h"

namespace voxcap {

NoisePreset parseNoisePreset(const std::string& name) {
  if (name == "clean") return NoisePreset::Clean;
  if (name == "noisy") return NoisePreset::Noisy;
  if (name == "hard") return NoisePreset::Hard;
  throw Error("unknown noise preset '" + name + "' (valid: clean, noisy, hard)");
}

bool applyNoise(NoisePreset preset, cv::Mat& mask, const NoiseHints& hints, bool chunk_camera,
                std::mt19937& rng) {
  if (preset == NoisePreset::Clean) return true;
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const cv::Mat k3 = cv::getStructuringElement(cv::MORPH_ELLIPSE, {3, 3});
  // Erosion or dilation by one pixel, half the time.
  const float r = u(rng);
  if (r < 0.25f)
    cv::erode(mask, mask, k3);
  else if (r < 0.5f)
    cv::dilate(mask, mask, k3);
  // Boundary jitter: blur, then threshold against smooth random noise.
  cv::Mat noise(mask.rows / 8 + 1, mask.cols / 8 + 1, CV_32F);
  for (int y = 0; y < noise.rows; ++y)
    for (int x = 0; x < noise.cols; ++x) noise.at<float>(y, x) = u(rng);
  cv::resize(noise, noise, mask.size(), 0, 0, cv::INTER_LINEAR);
  cv::Mat soft;
  mask.convertTo(soft, CV_32F, 1.0 / 255);
  cv::GaussianBlur(soft, soft, {5, 5}, 1.2);
  cv::Mat jittered = soft > (0.3f + 0.4f * noise);
  mask = jittered;
  // Small false blobs in the background and holes in the person.
  std::uniform_int_distribution<int> px(0, mask.cols - 1), py(0, mask.rows - 1);
  const int blobs = static_cast<int>(u(rng) * 3);
  for (int i = 0; i < blobs; ++i)
    cv::ellipse(mask, {px(rng), py(rng)},
                {2 + static_cast<int>(u(rng) * 5), 2 + static_cast<int>(u(rng) * 4)}, u(rng) * 180,
                0, 360, cv::Scalar(255), cv::FILLED);
  std::vector<cv::Point> on;
  cv::findNonZero(mask, on);
  if (!on.empty()) {
    const int holes = static_cast<int>(u(rng) * 3);
    for (int i = 0; i < holes; ++i)
      cv::circle(mask, on[static_cast<std::size_t>(u(rng) * (on.size() - 1))],
                 1 + static_cast<int>(u(rng) * 2), cv::Scalar(0), cv::FILLED);
  }
  if (preset != NoisePreset::Hard) return true;
  // A limb chunk lost in one camera (e.g. a colour clash with the background).
  if (chunk_camera && !hints.limb_points.empty()) {
    const cv::Point2f c =
        hints.limb_points[static_cast<std::size_t>(u(rng) * (hints.limb_points.size() - 1))];
    cv::circle(mask, c, static_cast<int>(0.5f * hints.scale_px), cv::Scalar(0), cv::FILLED);
  }
  // A shadow blob on the floor at the feet.
  for (const cv::Point2f& f : hints.feet)
    cv::ellipse(mask, f,
                {static_cast<int>(0.9f * hints.scale_px), static_cast<int>(0.25f * hints.scale_px)},
                0, 0, 360, cv::Scalar(255), cv::FILLED);
  // About 1% of camera frames dropped.
  return u(rng) >= 0.01f;
}

void applyImageNoise(NoisePreset preset, cv::Mat& image, const cv::Mat& body,
                     const NoiseHints& hints, std::mt19937& rng) {
  if (preset == NoisePreset::Clean) return;
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  // A soft cast shadow on the floor: the background darkened to 55-75% of its brightness, hue kept.
  cv::Mat shadow(image.size(), CV_32F, cv::Scalar(0));
  for (const cv::Point2f& f : hints.feet)
    cv::ellipse(shadow, f,
                {static_cast<int>(1.4f * hints.scale_px), static_cast<int>(0.4f * hints.scale_px)},
                0, 0, 360, cv::Scalar(1), cv::FILLED);
  const int blur = 2 * static_cast<int>(0.25f * hints.scale_px) + 1;
  cv::GaussianBlur(shadow, shadow, {blur, blur}, 0);
  const float depth = 0.25f + 0.2f * u(rng);
  const float gain = 0.96f + 0.08f * u(rng);  // exposure flicker
  cv::Mat sensor(image.size(), CV_32FC3);
  cv::RNG sensor_rng(rng());
  sensor_rng.fill(sensor, cv::RNG::NORMAL, 0.0, 3.0);
  for (int y = 0; y < image.rows; ++y) {
    cv::Vec3b* px = image.ptr<cv::Vec3b>(y);
    const cv::Vec3f* n = sensor.ptr<cv::Vec3f>(y);
    const float* sh = shadow.ptr<float>(y);
    const uchar* b = body.ptr<uchar>(y);
    for (int x = 0; x < image.cols; ++x) {
      const float s = gain * (b[x] ? 1.0f : 1.0f - depth * sh[x]);
      for (int k = 0; k < 3; ++k) px[x][k] = cv::saturate_cast<uchar>(px[x][k] * s + n[x][k]);
    }
  }
}

}  // namespace voxcap
