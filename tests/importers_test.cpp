// Importers (modules/importers): HumanEva .cal / .ofs from hand-written files, checked against the
// toolkit's projection formula as ../shared/data/humaneva-formats.md describes it; recordings
// (videos, image folders, offsets) into datasets, checked against the synthetic frames they were
// made from.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "scene.h"
#include "voxcap/importers/humaneva.h"
#include "voxcap/importers/recording_import.h"
#include "voxcap/io/dataset.h"
#include "voxcap/io/rig_io.h"
#include "voxcap/silhouette/mask_score.h"
#include "voxcap/synth/generator.h"

namespace fs = std::filesystem;
using namespace voxcap;

namespace {

// A camera of HumanEva's kind: 640x480, some distortion and a little skew, 4 m from the origin.
const char* kCal =
    "  1011.2  1009.7\n 322.4 241.9\n 0.0012\n -0.21 0.18 0.0011 -0.0007 -0.05\n"
    " 0.8660254 -0.5 0\n -0.1294095 -0.2241439 -0.9659258\n 0.4829629 0.8365163 -0.2588190\n"
    " -120.5 855.0 4210.0\n";

// The toolkit's projection as the notes give it (world mm -> 0-based pixel), written out here
// independently of the importer.
Eigen::Vector2d toolkitProject(const Eigen::Vector3d& X_mm) {
  const double fc[2] = {1011.2, 1009.7}, cc[2] = {322.4, 241.9}, alpha = 0.0012;
  const double kc[5] = {-0.21, 0.18, 0.0011, -0.0007, -0.05};
  Eigen::Matrix3d R;
  R << 0.8660254, -0.5, 0, -0.1294095, -0.2241439, -0.9659258, 0.4829629, 0.8365163, -0.2588190;
  const Eigen::Vector3d Xc = R * X_mm + Eigen::Vector3d(-120.5, 855.0, 4210.0);
  const double x = Xc.x() / Xc.z(), y = Xc.y() / Xc.z(), r2 = x * x + y * y;
  const double radial = 1 + kc[0] * r2 + kc[1] * r2 * r2 + kc[4] * r2 * r2 * r2;
  const double xd = radial * x + 2 * kc[2] * x * y + kc[3] * (r2 + 2 * x * x);
  const double yd = radial * y + kc[2] * (r2 + 2 * y * y) + 2 * kc[3] * x * y;
  return {fc[0] * (xd + alpha * yd) + cc[0], fc[1] * yd + cc[1]};
}

void writeText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

void writeVideo(const std::string& path, const std::vector<cv::Mat>& frames) {
  cv::VideoWriter w(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 60.0, frames[0].size());
  REQUIRE(w.isOpened());
  for (const cv::Mat& f : frames) w.write(f);
}

}  // namespace

TEST_CASE("a HumanEva .cal camera projects world points where the toolkit's formula does",
          "[importers]") {
  const BouguetCalibration cal = parseBouguetCal(kCal, "C1.cal");
  const Camera cam = cameraFromBouguet(cal, "C1", 640, 480);
  // The rotation was rounded to 7 digits in the file; the importer's nearest rotation differs by
  // ~1e-7.
  int checked = 0;
  for (double x = -1000; x <= 1000; x += 500)
    for (double y = -1000; y <= 1000; y += 500)
      for (double z = 0; z <= 2000; z += 500) {
        const Eigen::Vector2d expected = toolkitProject({x, y, z});
        const auto ours = cam.project(Eigen::Vector3d(x, y, z) / 1000.0);
        REQUIRE(ours);
        if (expected.x() < 0 || expected.y() < 0 || expected.x() > 640 || expected.y() > 480)
          continue;
        // The toolkit's pixel centres are voxcap's (core/camera.h): the same numbers.
        CHECK((*ours - expected).norm() < 1e-3);
        ++checked;
      }
  CHECK(checked > 30);
  // The converted camera survives rig.yaml, and converts back.
  test::TempDir dir;
  Rig rig;
  rig.cameras.push_back(cam);
  writeRig(dir.file("rig.yaml"), rig);
  const Camera back = readRig(dir.file("rig.yaml")).cameras[0];
  CHECK((*back.project({0.3, 0.2, 1.1}) - *cam.project({0.3, 0.2, 1.1})).norm() < 1e-9);
  const BouguetCalibration again = bouguetFromCamera(cam);
  CHECK((again.cc - cal.cc).norm() < 1e-12);
  CHECK(std::abs(again.alpha_c - cal.alpha_c) < 1e-12);
  CHECK((again.T_mm - cal.T_mm).norm() < 1e-9);
}

