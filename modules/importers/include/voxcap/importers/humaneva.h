#pragma once
// HumanEva-I / II import (`voxcap import humaneva`), written from the format notes in
// ../shared/data/humaneva-formats.md (no HumanEva code or data is used):
//   <S>/Calibration_Data/<Cam>.cal             Bouguet camera model, millimetres
//   <S>/Sync_Data/<Seq>_(<Cam>).ofs            IM_ST MC_ST MC_SC: mocap = MC_ST + (image - IM_ST) *
//   MC_SC <S>/Image_Data/<Seq>_(<Cam>).avi or a folder of frames of that name
// Ground truth is not needed (HumanEva-II's test set has none).

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "voxcap/core/camera.h"
#include "voxcap/importers/recording_import.h"

namespace voxcap {

// A .cal file: fc(2) cc(2) alpha_c(1) kc(5) R(9, row-major) T(3), world -> camera Xc = R X + T
// (mm).
struct BouguetCalibration {
  Eigen::Vector2d fc = Eigen::Vector2d::Zero();
  Eigen::Vector2d cc = Eigen::Vector2d::Zero();  // 0-based pixels, pixel centres at integers
  double alpha_c = 0.0;
  std::array<double, 5> kc{{0, 0, 0, 0, 0}};  // k1 k2 p1 p2 k3 (the OpenCV order)
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d T_mm = Eigen::Vector3d::Zero();
};
// Throws voxcap::Error naming `path` for a short or malformed file or an R that is not a rotation.
BouguetCalibration parseBouguetCal(const std::string& text, const std::string& path);
BouguetCalibration readBouguetCal(const std::string& path);

// The voxcap camera (metres; voxcap's pixel centres at +0.5, see core/camera.h) of a .cal.
Camera cameraFromBouguet(const BouguetCalibration& cal, const std::string& name, int width,
                         int height);
// And back (for writing .cal files of synthetic rigs and for tests).
BouguetCalibration bouguetFromCamera(const Camera& camera);

// A .ofs file: the image <-> mocap frame map of one camera.
struct SyncOffsets {
  double image_start = 0;  // IM_ST
  double mocap_start = 0;  // MC_ST
  double mocap_scale = 0;  // MC_SC (about 2: mocap at 120 Hz, video at 60 Hz)
  double mocapIndex(double image_index) const {
    return mocap_start + (image_index - image_start) * mocap_scale;
  }
  double imageIndex(double mocap_index) const {
    return image_start + (mocap_index - mocap_start) / mocap_scale;
  }
};
SyncOffsets parseOfs(const std::string& text, const std::string& path);
SyncOffsets readOfs(const std::string& path);

// Per-camera frame offsets that synchronise the cameras: dataset frame 0 is the reference camera's
// (the first one's) image IM_ST, and camera c's frame is the one nearest the same mocap instant.
// `first_image_index`: the number of a video's first frame in the .ofs numbering (1 in the
// MATLAB toolkit). `max_residual` gets the largest |fractional frame| of the rounding.
struct CameraSync {
  std::vector<int> offsets;    // source frame = dataset frame + offset
  double mocap_first = 0;      // mocap index of dataset frame 0
  double mocap_per_frame = 0;  // mocap frames per dataset frame
  double max_residual = 0;
};
CameraSync synchroniseCameras(const std::vector<SyncOffsets>& sync, int first_image_index = 1);

struct HumanEvaImport {
  std::string subject_dir;           // <S>, holding Calibration_Data, Sync_Data, Image_Data
  std::string sequence;              // e.g. "Combo_1"
  std::vector<std::string> cameras;  // empty: every camera with a .cal, a .ofs and image data
  std::string
      background_sequence;  // e.g. "Background_1": median of its frames; empty: of the sequence's
  int first_image_index = 1;
  RecordingImport recording;  // out, frames, silhouette options (rig and recordings filled in)
};

struct HumanEvaSummary {
  ImportSummary import;
  CameraSync sync;
  std::vector<std::string> cameras;
};

HumanEvaSummary importHumanEva(HumanEvaImport import,
                               const std::function<void(int, int)>& progress = {});

}  // namespace voxcap
