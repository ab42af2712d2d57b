#include <catch2/catch.hpp>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <string>

#include "builtin_stages.h"
#include "scene.h"
#include "voxcap/core/error.h"
#include "voxcap/fitting/arm_prior.h"
#include "voxcap/pipeline/pipeline.h"

using namespace voxcap;

namespace {

// A stage of each shape, registered only in this test.
class CloudFromMasks : public Stage {
 public:
  PayloadType inputType() const override { return PayloadType::SilhouetteSet; }
  PayloadType outputType() const override { return PayloadType::Cloud; }

 protected:
  void declareOptions(Options& o) override { o.add("voxel_size", "edge", &size_, 0.02); }
  void checkOptions() const override { requirePositive("voxel_size", size_); }
  Payload run(const Payload& in, FrameContext&) override { return CloudPayload{}; }
  double size_ = 0;
};

// A cloud straight from the frame's files: a pipeline with no silhouette stage.
class CloudFromFiles : public Stage {
 public:
  PayloadType inputType() const override { return PayloadType::FrameSet; }
  PayloadType outputType() const override { return PayloadType::Cloud; }

 protected:
  Payload run(const Payload& in, FrameContext&) override { return CloudPayload{}; }
};

StageRegistry testRegistry() {
  StageRegistry r;
  for (const char* builtin : {"silhouette.load", "init.silhouette", "track.hierarchical"})
    r.add(builtin, "", [builtin] { return builtinStages().create(builtin); });
  r.add<CloudFromMasks>("test.cloud", "masks to cloud");
  r.add<CloudFromFiles>("test.pcd", "files to cloud");
  return r;
}

std::string errorOf(const std::string& text, const std::vector<Override>& o = {}) {
  try {
    Pipeline::parse(text, "p.yaml", testRegistry(), o);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a good pipeline loads with its options and dump flags", "[pipeline]") {
  Pipeline p = Pipeline::parse(
      "- type: silhouette.load\n- type: test.cloud\n  voxel_size: 0.01\n  dump: true\n", "p.yaml",
      testRegistry());
  REQUIRE(p.steps().size() == 2);
  CHECK(p.outputType() == PayloadType::Cloud);
  CHECK_FALSE(p.steps()[0].dump);
  CHECK(p.steps()[1].dump);
  CHECK(p.steps()[1].line == 2);
  CHECK_THAT(p.describe(), Catch::Contains("test.cloud voxel_size=0.01 dump=true"));
}

TEST_CASE("adjacent stages whose types do not match are refused at load", "[pipeline]") {
  CHECK_THAT(errorOf("- type: test.cloud\n"),
             Catch::Contains("p.yaml:1: stage 'test.cloud' takes a silhouette set but the dataset "
                             "reader gives a frame set"));
  CHECK_THAT(
      errorOf("- type: silhouette.load\n- type: test.cloud\n- type: test.cloud\n"),
      Catch::Contains("p.yaml:3") && Catch::Contains("stage 'test.cloud' gives a labelled cloud"));
}

TEST_CASE("a stage whose declared reads no earlier stage gives is refused at load, naming it",
          "[pipeline]") {
  // init.silhouette takes a cloud and reads the silhouettes behind it; track.hierarchical reads
  // both.
  CHECK(errorOf("- type: silhouette.load\n- type: test.cloud\n- type: init.silhouette\n- type: "
                "track.hierarchical\n")
            .empty());
  const std::string e =
      errorOf("- type: test.pcd\n- type: init.silhouette\n- type: track.hierarchical\n");
  CHECK_THAT(
      e, Catch::Contains("p.yaml:2: stage 'init.silhouette' reads the frame's silhouette set") &&
             Catch::Contains("silhouette.load"));
  const auto init = builtinStages().create("init.silhouette");
  CHECK(init->reads() == std::vector<PayloadType>{PayloadType::SilhouetteSet});
  const auto track = builtinStages().create("track.hierarchical");
  CHECK(track->reads() == std::vector<PayloadType>{PayloadType::Cloud, PayloadType::SilhouetteSet});
}

TEST_CASE("unknown stages and options are named with what is valid", "[pipeline]") {
  CHECK_THAT(errorOf("- type: carve.nope\n"),
             Catch::Contains("p.yaml:1: unknown stage 'carve.nope'; known stages: silhouette.load, "
                             "init.silhouette, track.hierarchical, test.cloud, test.pcd"));
  CHECK_THAT(errorOf("- type: silhouette.load\n- type: test.cloud\n  voxelsize: 1\n"),
             Catch::Contains("p.yaml:2") && Catch::Contains("unknown option 'voxelsize'") &&
                 Catch::Contains("valid options: voxel_size, dump"));
  CHECK_THAT(errorOf("- type: silhouette.load\n  threshold: high\n"),
             Catch::Contains("must be an integer, got 'high'"));
  CHECK_THAT(errorOf("- voxel_size: 1\n"), Catch::Contains("stage has no 'type'"));
}

TEST_CASE("empty, non-YAML and non-list files are refused", "[pipeline]") {
  CHECK_THAT(errorOf(""), Catch::Contains("empty pipeline"));
  CHECK_THAT(errorOf("- type: [unclosed\n"), Catch::Contains("not valid YAML"));
  CHECK_THAT(errorOf("type: silhouette.load\n"),
             Catch::Contains("a pipeline is a YAML list of stages"));
  CHECK_THROWS_WITH(Pipeline::load("/nonexistent/p.yaml", testRegistry()),
                    Catch::Contains("/nonexistent/p.yaml"));
}

TEST_CASE("overrides parse as --<stage>.<option>=value and apply", "[pipeline]") {
  const Override o = parseOverride("--carve.sfs.voxel_size=0.01");
  CHECK(o.stage == "carve.sfs");
  CHECK(o.option == "voxel_size");
  CHECK(o.value == "0.01");
  CHECK(parseOverride("--a.b=").value.empty());
  CHECK_THROWS_WITH(parseOverride("--voxel_size=1"), Catch::Contains("--<stage>.<option>=<value>"));
  CHECK_THROWS(parseOverride("--carve.sfs.voxel_size"));

  Pipeline p = Pipeline::parse(
      "- type: silhouette.load\n- type: test.cloud\n", "p.yaml", testRegistry(),
      {parseOverride("--test.cloud.voxel_size=0.005"), parseOverride("--test.cloud.dump=true")});
  CHECK(p.steps()[1].stage->options().list()[0].value == "0.005");
  CHECK(p.steps()[1].dump);
  CHECK_THAT(errorOf("- type: silhouette.load\n", {parseOverride("--test.cloud.voxel_size=1")}),
             Catch::Contains("no stage 'test.cloud' in p.yaml"));
  CHECK_THAT(errorOf("- type: silhouette.load\n- type: test.cloud\n",
                     {parseOverride("--test.cloud.size=1")}),
             Catch::Contains("has no option 'size'"));
}

TEST_CASE("out-of-range option values are refused when the pipeline is read, naming the stage",
          "[pipeline]") {
  // At parse time, so that `voxcap validate` refuses what `voxcap run` would.
  CHECK_THROWS_WITH(
      Pipeline::parse("- type: silhouette.load\n- type: test.cloud\n  voxel_size: 0\n", "p.yaml",
                      testRegistry()),
      Catch::Contains("p.yaml:2: stage 'test.cloud': option 'voxel_size' must be > 0 (got 0)"));
  CHECK_THROWS_WITH(Pipeline::parse("- type: silhouette.load\n- type: test.cloud\n", "p.yaml",
                                    testRegistry(), {parseOverride("--test.cloud.voxel_size=-1")}),
                    Catch::Contains("p.yaml:2: stage 'test.cloud': option 'voxel_size' must be > 0 "
                                    "(got -1)"));
}

TEST_CASE(
    "the built-in stages refuse a zero voxel size, a negative radius and an unknown limb "
    "estimator, naming each",
    "[pipeline]") {
  const std::string path = test::sourceDir() + "/pipelines/track.yaml";
  CHECK_THROWS_WITH(
      Pipeline::load(path, builtinStages(), {parseOverride("--carve.sfs.voxel_size=0")}),
      Catch::Contains("track.yaml") && Catch::Contains("carve.sfs") &&
          Catch::Contains("voxel_size"));
  CHECK_THROWS_WITH(Pipeline::load(path, builtinStages(),
                                   {parseOverride("--track.hierarchical.head_search=-0.1")}),
                    Catch::Contains("track.hierarchical") && Catch::Contains("head_search") &&
                        Catch::Contains("> 0"));
  CHECK_THROWS_WITH(Pipeline::load(path, builtinStages(),
                                   {parseOverride("--track.hierarchical.limb_estimator=gauss")}),
                    Catch::Contains("limb_estimator") && Catch::Contains("svd or lm") &&
                        Catch::Contains("gauss"));
  // A negative weight would make the fit's cost rows NaN.
  CHECK_THROWS_WITH(Pipeline::load(path, builtinStages(),
                                   {parseOverride("--track.hierarchical.voxel_weight=-0.3")}),
                    Catch::Contains("track.hierarchical") && Catch::Contains("voxel_weight"));
}

TEST_CASE("the tracker's arm prior is read relative to the pipeline's folder, a bad one named",
          "[pipeline]") {
  const test::TempDir dir("arm_prior_option");
  std::ofstream(dir.file("arms.csv"))
      << "upper_left,upper_forward,upper_up,fore_left,fore_forward,fore_up\n0,0,-1,0,0,-1\n";
  std::ofstream(dir.file("bad.csv")) << "upper_left,upper_forward\n";
  StageContext context;
  context.rig = test::ringRig(4, 3.5, 2.0, 160, 120);
  auto stageWith = [&](const std::string& prior) {
    auto stage = builtinStages().create("track.hierarchical");
    stage->options().set("arm_prior", prior);
    return stage;
  };
  context.pipeline_dir = dir.path();
  CHECK_NOTHROW(stageWith("arms.csv")->initialize(context));
  CHECK_THROWS_WITH(stageWith("bad.csv")->initialize(context),
                    Catch::Contains("arm_prior") && Catch::Contains(dir.file("bad.csv")) &&
                        Catch::Contains("header"));
  // From another folder the same relative name is not found, and the message says where it looked.
  context.pipeline_dir = dir.path() + "/elsewhere";
  CHECK_THROWS_WITH(stageWith("arms.csv")->initialize(context),
                    Catch::Contains("arm_prior") && Catch::Contains("elsewhere/arms.csv") &&
                        Catch::Contains("cannot open"));
  // The shipped pipelines name theirs relative to pipelines/: found from any working folder.
  const Pipeline shipped =
      Pipeline::load(test::sourceDir() + "/pipelines/track.yaml", builtinStages());
  CHECK(shipped.describe().find("arm_prior=arm_poses.csv") != std::string::npos);
  CHECK_NOTHROW(ArmPosePrior::read(test::sourceDir() + "/pipelines/arm_poses.csv"));
}

TEST_CASE("the shipped pipelines validate against the built-in stages", "[pipeline]") {
  const std::string src = test::sourceDir();
  for (const char* name :
       {"silhouettes.yaml", "carve.yaml", "track.yaml", "paper.yaml", "init_only.yaml",
        "silhouettes_from_images.yaml", "track_from_images.yaml"}) {
    const std::string path = src + "/pipelines/" + name;
    INFO(path);
    CHECK_NOTHROW(Pipeline::load(path, builtinStages()));
  }
}

TEST_CASE("the pipeline from colour frames tracks as the default pipeline does", "[pipeline]") {
  // Only the silhouettes' source differs: every later stage is the default pipeline's, with its
  // options, so that a change to the default reaches recordings without masks too.
  const std::string src = test::sourceDir();
  const YAML::Node masks = YAML::LoadFile(src + "/pipelines/track.yaml");
  const YAML::Node images = YAML::LoadFile(src + "/pipelines/track_from_images.yaml");
  REQUIRE(masks.size() == images.size());
  CHECK(masks[0]["type"].as<std::string>() == "silhouette.load");
  CHECK(images[0]["type"].as<std::string>() == "silhouette.extract");
  for (std::size_t i = 1; i < masks.size(); ++i) {
    INFO("stage " << i << ": " << masks[i]["type"].as<std::string>());
    CHECK(YAML::Dump(images[i]) == YAML::Dump(masks[i]));
  }
}