TEST_CASE("malformed .cal and .ofs files are named with what is wrong", "[importers]") {
  CHECK_THROWS_WITH(
      parseBouguetCal("1 2 3", "S2/Calibration_Data/C1.cal"),
      Catch::Contains("C1.cal: has 3 numbers, expected 22") && Catch::Contains("fc(2) cc(2)"));
  std::string bad = kCal;
  bad.replace(bad.find("322.4"), 5, "32x.4");
  CHECK_THROWS_WITH(parseBouguetCal(bad, "C1.cal"), Catch::Contains("'32x.4' is not a number"));
  CHECK_THROWS_WITH(parseBouguetCal("1 1 0 0 0 0 0 0 0 0 2 0 0 0 1 0 0 0 1 0 0 0", "C2.cal"),
                    Catch::Contains("R is not a rotation"));
  CHECK_THROWS_WITH(parseOfs("1 2", "x.ofs"),
                    Catch::Contains("x.ofs: has 2 numbers, expected 3: IM_ST MC_ST MC_SC"));
  CHECK_THROWS_WITH(parseOfs("1 2 0", "x.ofs"), Catch::Contains("MC_SC"));
}

TEST_CASE(".ofs files synchronise the cameras to the nearest frame of the same mocap instant",
          "[importers]") {
  // C1's image 5 is mocap frame 11; C2 started recording 3 frames later (its image 2 is mocap 11),
  // C3 is half a frame off.
  const SyncOffsets c1 = parseOfs("5 11 2", "C1.ofs"), c2 = parseOfs("2 11 2", "C2.ofs"),
                    c3 = parseOfs("1 10 2", "C3.ofs");
  CHECK(c1.mocapIndex(7) == 15);
  CHECK(c1.imageIndex(15) == 7);
  const CameraSync s = synchroniseCameras({c1, c2, c3}, 1);
  REQUIRE(s.offsets.size() == 3);
  CHECK(s.offsets[0] == 4);  // dataset frame 0 = C1's image 5 = its video frame 4 (0-based)
  CHECK(s.offsets[1] == 1);
  CHECK(s.mocap_first == 11);
  CHECK(s.mocap_per_frame == 2);
  CHECK(s.max_residual == Approx(0.5));
  CHECK(synchroniseCameras({c1, c2}, 1).max_residual == 0);
}

