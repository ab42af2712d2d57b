// voxcap: markerless motion capture from calibrated cameras. See README.md.

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <new>

#include "commands.h"
#include "voxcap/core/error.h"

int main(int argc, char** argv) {
  using namespace voxcap::cli;
  spdlog::set_default_logger(spdlog::stderr_color_st("voxcap"));
  spdlog::set_pattern("[%l] %v");

  CLI::App app{"voxcap: markerless human motion capture from several calibrated cameras"};
  app.require_subcommand(1);

  RunArgs run_args;
  CLI::App* run = app.add_subcommand("run", "run a pipeline over a dataset");
  run->add_option("pipeline", run_args.pipeline, "pipeline file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("--dataset", run_args.dataset,
                  "dataset folder (../shared/spec/dataset-format.md)")
      ->required();
  run->add_option("--out", run_args.out, "output folder")->required();
  run->add_option("--frames", run_args.frames, "frame range A:B (B exclusive)");
  run->add_flag("--quiet", run_args.quiet, "no progress line");
  run->add_option("--smooth", run_args.smooth,
                  "also write joints_smooth.csv, the poses low-passed at this cut-off (Hz; "
                  "voxcap smooth)");
  run->add_flag("--smooth-online", run_args.smooth_online,
                "with --smooth: causal, each frame from the frames before it (it lags)");
  run->add_option("--threads", run_args.threads,
                  "threads for the fit's hypotheses and the subject model's probes (0: one per "
                  "core); the poses are the same on any number")
      ->capture_default_str();
  run->add_flag("--resume", run_args.resume,
                "continue an interrupted run in --out from its last complete frame");
  run->add_flag(
      "--overlays", run_args.overlays,
      "every frame's overlay as PNG, and a video per camera (default: a few, for the report)");
  run->allow_extras();
  run->footer(
      "Options of any stage can be overridden as --<stage>.<option>=<value>, e.g. "
      "--carve.sfs.voxel_size=0.01");

  CLI::App* stages = app.add_subcommand("stages", "list every stage with its options");

  std::string validate_path;
  CLI::App* validate = app.add_subcommand("validate", "check a pipeline file without running it");
  validate->add_option("pipeline", validate_path, "pipeline file (YAML)")->required();
  validate->allow_extras();

  MasksArgs masks_args;
  CLI::App* masks = app.add_subcommand(
      "masks",
      "score extracted silhouettes against a dataset's true masks (IoU, missed, false "
      "positive)");
  masks->add_option("--truth", masks_args.truth, "dataset folder holding the true silhouettes")
      ->required();
  masks
      ->add_option("--estimate", masks_args.estimate,
                   "folder of extracted masks as silhouette.extract dumps them "
                   "(<out>/dumps/silhouette.extract of a run with dump: true)")
      ->required();
  masks->add_option("--out", masks_args.out, "per-mask scores CSV to write");

  EvalArgs eval_args;
  CLI::App* eval =
      app.add_subcommand("eval", "joint error (paper Eq. 7) of an estimate against the truth");
  eval->add_option("--truth", eval_args.truth, "ground-truth joints.csv")->required();
  eval->add_option("--estimate", eval_args.estimate, "estimated joints.csv")->required();
  eval->add_option("--out", eval_args.out, "folder for eval.json, per_frame.csv and plots");

  SmoothArgs smooth_args;
  CLI::App* smooth = app.add_subcommand(
      "smooth", "low-pass a joints.csv (Butterworth, zero-phase offline or causal online)");
  smooth->add_option("--in", smooth_args.in, "joints.csv to smooth")->required();
  smooth->add_option("--out", smooth_args.out, "joints.csv to write")->required();
  smooth->add_option("--cutoff", smooth_args.cutoff, "cut-off frequency, Hz")
      ->capture_default_str();
  smooth->add_option("--fps", smooth_args.fps, "the motion's frame rate")->capture_default_str();
  smooth->add_flag("--online", smooth_args.online,
                   "causal: each frame from the frames before it only (live use; it lags)");

  OffsetsArgs offsets_args;
  CLI::App* offsets = app.add_subcommand(
      "offsets", "learn the pose.joint_offsets step that carries tracked joints onto true ones");
  offsets->add_option("--truth", offsets_args.truth, "true joints.csv files")->required();
  offsets
      ->add_option("--estimate", offsets_args.estimate,
                   "tracked joints.csv files, one per --truth, in the same order")
      ->required();
  offsets->add_option("--out", offsets_args.out, "write the step here (default: print it)");
  offsets->add_option(
      "--regressor", offsets_args.regressor,
      "instead, learn the offsets that follow the pose (pose.joint_offsets.regressor) "
      "from estimates that carry the fixed ones, and write their CSV here");
  offsets
      ->add_option("--ridge", offsets_args.ridge,
                   "with --regressor: the ridge weight per frame on the pose's features")
      ->capture_default_str();
  offsets
      ->add_option("--joints", offsets_args.joints,
                   "with --regressor: the joints it moves (default: all)")
      ->delimiter(',');
  offsets->add_option("--groups", offsets_args.groups,
                      "with --regressor: a label per --truth file (its clip); each file is also "
                      "scored with a regressor learned on the other labels' files only");

  ArmPriorArgs arm_prior_args;
  CLI::App* arm_prior = app.add_subcommand(
      "arm-prior", "build the tracker's arm pose prior (track.hierarchical.arm_prior) from poses");
  arm_prior->add_option("--joints", arm_prior_args.joints, "joints.csv files of real motion")
      ->required();
  arm_prior->add_option("--out", arm_prior_args.out, "the prior's CSV to write")->required();
  arm_prior
      ->add_option("--spacing", arm_prior_args.spacing,
                   "keep no two arm poses closer than this (two unit directions' distance)")
      ->capture_default_str();

  SynthArgs synth_args;
  CLI::App* synth = app.add_subcommand(
      "synth", "generate a synthetic multi-view dataset with exact ground truth");
  synth
      ->add_option("--motion", synth_args.motion,
                   "builtin:<walk|jog|balance|gestures|combo> or a .bvh file")
      ->capture_default_str();
  synth
      ->add_option(
          "--body", synth_args.body,
          "procedural[:height=H,build=B] or makehuman[:gender=G,weight=W,muscle=M,height=H]")
      ->capture_default_str();
  synth->add_option("--rig", synth_args.rig, "he4, ring8, tri3 or a rig.yaml")
      ->capture_default_str();
  synth->add_option("--noise", synth_args.noise, "clean, noisy or hard")->capture_default_str();
  synth->add_option("--frames", synth_args.frames, "frames to write (0: a whole BVH clip)")
      ->capture_default_str();
  synth->add_option("--seed", synth_args.seed, "random seed for noise and textures")
      ->capture_default_str();
  synth->add_option("--fps", synth_args.fps, "frame rate (default: the rig's, 60 for presets)");
  synth->add_flag("--images", synth_args.images, "also write colour frames and background.png");
  synth
      ->add_option("--scene", synth_args.scene,
                   "the colour frames' look: plain, or room[:skin=0..1,clothes=any|dark|wall|"
                   "bright,shadow=0|1,noise=N,drift=D] (a textured room, a lamp's soft shadow, "
                   "white balance, exposure drift, sensor noise)")
      ->capture_default_str();
  synth
      ->add_option("--image-format", synth_args.image_format,
                   "png (lossless) or jpg (quality 95, as cameras and video deliver them) for the "
                   "colour frames")
      ->capture_default_str();
  synth->add_option("--body-assets", synth_args.body_assets,
                    "MakeHuman asset folder (default ../shared/data/body)");
  synth->add_option("--out", synth_args.out, "dataset folder to write")->required();
  synth->add_flag("--quiet", synth_args.quiet, "no progress line");

  ImportArgs import_args;
  CLI::App* import = app.add_subcommand(
      "import", "turn recordings into a dataset (colour frames, silhouettes, rig.yaml)");
  import->require_subcommand(1);
  auto common = [&](CLI::App* c) {
    c->add_option("--out", import_args.out, "dataset folder to write")->required();
    c->add_option("--frames", import_args.frames,
                  "frame range A:B of the synchronised sequence (B exclusive)");
    c->add_option("--image-format", import_args.image_format, "png or jpg for the colour frames")
        ->capture_default_str();
    c->add_option("--silhouettes", import_args.silhouettes, "static, mog2, knn or none")
        ->capture_default_str();
    c->add_option("--threshold", import_args.threshold, "colour distance for the static model")
        ->capture_default_str();
    c->add_flag("--quiet", import_args.quiet, "no progress line");
  };
  CLI::App* import_video =
      import->add_subcommand("video", "a rig.yaml and a video file or image folder per camera");
  import_video->add_option("--rig", import_args.rig, "rig.yaml of the cameras")
      ->required()
      ->check(CLI::ExistingFile);
  import_video->add_option("--video", import_args.videos, "CAMERA=FILE_OR_FOLDER, once per camera")
      ->required();
  import_video->add_option("--offset", import_args.offsets,
                           "CAMERA=N: the camera's frame N is sequence frame 0");
  import_video->add_option("--background", import_args.backgrounds,
                           "CAMERA=IMAGE_VIDEO_OR_FOLDER of the empty scene");
  common(import_video);
  CLI::App* import_he =
      import->add_subcommand("humaneva", "a HumanEva-I/II subject folder (.cal, .ofs, videos)");
  import_he
      ->add_option("--subject-dir", import_args.subject_dir,
                   "e.g. .../S2, with Calibration_Data, Sync_Data, Image_Data")
      ->required();
  import_he->add_option("--sequence", import_args.sequence, "e.g. Combo_1")->required();
  import_he
      ->add_option("--cameras", import_args.cameras,
                   "cameras to import (default: all with calibration, sync and video)")
      ->delimiter(',');
  import_he->add_option("--background-sequence", import_args.background_sequence,
                        "empty-scene sequence (default: Background_1 where present)");
  import_he
      ->add_option("--first-image-index", import_args.first_image_index,
                   "the .ofs number of a video's first frame")
      ->capture_default_str();
  common(import_he);

  RigArgs rig_args;
  CLI::App* rig = app.add_subcommand(
      "rig", "convert calibrations: other tools' files to rig.yaml (import) and back (export)");
  rig->require_subcommand(1);
  CLI::App* rig_import = rig->add_subcommand("import", "another tool's calibration to rig.yaml");
  rig_import
      ->add_option(
          "--from", rig_args.format,
          "pose2sim (Calib.toml), easymocap (a folder with intri.yml, extri.yml) or opencv (a "
          "folder of <camera>.yml)")
      ->required();
  rig_import->add_option("path", rig_args.in, "the calibration file or folder")->required();
  rig_import->add_option("--out", rig_args.out, "rig.yaml to write")->required();
  rig_import->add_option("--fps", rig_args.fps, "the recordings' frame rate")->required();
  rig_import->add_option("--volume", rig_args.volume,
                         "capture volume to carve, \"xmin ymin zmin xmax ymax zmax\" (metres; "
                         "default: what every camera sees)");
  rig_import->add_option("--image-size", rig_args.image_size,
                         "WxH of every camera's images (for formats that store none)");
  CLI::App* rig_export = rig->add_subcommand("export", "rig.yaml to another tool's calibration");
  rig_export->add_option("--to", rig_args.format, "pose2sim, easymocap, opencv or humaneva")
      ->required();
  rig_export->add_option("rig", rig_args.in, "rig.yaml to convert")->required();
  rig_export->add_option("--out", rig_args.out, "file (pose2sim) or folder to write")->required();

  BatchArgs batch_args;
  CLI::App* batch = app.add_subcommand(
      "batch", "run many takes from a manifest, one process each (docs/cluster.md)");
  batch
      ->add_option("manifest", batch_args.manifest,
                   "YAML or CSV list of takes: dataset, and optional name, pipeline, overrides, "
                   "frames (batch/manifest.h)")
      ->required();
  batch->add_option("--out", batch_args.out, "folder for takes/<name>/, batch.csv and batch.html");
  batch->add_option("--jobs", batch_args.jobs, "takes run at once")->capture_default_str();
  batch->add_flag("--resume", batch_args.resume,
                  "skip finished takes and continue the interrupted ones");
  batch->add_option("--take", batch_args.takes,
                    "run only take I (from 0; repeatable), e.g. $SLURM_ARRAY_TASK_ID; writes no "
                    "summary");
  batch->add_flag("--summary", batch_args.summary_only,
                  "only write batch.csv and batch.html from the takes' folders");
  batch->add_flag("--list", batch_args.list, "print the takes (index, name, dataset) and exit");
  batch->add_flag("--quiet", batch_args.quiet, "no progress");

  CalibrateArgs cal_args;
  auto board = [&](CLI::App* c) {
    c->add_option("--board", cal_args.board, "chessboard or charuco")->capture_default_str();
    c->add_option(
         "--pattern", cal_args.pattern,
         "chessboard: inner corners COLSxROWS (a 10x7-square board is 9x6); charuco: squares")
        ->capture_default_str();
    c->add_option("--square", cal_args.square, "side of one square, metres")->capture_default_str();
    c->add_option("--marker", cal_args.marker,
                  "charuco: side of one marker, metres (default 0.75 x square)");
    c->add_option("--dictionary", cal_args.dictionary, "charuco: OpenCV ArUco dictionary")
        ->capture_default_str();
  };
  CLI::App* calibrate = app.add_subcommand(
      "calibrate", "calibrate a rig from chessboard images (Zhang's method) and write rig.yaml");
  calibrate->add_option(
      "--images", cal_args.images,
      "session folder: intrinsics/<camera>/*.png, floor/<camera>.png, views/<name>/<camera>.png");
  calibrate->add_option("--out", cal_args.out, "rig.yaml to write");
  calibrate->add_option("--intrinsics", cal_args.intrinsics,
                        "rig.yaml whose cameras' K and distortion to keep");
  calibrate->add_option("--fps", cal_args.fps, "frame rate to write into rig.yaml")
      ->capture_default_str();
  calibrate->add_flag("--free-k3", cal_args.free_k3, "estimate the sixth-order radial term k3 too");
  board(calibrate);
  calibrate->footer(
      "Sub-commands: `check` (reprojection report of a rig against board images), `synth` (a "
      "rendered session to try it on), `board` (the board as a PNG to print).");
  CLI::App* cal_check = calibrate->add_subcommand(
      "check", "reprojection report of a rig against board images; exit 3 when a camera is off");
  cal_check->add_option("--rig", cal_args.rig, "rig.yaml to check")
      ->required()
      ->check(CLI::ExistingFile);
  cal_check->add_option("--images", cal_args.images, "session folder with floor/ and views/")
      ->required();
  cal_check->add_option("--tolerance", cal_args.tolerance, "largest RMS error (px) that passes")
      ->capture_default_str();
  board(cal_check);
  CLI::App* cal_synth = calibrate->add_subcommand(
      "synth", "render a calibration session from a known rig (to try voxcap calibrate)");
  cal_synth->add_option("--rig", cal_args.rig, "he4, ring8, tri3 or a rig.yaml (default he4)");
  cal_synth->add_option("--out", cal_args.out, "session folder to write")->required();
  cal_synth->add_option("--views", cal_args.views, "intrinsics views per camera")
      ->capture_default_str();
  cal_synth->add_option("--seed", cal_args.seed, "random seed of the board poses")
      ->capture_default_str();
  board(cal_synth);
  CLI::App* cal_board = calibrate->add_subcommand("board", "write the board as a PNG to print");
  cal_board->add_option("--out", cal_args.out, "PNG to write")->required();
  board(cal_board);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (*run) {
      run_args.overrides = run->remaining();
      return runCommand(run_args);
    }
    if (*stages) return stagesCommand();
    if (*validate) return validateCommand(validate_path, validate->remaining());
    if (*eval) return evalCommand(eval_args);
    if (*masks) return masksCommand(masks_args);
    if (*smooth) return smoothCommand(smooth_args);
    if (*offsets) return offsetsCommand(offsets_args);
    if (*arm_prior) return armPriorCommand(arm_prior_args);
    if (*synth) return synthCommand(synth_args);
    if (*import_video) return importVideoCommand(import_args);
    if (*cal_check) return calibrateCheckCommand(cal_args);
    if (*cal_synth) return calibrateSynthCommand(cal_args);
    if (*cal_board) return calibrateBoardCommand(cal_args);
    if (*calibrate) return calibrateCommand(cal_args);
    if (*import_he) return importHumanEvaCommand(import_args);
    if (*rig_import) return rigImportCommand(rig_args);
    if (*rig_export) return rigExportCommand(rig_args);
    if (*batch) return batchCommand(batch_args);
  } catch (const voxcap::Error& e) {
    std::fprintf(stderr, "voxcap: error: %s\n", e.what());
    return 1;
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the user gave that the system refused: say which, without "internal".
    std::fprintf(stderr, "voxcap: error: %s: %s\n",
                 e.path1().empty() ? "a file" : e.path1().string().c_str(),
                 e.code().message().c_str());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr,
                 "voxcap: error: out of memory (a finer voxel_size or a larger capture volume "
                 "than this machine holds?)\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "voxcap: internal error: %s\n", e.what());
    return 2;
  }
  return 0;
}
