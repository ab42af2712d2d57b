// The `voxcap` command end to end: exit codes and messages a user sees.
#include <catch2/catch.hpp>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "scene.h"
#include "voxcap/io/joints_csv.h"
#include "voxcap/io/rig_io.h"
#include "voxcap/joint_map/joint_regressor.h"

using namespace voxcap;

namespace {
struct Result {
  int code;
  std::string output;
};
Result run(const std::string& args) {
  const std::string cmd = std::string(VOXCAP_BIN) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  REQUIRE(pipe);
  std::string out;
  std::array<char, 4096> buf;
  while (size_t n = fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}
}  // namespace

TEST_CASE("voxcap stages lists stages with their options", "[cli]") {
  const Result r = run("stages");
  CHECK(r.code == 0);
  CHECK_THAT(r.output, Catch::Contains("silhouette.load") && Catch::Contains("min_cameras") &&
                           Catch::Contains("frame set -> silhouette set"));
  // What a stage reads beside its input.
  CHECK_THAT(
      r.output,
      Catch::Contains(
          "init.silhouette  (labelled cloud -> pose; also reads the frame's silhouette set)"));
  CHECK_THAT(r.output, Catch::Contains("run sinks") &&
                           Catch::Contains("poses.bvh poses.trc poses.json stage_ms.png"));
}

TEST_CASE("voxcap validate names the problem and exits non-zero", "[cli]") {
  test::TempDir dir;
  std::ofstream(dir.file("bad.yaml")) << "- type: silhouette.load\n  treshold: 3\n";
  const Result r = run("validate " + dir.file("bad.yaml"));
  CHECK(r.code != 0);
  CHECK_THAT(r.output, Catch::Contains("bad.yaml:1") &&
                           Catch::Contains("unknown option 'treshold'") &&
                           Catch::Contains("valid options: threshold, min_cameras"));
  std::ofstream(dir.file("good.yaml")) << "- type: silhouette.load\n";
  CHECK(run("validate " + dir.file("good.yaml")).code == 0);
}

TEST_CASE("voxcap smooth low-passes a joints.csv and names a bad cut-off", "[cli]") {
  // A still subject with 1 cm of alternating jitter on every joint (the Nyquist frequency): a
  // 6 Hz low-pass at 60 fps takes nearly all of it out and keeps the mean.
  test::TempDir dir;
  {
    JointsCsvWriter raw(dir.file("raw.csv"));
    for (int f = 0; f < 60; ++f) {
      Skeleton s;
      for (int j = 0; j < kNumJoints; ++j)
        s.set(static_cast<Joint>(j), {0.1 * j, f % 2 ? 0.01 : -0.01, 1});
      raw.write(f, s);
    }
  }
  for (const char* mode : {"", " --online"}) {
    CAPTURE(mode);
    const Result r = run("smooth --in " + dir.file("raw.csv") + " --out " + dir.file("s.csv") +
                         " --cutoff 6" + mode);
    CHECK(r.code == 0);
    const std::vector<PoseRow> rows = readJointsCsv(dir.file("s.csv"));
    REQUIRE(rows.size() == 60);
    CHECK(std::abs(rows[40].pose[Joint::Head].y()) < 0.001);
    CHECK(rows[40].pose[Joint::Head].x() == Approx(0.0).margin(1e-9));
  }
  const Result bad =
      run("smooth --in " + dir.file("raw.csv") + " --out " + dir.file("s.csv") + " --cutoff 45");
  CHECK(bad.code != 0);
  CHECK_THAT(bad.output, Catch::Contains("cut-off") && Catch::Contains("half the frame rate"));
}

TEST_CASE("voxcap offsets learns a pose.joint_offsets step that a pipeline takes", "[cli]") {
  test::TempDir dir;
  REQUIRE(run("synth --motion builtin:walk --rig tri3 --frames 60 --quiet --out " + dir.file("ds"))
              .code == 0);
  // The estimate: the truth 5 cm too low everywhere.
  {
    JointsCsvWriter est(dir.file("est.csv"));
    for (PoseRow r : readJointsCsv(dir.file("ds/joints.csv"))) {
      for (auto& p : r.pose.position) p.z() -= 0.05;
      est.write(r.frame, r.pose);
    }
  }
  const Result r = run("offsets --truth " + dir.file("ds/joints.csv") + " --estimate " +
                       dir.file("est.csv") + " --out " + dir.file("step.yaml"));
  REQUIRE(r.code == 0);
  double before = 0, after = 0;
  REQUIRE(std::sscanf(r.output.substr(r.output.find("on them")).c_str(), "on them %lf -> %lf",
                      &before, &after) == 2);
  CHECK(before == Approx(50.0).margin(0.1));
  CHECK(after < 0.5 * before);
  // The step, appended to a pipeline that gives poses, validates.
  {
    std::ifstream track(test::sourceDir() + "/pipelines/paper.yaml");
    std::ifstream step(dir.file("step.yaml"));
    std::ofstream p(dir.file("p.yaml"));
    p << track.rdbuf() << "\n" << step.rdbuf();
  }
  const Result valid = run("validate " + dir.file("p.yaml"));
  CHECK(valid.code == 0);
  CHECK_THAT(valid.output, Catch::Contains("pose.joint_offsets") && Catch::Contains("l_wrist"));
  const Result mismatch = run("offsets --truth " + dir.file("ds/joints.csv") + " " +
                              dir.file("ds/joints.csv") + " --estimate " + dir.file("est.csv"));
  CHECK(mismatch.code == 1);
  CHECK_THAT(mismatch.output, Catch::Contains("2 --truth files against 1 --estimate"));
  // --regressor: the same estimates' error learned as offsets that follow the pose, written as
  // the CSV that pose.joint_offsets.regressor reads.
  const Result reg = run("offsets --truth " + dir.file("ds/joints.csv") + " --estimate " +
                         dir.file("est.csv") + " --regressor " + dir.file("reg.csv"));
  REQUIRE(reg.code == 0);
  REQUIRE(std::sscanf(reg.output.substr(reg.output.find("on them")).c_str(), "on them %lf -> %lf",
                      &before, &after) == 2);
  CHECK(before == Approx(50.0).margin(0.1));
  CHECK(after < 1.0);
  const JointRegressor learned = JointRegressor::read(dir.file("reg.csv"));
  // --groups: each file scored by a regressor learned on the other groups' files only.
  const std::string two = " --truth " + dir.file("ds/joints.csv") + " --truth " +
                          dir.file("ds/joints.csv") + " --estimate " + dir.file("est.csv") +
                          " --estimate " + dir.file("est.csv");
  const Result groups = run("offsets" + two + " --regressor " + dir.file("r4.csv") +
                            " --groups first --groups second");
  REQUIRE(groups.code == 0);
  for (const char* label : {"left out first:", "left out second:"}) {
    const auto at = groups.output.find(label);
    REQUIRE(at != std::string::npos);
    double b = 0, a = 0;
    REQUIRE(std::sscanf(groups.output.substr(groups.output.find("frames, ", at)).c_str(),
                        "frames, %lf -> %lf", &b, &a) == 2);
    CHECK(b == Approx(50.0).margin(0.1));
    CHECK(a < 1.0);
  }
  const Result one_label =
      run("offsets" + two + " --regressor " + dir.file("r5.csv") + " --groups first");
  CHECK(one_label.code == 1);
  CHECK_THAT(one_label.output, Catch::Contains("1 --groups against 2 --truth"));
  CHECK(learned.weights.cwiseAbs().maxCoeff() > 0.01);
  const Result ridge =
      run("offsets --truth " + dir.file("ds/joints.csv") + " --estimate " + dir.file("est.csv") +
          " --regressor " + dir.file("r2.csv") + " --ridge -1");
  CHECK(ridge.code == 1);
  CHECK_THAT(ridge.output, Catch::Contains("--ridge"));
  const Result joints =
      run("offsets --truth " + dir.file("ds/joints.csv") + " --estimate " + dir.file("est.csv") +
          " --regressor " + dir.file("r3.csv") + " --joints neck,l_elbo");
  CHECK(joints.code == 1);
  CHECK_THAT(joints.output, Catch::Contains("l_elbo") && Catch::Contains("valid: head, neck"));
}

TEST_CASE("voxcap arm-prior builds a prior the tracker reads; a bad file is named", "[cli]") {
  test::TempDir dir;
  REQUIRE(
      run("synth --motion builtin:gestures --rig tri3 --frames 30 --quiet --out " + dir.file("ds"))
          .code == 0);
  const Result r =
      run("arm-prior --joints " + dir.file("ds/joints.csv") + " --out " + dir.file("arms.csv"));
  REQUIRE(r.code == 0);
  CHECK_THAT(r.output, Catch::Contains("from 30 frames of 1 files"));
  // A run that names it by an absolute path reads it; one that names a missing file stops before
  // any frame, naming the option and the file.
  const std::string track = test::sourceDir() + "/pipelines/track.yaml --quiet --frames 0:3 ";
  const Result ok =
      run("run " + track + "--dataset " + dir.file("ds") + " --out " + dir.file("out") +
          " --track.hierarchical.arm_prior=" + dir.file("arms.csv"));
  CHECK(ok.code == 0);
  const Result missing =
      run("run " + track + "--dataset " + dir.file("ds") + " --out " + dir.file("out2") +
          " --track.hierarchical.arm_prior=" + dir.file("none.csv"));
  CHECK(missing.code != 0);
  CHECK_THAT(missing.output, Catch::Contains("arm_prior") && Catch::Contains(dir.file("none.csv")));
  const Result no_file =
      run("arm-prior --joints " + dir.file("none.csv") + " --out " + dir.file("x.csv"));
  CHECK(no_file.code == 1);
  CHECK_THAT(no_file.output, Catch::Contains(dir.file("none.csv")));
}

TEST_CASE("voxcap eval reports Eq. (7) and writes its files", "[cli]") {
  test::TempDir dir;
  {
    JointsCsvWriter truth(dir.file("truth.csv")), est(dir.file("est.csv"));
    for (int f = 0; f < 5; ++f) {
      Skeleton a, b;
      for (int j = 0; j < kNumJoints; ++j) {
        a.set(static_cast<Joint>(j), {0.1 * j, 0, 1});
        b.set(static_cast<Joint>(j), {0.1 * j, 0.010, 1});
      }
      truth.write(f, a);
      est.write(f, b);
    }
  }
  const Result r = run("eval --truth " + dir.file("truth.csv") + " --estimate " +
                       dir.file("est.csv") + " --out " + dir.file("ev"));
  CHECK(r.code == 0);
  CHECK_THAT(r.output, Catch::Contains("mean error 10.0 mm over 5 frames"));
  CHECK(std::filesystem::exists(dir.file("ev/eval.json")));
  CHECK(std::filesystem::exists(dir.file("ev/error_over_frames.png")));
  const Result bad =
      run("eval --truth " + dir.file("none.csv") + " --estimate " + dir.file("est.csv"));
  CHECK(bad.code != 0);
  CHECK_THAT(bad.output, Catch::Contains("none.csv: cannot be opened"));
}

TEST_CASE(
    "voxcap masks scores a run's extracted masks against the dataset's and names a bad folder",
    "[cli]") {
  test::TempDir dir;
  REQUIRE(
      run("synth --motion builtin:walk --frames 3 --images --out " + dir.file("ds") + " --quiet")
          .code == 0);
  REQUIRE(run("run " + test::sourceDir() + "/pipelines/silhouettes_from_images.yaml " +
              "--dataset " + dir.file("ds") + " --out " + dir.file("out") + " --quiet")
              .code == 0);
  const Result r = run("masks --truth " + dir.file("ds") + " --estimate " +
                       dir.file("out/dumps/silhouette.extract") + " --out " + dir.file("s.csv"));
  CHECK(r.code == 0);
  CHECK_THAT(r.output, Catch::Contains("12 masks (0 missing): IoU mean 0.9"));
  // The walk stays inside the rig's volume: the same masks again, over all 3 frames.
  CHECK_THAT(r.output, Catch::Contains("inside the capture volume (3 frames") &&
                           Catch::Contains("12 masks: IoU mean 0.9"));
  std::ifstream csv(dir.file("s.csv"));
  std::string header;
  std::getline(csv, header);
  CHECK(header == "frame,camera,iou,missed,false_positive");
  const Result bad = run("masks --truth " + dir.file("ds") + " --estimate " + dir.file("nowhere"));
  CHECK(bad.code != 0);
  CHECK_THAT(bad.output, Catch::Contains("nowhere: not a folder of extracted masks"));
}

TEST_CASE(
    "voxcap run on a fixture dataset writes run.json and refuses a bad override or thread count",
    "[cli]") {
  test::TempDir dir;
  Rig rig = test::ringRig(2, 4.0, 2.0, 64, 48);
  test::Scene scene{std::make_shared<test::Sphere>(Eigen::Vector3d(0, 0, 1), 0.4)};
  std::vector<std::vector<cv::Mat>> masks(3);
  for (auto& f : masks)
    for (const Camera& cam : rig.cameras) f.push_back(test::renderMask(cam, scene));
  test::writeDataset(dir.file("ds"), rig, masks);
  std::ofstream(dir.file("p.yaml")) << "- type: silhouette.load\n";
  const Result ok = run("run " + dir.file("p.yaml") + " --dataset " + dir.file("ds") + " --out " +
                        dir.file("out") + " --quiet");
  CHECK(ok.code == 0);
  CHECK_THAT(ok.output, Catch::Contains("3 frames (3 ok, 0 failed"));
  CHECK(std::filesystem::exists(dir.file("out/run.json")));
  const Result bad = run("run " + dir.file("p.yaml") + " --dataset " + dir.file("ds") + " --out " +
                         dir.file("out2") + " --silhouette.load.thresh=4");
  CHECK(bad.code != 0);
  CHECK_THAT(bad.output, Catch::Contains("has no option 'thresh'"));
  CHECK_FALSE(std::filesystem::exists(dir.file("out2/run.json")));
  const Result nods = run("run " + dir.file("p.yaml") + " --dataset " + dir.file("nothing") +
                          " --out " + dir.file("out3"));
  CHECK(nods.code != 0);
  CHECK_THAT(nods.output, Catch::Contains("dataset folder not found"));
  const Result threads = run("run " + dir.file("p.yaml") + " --dataset " + dir.file("ds") +
                             " --out " + dir.file("out4") + " --quiet --threads 2");
  CHECK(threads.code == 0);
  CHECK_THAT(threads.output, Catch::Contains("3 frames (3 ok, 0 failed"));
  const Result bad_threads = run("run " + dir.file("p.yaml") + " --dataset " + dir.file("ds") +
                                 " --out " + dir.file("out5") + " --threads -1");
  CHECK(bad_threads.code != 0);
  CHECK_THAT(bad_threads.output, Catch::Contains("--threads must be 0 (one per core) or more"));
}

namespace {

int lineCount(const std::string& path) {
  std::ifstream in(path);
  int n = 0;
  for (std::string l; std::getline(in, l);) ++n;
  return n;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Starts `voxcap <args>` in the background and kills it with SIGKILL (no clean-up at all) once
// the run writing `run_dir` is well in: `lines` lines of its streaming joints.csv and a resume
// checkpoint written. Returns the frames it had done, read `settle` seconds after the kill.
int killWhenWellIn(const std::string& args, const std::string& run_dir, int lines,
                   const std::string& pid_file, double settle) {
  REQUIRE(std::system(("(" + std::string(VOXCAP_BIN) + " " + args +
                       " >/dev/null 2>&1 & echo $! > " + pid_file + ")")
                          .c_str()) == 0);
  const std::string partial = run_dir + "/joints.csv.partial";
  for (int i = 0; i < 600 && (lineCount(partial) < lines ||
                              !std::filesystem::exists(run_dir + "/.voxcap-checkpoint"));
       ++i)
    std::system("sleep 0.1");
  REQUIRE(std::system(("kill -9 $(cat " + pid_file + ")").c_str()) == 0);
  std::system(("sleep " + std::to_string(settle)).c_str());
  return lineCount(partial) - 1;
}

}  // namespace

TEST_CASE("a run killed with SIGKILL and resumed gives the same outputs as an uninterrupted run",
          "[cli][resume]") {
  test::TempDir dir;
  const std::string ds = dir.file("ds");
  REQUIRE(run("synth --motion builtin:combo --rig tri3 --frames 150 --quiet --out " + ds).code ==
          0);
  const std::string pipeline = test::sourceDir() + "/pipelines/track.yaml";
  const std::string common = "run " + pipeline + " --dataset " + ds + " --quiet --out ";
  REQUIRE(run(common + dir.file("whole")).code == 0);

  // A second run killed well into the sequence: 40 frames done and a checkpoint written (about a
  // second into the run).
  const std::string killed = dir.file("killed");
  const int done = killWhenWellIn(common + killed, killed, 40, dir.file("pid"), 0.3);
  INFO("frames done when killed: " << done);
  CHECK(done >= 39);
  CHECK(done < 150);
  CHECK_FALSE(std::filesystem::exists(killed + "/joints.csv"));  // never a half-written final file

  const Result resumed = run(common + killed + " --resume");
  CHECK(resumed.code == 0);
  CHECK_THAT(resumed.output, Catch::Contains("resuming"));
  for (const char* f : {"joints.csv", "poses.json", "poses.bvh", "poses.trc"}) {
    INFO(f);
    CHECK(slurp(dir.file("whole") + "/" + f) == slurp(killed + "/" + f));
  }
  // Resuming a finished run changes nothing; resuming with other options is refused.
  CHECK(run(common + killed + " --resume").code == 0);
  CHECK(slurp(dir.file("whole/joints.csv")) == slurp(killed + "/joints.csv"));
  const Result other = run(common + killed + " --resume --track.hierarchical.icp_iterations=5");
  CHECK(other.code != 0);
  CHECK_THAT(other.output, Catch::Contains("is from another run"));
}

TEST_CASE("own footage end to end: frames and a rig in, silhouettes out, poses tracked",
          "[cli][import]") {
  test::TempDir dir;
  const std::string d = dir.path();
  REQUIRE(run("synth --images --quiet --rig tri3 --frames 40 --out " + d + "/truth").code == 0);
  // What a user has: a rig.yaml and a folder of frames per camera, no masks.
  std::string videos;
  for (const char* cam : {"C1", "C2", "C3"})
    videos += std::string(" --video ") + cam + "=" + d + "/truth/" + cam + "/image --background " +
              cam + "=" + d + "/truth/" + cam + "/background.png";
  const Result imported =
      run("import video --quiet --rig " + d + "/truth/rig.yaml" + videos + " --out " + d + "/mine");
  INFO(imported.output);
  REQUIRE(imported.code == 0);
  CHECK_THAT(imported.output, Catch::Contains("40 frames x 3 cameras (0 camera frames missing)"));
  CHECK(std::filesystem::exists(d + "/mine/C2/silhouette/000039.png"));
  const Result tracked =
      run("run " + test::sourceDir() + "/pipelines/track.yaml --quiet --smooth 6 --dataset " + d +
          "/mine --out " + d + "/run");
  INFO(tracked.output);
  REQUIRE(tracked.code == 0);
  // --smooth writes the low-passed poses beside the raw ones, every frame of them.
  CHECK(readJointsCsv(d + "/run/joints_smooth.csv").size() ==
        readJointsCsv(d + "/run/joints.csv").size());
  const Result bad_cutoff = run("run " + test::sourceDir() + "/pipelines/track.yaml --quiet " +
                                "--smooth 45 --dataset " + d + "/mine --out " + d + "/run2");
  CHECK(bad_cutoff.code != 0);
  CHECK_THAT(bad_cutoff.output, Catch::Contains("cut-off 45 Hz"));
  CHECK_FALSE(std::filesystem::exists(d + "/run2/joints.csv"));
  const Result eval =
      run("eval --truth " + d + "/truth/joints.csv --estimate " + d + "/run/joints.csv");
  INFO(eval.output);
  REQUIRE(eval.code == 0);
  CHECK_THAT(eval.output, Catch::Contains("40 frames"));

  CHECK_THAT(run("import video --rig " + d + "/truth/rig.yaml --video C1 --out " + d + "/x").output,
             Catch::Contains("--video 'C1': expected CAMERA=VALUE"));
  CHECK_THAT(run("import video --rig " + d + "/truth/rig.yaml --video C1=" + d +
                 "/truth/C1/image --offset C5=2 --out " + d + "/x")
                 .output,
             Catch::Contains("--offset names camera 'C5', which has no --video"));
}

TEST_CASE("voxcap calibrate on a rendered session writes a rig that its check passes",
          "[cli][calib]") {
  test::TempDir dir;
  const std::string d = dir.path();
  REQUIRE(run("calibrate synth --rig tri3 --views 15 --square 0.15 --out " + d + "/session").code ==
          0);
  const Result cal =
      run("calibrate --images " + d + "/session --square 0.15 --out " + d + "/rig.yaml");
  INFO(cal.output);
  REQUIRE(cal.code == 0);
  CHECK_THAT(cal.output, Catch::Contains("RMS reprojection error") &&
                             Catch::Contains("C3: from the floor board"));
  CHECK(std::filesystem::exists(d + "/calibration/floor_axes_C1.png"));
  const Result check =
      run("calibrate check --rig " + d + "/rig.yaml --images " + d + "/session --square 0.15");
  INFO(check.output);
  CHECK(check.code == 0);
  // The rig of another setup does not pass.
  const Result other = run("calibrate check --rig " + d + "/session/true_rig.yaml --images " + d +
                           "/session --square 0.2");
  CHECK(other.code == 3);
  CHECK_THAT(other.output, Catch::Contains("has it moved"));
  CHECK_THAT(
      run("calibrate --images " + d + "/session --pattern 9by6 --out " + d + "/r.yaml").output,
      Catch::Contains("expected COLSxROWS"));
}

TEST_CASE("voxcap rig export then import gives back the rig; bad arguments are named",
          "[cli][rig_formats]") {
  test::TempDir dir;
  const std::string d = dir.path();
  const std::string preset = test::sourceDir() + "/calib/rigs/he4.yaml";
  const Result exported = run("rig export --to pose2sim " + preset + " --out " + d + "/Calib.toml");
  INFO(exported.output);
  REQUIRE(exported.code == 0);
  CHECK_THAT(exported.output, Catch::Contains("4 cameras as pose2sim"));
  const Result imported = run("rig import --from pose2sim " + d +
                              "/Calib.toml --fps 50 --volume "
                              "\"-1.5 -1.5 0 1.5 1.5 2.2\" --out " +
                              d + "/rig.yaml");
  INFO(imported.output);
  REQUIRE(imported.code == 0);
  const Rig a = readRig(preset), b = readRig(d + "/rig.yaml");
  CHECK(b.fps == 50);
  REQUIRE(b.volume);
  CHECK(b.volume->max.z() == 2.2);
  REQUIRE(b.cameras.size() == a.cameras.size());
  for (size_t c = 0; c < a.cameras.size(); ++c)
    for (const Eigen::Vector3d& x : {Eigen::Vector3d(0.3, -0.2, 1.1), Eigen::Vector3d(-1, 1, 0.1)})
      CHECK((*a.cameras[c].project(x) - *b.cameras[c].project(x)).norm() <= 1e-6);

  CHECK_THAT(run("rig import --from pose2sim " + d +
                 "/Calib.toml --fps 50 --volume \"1 2 3\" "
                 "--out " +
                 d + "/r.yaml")
                 .output,
             Catch::Contains("expected six numbers"));
  CHECK_THAT(
      run("rig import --from easy " + d + "/Calib.toml --fps 50 --out " + d + "/r.yaml").output,
      Catch::Contains("unknown calibration format 'easy'"));
  // EasyMocap's folder, which stores no image size: --image-size gives it.
  REQUIRE(run("rig export --to easymocap " + preset + " --out " + d + "/em").code == 0);
  const Result em = run("rig import --from easymocap " + d + "/em --fps 30 --image-size 656x490 " +
                        "--out " + d + "/em.yaml");
  INFO(em.output);
  REQUIRE(em.code == 0);
  CHECK(readRig(d + "/em.yaml").cameras[0].width == 656);
  CHECK_THAT(run("rig import --from easymocap " + d + "/em --fps 30 --image-size 656 --out " + d +
                 "/em2.yaml")
                 .output,
             Catch::Contains("expected WxH"));
  // A volume behind the cameras is caught when the written rig is read back.
  const Result behind = run("rig import --from pose2sim " + d +
                            "/Calib.toml --fps 50 --volume "
                            "\"20 20 0 21 21 1\" --out " +
                            d + "/r.yaml");
  CHECK(behind.code == 1);
  CHECK_THAT(behind.output, Catch::Contains("the capture volume is behind it"));
}

TEST_CASE("inputs that used to give an internal error get a named error", "[cli][bad-input]") {
  test::TempDir dir;
  const std::string ds = dir.file("ds");
  REQUIRE(run("synth --motion builtin:walk --rig tri3 --frames 2 --quiet --out " + ds).code == 0);
  const std::string pipeline = test::sourceDir() + "/pipelines/track.yaml";

  SECTION("a capture volume 5 km wide: the grid's size, before any allocation") {
    Rig rig = readRig(ds + "/rig.yaml");
    rig.volume = Box3d{Eigen::Vector3d(-2500, -2500, 0), Eigen::Vector3d(2500, 2500, 2.2)};
    writeRig(ds + "/rig.yaml", rig);
    // Under a 2 GB address-space limit: a refusal that allocated the grid first would fail.
    const Result limited = [&] {
      const std::string cmd = "bash -c 'ulimit -v 2000000; " + std::string(VOXCAP_BIN) + " run " +
                              pipeline + " --dataset " + ds + " --out " + dir.file("out") +
                              " --quiet' 2>&1";
      FILE* pipe = popen(cmd.c_str(), "r");
      std::string out;
      std::array<char, 4096> buf;
      while (size_t n = fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
      return Result{WEXITSTATUS(pclose(pipe)), out};
    }();
    CHECK(limited.code == 1);
    CHECK_THAT(limited.output,
               Catch::Contains("stage 'carve.sfs'") &&
                   Catch::Contains("5000.00 x 5000.00 x 2.20 m") &&
                   Catch::Contains("250000 x 250000 x 112") && Catch::Contains("cells, about") &&
                   Catch::Contains("TB") && Catch::Contains("shrink the rig's `volume`") &&
                   Catch::Contains("raise voxel_size") && !Catch::Contains("internal error"));
  }
  SECTION("a 5 km volume with no background plate: the estimate's hull is refused first") {
    const std::string img = dir.file("img");
    REQUIRE(run("synth --motion builtin:walk --rig tri3 --frames 2 --images --quiet --out " + img)
                .code == 0);
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(img))
      std::filesystem::remove(e.path() / "background.png", ec);
    Rig rig = readRig(img + "/rig.yaml");
    rig.volume = Box3d{Eigen::Vector3d(-2500, -2500, 0), Eigen::Vector3d(2500, 2500, 2.2)};
    writeRig(img + "/rig.yaml", rig);
    const Result r = run("run " + test::sourceDir() + "/pipelines/track_from_images.yaml" +
                         " --dataset " + img + " --out " + dir.file("out_img") + " --quiet");
    CHECK(r.code == 1);
    CHECK_THAT(r.output, Catch::Contains("stage 'silhouette.extract': the background estimate's "
                                         "hull") &&
                             Catch::Contains("125000 x 125000 x 56") &&
                             Catch::Contains("raise estimate_cell") &&
                             !Catch::Contains("internal error"));
  }
  SECTION("--out naming an existing file") {
    std::ofstream(dir.file("taken")) << "a file\n";
    const Result r =
        run("run " + pipeline + " --dataset " + ds + " --out " + dir.file("taken") + " --quiet");
    CHECK(r.code == 1);
    CHECK_THAT(r.output, Catch::Contains(dir.file("taken") + ": is a file, not a folder") &&
                             !Catch::Contains("internal error"));
    const Result below = run("run " + pipeline + " --dataset " + ds + " --out " +
                             dir.file("taken/run") + " --quiet");
    CHECK(below.code == 1);
    CHECK_THAT(below.output, Catch::Contains(dir.file("taken") + ": is a file, so"));
    const Result synth = run("synth --frames 1 --quiet --out " + dir.file("taken"));
    CHECK(synth.code == 1);
    CHECK_THAT(synth.output, Catch::Contains("is a file, not a folder"));
  }
  SECTION("a frame number too large for an int") {
    const Result r = run("run " + pipeline + " --dataset " + ds + " --out " + dir.file("out") +
                         " --frames 0:99999999999 --quiet");
    CHECK(r.code == 1);
    CHECK_THAT(r.output, Catch::Contains("frame number 99999999999 is too large"));
  }
  SECTION("voxcap validate refuses an option value that run refuses") {
    std::ofstream(dir.file("neg.yaml")) << "- type: silhouette.load\n- type: carve.sfs\n"
                                           "  voxel_size: -1\n";
    const Result file = run("validate " + dir.file("neg.yaml"));
    CHECK(file.code == 1);
    CHECK_THAT(file.output, Catch::Contains("neg.yaml:2") && Catch::Contains("'voxel_size'") &&
                                Catch::Contains("must be > 0 (got -1)"));
    const Result over = run("validate " + pipeline + " --carve.sfs.voxel_size=-1");
    CHECK(over.code == 1);
    CHECK_THAT(over.output, Catch::Contains("'voxel_size'"));
  }
}

TEST_CASE("voxcap batch runs three takes, records the broken one, and resumes after a kill",
          "[cli][batch]") {
  test::TempDir dir;
  for (const char* motion : {"walk", "jog"})
    REQUIRE(run("synth --motion builtin:" + std::string(motion) +
                " --rig tri3 --frames 150 --quiet --out " + dir.file(motion))
                .code == 0);
  std::filesystem::create_directories(dir.file("broken"));
  std::ofstream(dir.file("broken/rig.yaml")) << "cameras: [{{\n";
  std::ofstream(dir.file("m.yaml")) << "pipeline: " << test::sourceDir()
                                    << "/pipelines/track.yaml\n"
                                       "takes:\n  - dataset: walk\n  - dataset: broken\n"
                                       "  - dataset: jog\n    name: jog_start\n"
                                       "    frames: \"0:120\"\n";
  const std::string batch = "batch " + dir.file("m.yaml") + " --quiet --out ";
  const Result whole = run(batch + dir.file("whole") + " --jobs 2");
  CHECK(whole.code == 3);  // one take failed
  CHECK_THAT(whole.output, Catch::Contains("3 takes: 2 ok, 1 failed") &&
                               Catch::Contains("broken: failed: ") &&
                               Catch::Contains("broken/rig.yaml: not valid YAML"));
  const std::string csv = slurp(dir.file("whole/batch.csv"));
  CHECK_THAT(csv, Catch::Contains("\nwalk,ok,0,150,150,") &&
                      Catch::Contains("\nbroken,failed,1,") &&
                      Catch::Contains("\njog_start,ok,0,120,120,") &&
                      Catch::Contains("takes/walk/report.html"));
  CHECK_THAT(slurp(dir.file("whole/batch.html")), Catch::Contains("takes/jog_start/report.html"));

  // The same batch killed (SIGKILL, one take at a time) once the first take is well in.
  const std::string killed = dir.file("killed");
  const std::string partial = killed + "/takes/walk/joints.csv.partial";
  const int done = killWhenWellIn(batch + killed, killed + "/takes/walk", 60, dir.file("pid"), 0.5);
  INFO("frames of the first take done when killed: " << done);
  CHECK(done >= 59);
  CHECK(done < 150);
  // The take's run ended with the batch: no frame more after the kill.
  std::system("sleep 0.5");
  CHECK(lineCount(partial) - 1 == done);
  CHECK_THAT(slurp(killed + "/takes/walk/take.json"), Catch::Contains("\"state\": \"running\""));

  const Result resumed = run(batch + killed + " --resume --jobs 2");
  CHECK(resumed.code == 3);
  CHECK_THAT(resumed.output, Catch::Contains("3 takes: 2 ok, 1 failed"));
  CHECK_THAT(slurp(killed + "/takes/walk/log.txt"), Catch::Contains("resuming"));
  for (const char* take : {"walk", "jog_start"})
    for (const char* f : {"joints.csv", "poses.json", "poses.bvh", "eval/eval.json"}) {
      INFO(take << "/" << f);
      CHECK(slurp(dir.file("whole/takes/") + take + "/" + f) ==
            slurp(killed + "/takes/" + take + "/" + f));
    }
  // Resuming a finished batch runs nothing again.
  const std::string before = slurp(killed + "/takes/walk/take.json");
  CHECK(run(batch + killed + " --resume").code == 3);
  CHECK(slurp(killed + "/takes/walk/take.json") == before);
  // A manifest with a mistake is named before any take starts.
  std::ofstream(dir.file("typo.yaml")) << "takes:\n  - datset: walk\n";
  const Result bad = run("batch " + dir.file("typo.yaml") + " --out " + dir.file("typo_out"));
  CHECK(bad.code == 1);
  CHECK_THAT(bad.output, Catch::Contains("typo.yaml:2: unknown key 'datset'; valid keys: dataset"));
}