TEST_CASE("a HumanEva-layout subject folder imports into a dataset that matches its source",
          "[importers][synth]") {
  test::TempDir dir;
  SynthOptions o;
  o.frames = 24;
  o.images = true;
  o.rig = "tri3";
  o.out = dir.file("truth");
  generateDataset(o);
  const auto truth = Dataset::open(dir.file("truth"));

  // S9 in HumanEva's layout: .cal per camera, .ofs per camera, an AVI per camera whose recording
  // started `lead[c]` frames before the synchronised sequence, and an empty-scene AVI.
  const fs::path s9 = dir.file("S9");
  for (const char* d : {"Calibration_Data", "Sync_Data", "Image_Data"})
    fs::create_directories(s9 / d);
  const int lead[3] = {2, 5, 0};
  for (int c = 0; c < 3; ++c) {
    const Camera& cam = truth->rig().cameras[c];
    const BouguetCalibration cal = bouguetFromCamera(cam);
    std::ostringstream text;
    text.precision(17);
    text << cal.fc.x() << " " << cal.fc.y() << "\n"
         << cal.cc.x() << " " << cal.cc.y() << "\n"
         << cal.alpha_c << "\n";
    for (double k : cal.kc) text << k << " ";
    text << "\n";
    for (int i = 0; i < 9; ++i) text << cal.R(i / 3, i % 3) << (i % 3 == 2 ? "\n" : " ");
    text << cal.T_mm.x() << " " << cal.T_mm.y() << " " << cal.T_mm.z() << "\n";
    writeText((s9 / "Calibration_Data" / (cam.name + ".cal")).string(), text.str());
    // Image numbers start at 1 (MATLAB); image lead+1 is mocap frame 100 for every camera.
    writeText((s9 / "Sync_Data" / ("Walking_1_(" + cam.name + ").ofs")).string(),
              std::to_string(lead[c] + 1) + " 100 2\n");
    std::vector<cv::Mat> frames, background;
    const cv::Mat bg = cv::imread(dir.file("truth/" + cam.name + "/background.png"));
    for (int i = 0; i < lead[c]; ++i) frames.push_back(bg);  // frames before the sequence
    std::string problem;
    for (int f = 0; f < 24; ++f) frames.push_back(truth->loadImage(c, f, problem));
    writeVideo((s9 / "Image_Data" / ("Walking_1_(" + cam.name + ").avi")).string(), frames);
    writeVideo((s9 / "Image_Data" / ("Background_1_(" + cam.name + ").avi")).string(),
               {bg, bg, bg});
  }
  // A fourth camera with calibration but no video is skipped, not fatal.
  fs::copy_file(s9 / "Calibration_Data" / "C1.cal", s9 / "Calibration_Data" / "C9.cal");

  HumanEvaImport imp;
  imp.subject_dir = s9.string();
  imp.sequence = "Walking_1";
  imp.recording.out = dir.file("imported");
  const HumanEvaSummary s = importHumanEva(imp);
  CHECK(s.cameras == std::vector<std::string>{"C1", "C2", "C3"});
  CHECK(s.sync.offsets == std::vector<int>{2, 5, 0});
  CHECK(s.import.frames == 24);
  CHECK(s.import.camera_frames_missing == 0);

  const auto ds = Dataset::open(dir.file("imported"));
  REQUIRE(ds->rig().cameras.size() == 3);
  CHECK(ds->rig().fps == Approx(60));
  CHECK_FALSE(ds->hasTruth());
  for (int c = 0; c < 3; ++c) {
    const Camera& a = truth->rig().cameras[c];
    const Camera& b = ds->rig().cameras[c];
    for (const Eigen::Vector3d& x : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.5, -0.3, 1.7)})
      CHECK((*a.project(x) - *b.project(x)).norm() < 1e-6);
    // Frames line up: every imported silhouette matches the rendered mask of its own frame best.
    double sum = 0;
    for (int f = 0; f < 24; ++f) {
      std::string problem;
      const cv::Mat mine = ds->loadSilhouette(c, f, problem),
                    theirs = truth->loadSilhouette(c, f, problem);
      REQUIRE_FALSE(mine.empty());
      const double iou = maskIoU(mine, theirs);
      sum += iou;
      if (f == 0) continue;
      const cv::Mat previous = truth->loadSilhouette(c, f - 1, problem);
      if (maskIoU(theirs, previous) < 0.95)
        CHECK(iou > maskIoU(mine, previous));  // where the subject moved
    }
    INFO("camera " << c);
    // Through MJPG compression, whose colour fringe round the person the extraction's hysteresis
    // partly takes (ForegroundOptions::weak_threshold).
    CHECK(sum / 24 > 0.93);
  }
  const std::string json = [&] {
    std::ifstream in(dir.file("imported/import.json"));
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  CHECK_THAT(json, Catch::Contains("\"mocap_index_of_frame_0\": 100"));

  imp.cameras = {"C1", "C9"};
  CHECK_THROWS_WITH(importHumanEva(imp),
                    Catch::Contains("Sync_Data/Walking_1_(C9).ofs: not found for camera C9"));
  imp.cameras.clear();
  imp.sequence = "Jog_1";
  CHECK_THROWS_WITH(importHumanEva(imp), Catch::Contains("no camera has all of"));
}

