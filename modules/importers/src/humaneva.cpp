#include "voxcap/importers/humaneva.h"

#include <spdlog/spdlog.h>

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "voxcap/core/error.h"
#include "voxcap/io/atomic_file.h"
#include "voxcap/io/frame_source.h"

namespace fs = std::filesystem;

namespace voxcap {
namespace {

std::vector<double> numbers(const std::string& text, const std::string& path, std::size_t expected,
                            const std::string& layout) {
  std::istringstream in(text);
  std::vector<double> v;
  std::string token;
  while (in >> token) {
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(token, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != token.size() || !std::isfinite(x))
      throw fileError(path, "'" + token + "' is not a number (expected " + layout + ")");
    v.push_back(x);
  }
  if (v.size() != expected)
    throw fileError(path, "has " + std::to_string(v.size()) + " numbers, expected " +
                              std::to_string(expected) + ": " + layout);
  return v;
}

// The nearest rotation (HumanEva's R are rounded to a few digits).
Eigen::Matrix3d nearestRotation(const Eigen::Matrix3d& m) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d r = svd.matrixU() * svd.matrixV().transpose();
  if (r.determinant() < 0) {
    Eigen::Matrix3d u = svd.matrixU();
    u.col(2) *= -1;
    r = u * svd.matrixV().transpose();
  }
  return r;
}

// "<dir>/<seq>_(<cam>)" + ".avi", or the folder of that name; "" when neither exists.
std::string findImageData(const fs::path& image_dir, const std::string& seq,
                          const std::string& cam) {
  const fs::path base = image_dir / (seq + "_(" + cam + ")");
  for (const char* ext : {".avi", ".AVI", ".mp4", ".mov"}) {
    fs::path p = base;
    p += ext;
    if (fs::is_regular_file(p)) return p.string();
  }
  if (fs::is_directory(base)) return base.string();
  return "";
}

}  // namespace

BouguetCalibration parseBouguetCal(const std::string& text, const std::string& path) {
  const std::vector<double> v = numbers(
      text, path, 22, "fc(2) cc(2) alpha_c(1) kc(5) R(9, row-major) T(3), whitespace separated");
  BouguetCalibration cal;
  cal.fc = {v[0], v[1]};
  cal.cc = {v[2], v[3]};
  cal.alpha_c = v[4];
  for (int i = 0; i < 5; ++i) cal.kc[i] = v[5 + i];
  for (int i = 0; i < 9; ++i) cal.R(i / 3, i % 3) = v[10 + i];
  cal.T_mm = {v[19], v[20], v[21]};
  if (!(cal.fc.x() > 0 && cal.fc.y() > 0))
    throw fileError(path, "focal lengths fc must be positive");
  const double ortho = (cal.R.transpose() * cal.R - Eigen::Matrix3d::Identity()).norm();
  if (ortho > 1e-2)
    throw fileError(path, "R is not a rotation (|R^T R - I| = " + std::to_string(ortho) + ")");
  if (cal.R.determinant() < 0)
    throw fileError(path, "R is a reflection (det R < 0), not a rotation");
  return cal;
}

BouguetCalibration readBouguetCal(const std::string& path) {
  return parseBouguetCal(readTextFile(path, "cannot be read"), path);
}

Camera cameraFromBouguet(const BouguetCalibration& cal, const std::string& name, int width,
                         int height) {
  Camera cam;
  cam.name = name;
  cam.width = width;
  cam.height = height;
  // Bouguet: u = fc1 (xd + alpha_c yd) + cc1 with pixel centres at integers, as voxcap has them
  // (core/camera.h).
  cam.K << cal.fc.x(), cal.alpha_c * cal.fc.x(), cal.cc.x(), 0, cal.fc.y(), cal.cc.y(), 0, 0, 1;
  cam.dist = cal.kc;  // [k1 k2 k3 k4 k5] of Bouguet is OpenCV's [k1 k2 p1 p2 k3]
  cam.cam_from_world.rotation = nearestRotation(cal.R);
  cam.cam_from_world.translation = cal.T_mm / 1000.0;
  return cam;
}

BouguetCalibration bouguetFromCamera(const Camera& cam) {
  BouguetCalibration cal;
  cal.fc = {cam.K(0, 0), cam.K(1, 1)};
  cal.cc = {cam.K(0, 2), cam.K(1, 2)};
  cal.alpha_c = cam.K(0, 1) / cam.K(0, 0);
  cal.kc = cam.dist;
  cal.R = cam.cam_from_world.rotation;
  cal.T_mm = cam.cam_from_world.translation * 1000.0;
  return cal;
}

SyncOffsets parseOfs(const std::string& text, const std::string& path) {
  const std::vector<double> v = numbers(text, path, 3, "IM_ST MC_ST MC_SC");
  SyncOffsets s{v[0], v[1], v[2]};
  if (!(s.mocap_scale > 0))
    throw fileError(path, "MC_SC (mocap frames per image frame) must be positive");
  return s;
}

SyncOffsets readOfs(const std::string& path) {
  return parseOfs(readTextFile(path, "cannot be read"), path);
}