TEST_CASE("a recording with a missing frame and a camera offset imports the rest",
          "[importers][synth]") {
  test::TempDir dir;
  SynthOptions o;
  o.frames = 8;
  o.images = true;
  o.rig = "tri3";
  o.out = dir.file("truth");
  generateDataset(o);
  // Image folders as a user might have them: any names, in order; C2's folder lacks frame 3 and
  // starts one frame early.
  RecordingImport rec;
  rec.rig = readRig(dir.file("truth/rig.yaml"));
  for (const char* cam : {"C1", "C2", "C3"}) {
    const fs::path src = dir.file(std::string("rec_") + cam);
    fs::create_directories(src);
    const int shift = std::string(cam) == "C2" ? 1 : 0;
    if (shift)
      fs::copy_file(dir.file(std::string("truth/") + cam + "/background.png"),
                    src / "shot_0000.png");
    for (int f = 0; f < 8; ++f) {
      if (std::string(cam) == "C2" && f == 3) continue;
      char name[32];
      std::snprintf(name, sizeof(name), "shot_%04d.png", f + shift);
      fs::copy_file(dir.file(std::string("truth/") + cam + "/image/" + frameFileName(f)),
                    src / name);
    }
    rec.recordings.push_back(
        {cam, src.string(), shift, dir.file(std::string("truth/") + cam + "/background.png")});
  }
  rec.out = dir.file("ds");
  const ImportSummary s = importRecording(rec);
  CHECK(s.frames == 8);
  CHECK(s.camera_frames_missing == 1);
  REQUIRE(s.problems.size() == 1);
  CHECK_THAT(s.problems[0],
             Catch::Contains("camera C2, frame 3") && Catch::Contains("gap in the numbering"));
  const auto truth = Dataset::open(dir.file("truth"));
  const auto ds = Dataset::open(dir.file("ds"));
  for (int c = 0; c < 3; ++c)
    for (int f = 0; f < 8; ++f) {
      std::string problem;
      const cv::Mat mine = ds->loadSilhouette(c, f, problem);
      if (c == 1 && f == 3) {
        CHECK(mine.empty());
        continue;
      }
      REQUIRE_FALSE(mine.empty());
      CHECK(maskIoU(mine, truth->loadSilhouette(c, f, problem)) > 0.95);
    }
  cv::imwrite(dir.file("small.png"), cv::Mat(10, 10, CV_8UC3, cv::Scalar(0)));
  rec.recordings[0].background = dir.file("small.png");
  CHECK_THROWS_WITH(importRecording(rec),
                    Catch::Contains("small.png: background is 10x10 but camera C1 is 656x490"));
  rec.recordings[1].source = dir.file("nothing");
  CHECK_THROWS_WITH(importRecording(rec), Catch::Contains("nothing: not found"));
  rec.recordings[1].camera = "C7";
  CHECK_THROWS_WITH(importRecording(rec),
                    Catch::Contains("camera 'C7' is not in the rig (cameras: C1, C2, C3)"));
}

TEST_CASE("frames a codec block narrower than the rig says import with the rig's pixel coordinates",
          "[importers]") {
  // The Pose2Sim demo's case: the calibration gives the coded width (1088), two videos decode to
  // the display width (1080). The frames keep the calibration's pixel coordinates.
  test::TempDir dir;
  RecordingImport rec;
  rec.rig = test::ringRig(2);  // 656 x 490
  for (const Camera& cam : rec.rig.cameras) {
    const fs::path src = dir.file("rec_" + cam.name);
    fs::create_directories(src);
    const int width = cam.name == rec.rig.cameras[0].name ? 648 : 656;
    for (int f = 0; f < 3; ++f)
      cv::imwrite((src / ("f" + std::to_string(f) + ".png")).string(),
                  cv::Mat(490, width, CV_8UC3, cv::Scalar(40, 80, 120)));
    rec.recordings.push_back({cam.name, src.string(), 0, ""});
  }
  rec.silhouettes = false;
  rec.out = dir.file("ds");
  CHECK(importRecording(rec).frames == 3);
  const Rig written = readRig(dir.file("ds/rig.yaml"));
  CHECK(written.cameras[0].width == 648);
  CHECK(written.cameras[1].width == 656);
  CHECK(written.cameras[0].K == rec.rig.cameras[0].K);
  // More than a block apart is a different camera or a scaled video: refused.
  rec.rig.cameras[0].width = 700;
  CHECK_THROWS_WITH(importRecording(rec),
                    Catch::Contains("frames are 648x490 but the rig says 700x490"));
}