CameraSync synchroniseCameras(const std::vector<SyncOffsets>& sync, int first_image_index) {
  if (sync.empty()) throw Error("no cameras to synchronise");
  CameraSync out;
  const SyncOffsets& ref = sync[0];
  out.mocap_first = ref.mocapIndex(ref.image_start);
  out.mocap_per_frame = ref.mocap_scale;
  for (const SyncOffsets& s : sync) {
    const double at_start = s.imageIndex(out.mocap_first);
    const int offset = static_cast<int>(std::lround(at_start)) - first_image_index;
    out.offsets.push_back(offset);
    // The rounding error at the start and after 10 minutes of video (different rates drift).
    for (int f : {0, 36000}) {
      const double exact =
          s.imageIndex(out.mocap_first + f * out.mocap_per_frame) - first_image_index;
      out.max_residual = std::max(out.max_residual, std::abs(exact - (f + offset)));
    }
  }
  return out;
}

HumanEvaSummary importHumanEva(HumanEvaImport imp, const std::function<void(int, int)>& progress) {
  const fs::path root(imp.subject_dir);
  const fs::path cal_dir = root / "Calibration_Data", sync_dir = root / "Sync_Data",
                 image_dir = root / "Image_Data";
  for (const fs::path& d : {cal_dir, sync_dir, image_dir})
    if (!fs::is_directory(d))
      throw fileError(
          d.string(),
          "not found (a HumanEva subject folder has Calibration_Data, Sync_Data and Image_Data)");
  if (imp.sequence.empty()) throw Error("no sequence given (e.g. --sequence Combo_1)");

  std::vector<std::string> cameras = imp.cameras;
  const bool listed = !cameras.empty();
  if (!listed) {
    for (const auto& e : fs::directory_iterator(cal_dir))
      if (e.path().extension() == ".cal") cameras.push_back(e.path().stem().string());
    std::sort(cameras.begin(), cameras.end());
  }
  HumanEvaSummary summary;
  std::vector<SyncOffsets> sync;
  std::vector<std::string> sources;
  Rig rig;
  for (const std::string& cam : cameras) {
    const fs::path cal = cal_dir / (cam + ".cal");
    const fs::path ofs = sync_dir / (imp.sequence + "_(" + cam + ").ofs");
    const std::string data = findImageData(image_dir, imp.sequence, cam);
    std::string missing;
    if (!fs::is_regular_file(cal))
      missing = cal.string();
    else if (!fs::is_regular_file(ofs))
      missing = ofs.string();
    else if (data.empty())
      missing = (image_dir / (imp.sequence + "_(" + cam + ").avi")).string() +
                " (or a folder of that name)";
    if (!missing.empty()) {
      if (listed) throw fileError(missing, "not found for camera " + cam);
      spdlog::info("import humaneva: camera {} skipped: no {}", cam, missing);
      continue;
    }
    auto source = FrameSource::open(data);
    const cv::Size size = source->frameSize();
    rig.cameras.push_back(
        cameraFromBouguet(readBouguetCal(cal.string()), cam, size.width, size.height));
    sync.push_back(readOfs(ofs.string()));
    sources.push_back(data);
    summary.cameras.push_back(cam);
  }
  if (rig.cameras.empty())
    throw fileError(image_dir.string(),
                    "no camera has all of Calibration_Data/<cam>.cal, Sync_Data/" + imp.sequence +
                        "_(<cam>).ofs and Image_Data/" + imp.sequence + "_(<cam>).avi");
  summary.sync = synchroniseCameras(sync, imp.first_image_index);
  if (summary.sync.max_residual > 0.5)
    spdlog::warn(
        "import humaneva: the cameras' .ofs rates differ; frames drift up to {:.2f} frames apart "
        "over 10 minutes",
        summary.sync.max_residual);
  rig.fps = 120.0 / summary.sync.mocap_per_frame;  // the Vicon runs at 120 Hz

  const std::string bg_seq =
      imp.background_sequence.empty() ? "Background_1" : imp.background_sequence;
  RecordingImport& rec = imp.recording;
  rec.rig = rig;
  rec.recordings.clear();
  for (std::size_t c = 0; c < rig.cameras.size(); ++c) {
    CameraRecording r;
    r.camera = rig.cameras[c].name;
    r.source = sources[c];
    r.offset = summary.sync.offsets[c];
    r.background = findImageData(image_dir, bg_seq, r.camera);
    if (r.background.empty() && !imp.background_sequence.empty())
      throw fileError((image_dir / (bg_seq + "_(" + r.camera + ").avi")).string(),
                      "background sequence not found");
    rec.recordings.push_back(r);
  }
  summary.import = importRecording(rec, progress);

  nlohmann::json j;
  j["source"] = "HumanEva";
  j["subject_dir"] = fs::absolute(root).string();
  j["sequence"] = imp.sequence;
  j["cameras"] = summary.cameras;
  j["frame_offsets"] = summary.sync.offsets;
  j["first_image_index"] = imp.first_image_index;
  j["mocap_index_of_frame_0"] =
      summary.sync.mocap_first + rec.first_frame * summary.sync.mocap_per_frame;
  j["mocap_frames_per_frame"] = summary.sync.mocap_per_frame;
  j["sync_max_residual_frames"] = summary.sync.max_residual;
  writeTextFile((fs::path(rec.out) / "import.json").string(), j.dump(2) + "\n");
  return summary;
}

}  // namespace voxcap
