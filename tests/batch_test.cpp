// modules/batch without processes: the manifest reader's takes and errors, the take records and
// the summary they make. tests/cli_test.cpp runs `voxcap batch` itself.

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "scene.h"
#include "voxcap/batch/batch_runner.h"
#include "voxcap/batch/batch_summary.h"
#include "voxcap/batch/manifest.h"
#include "voxcap/core/error.h"

using namespace voxcap;
namespace fs = std::filesystem;

TEST_CASE("a YAML manifest gives takes with defaults, resolved paths and unique names", "[batch]") {
  const Manifest m = parseManifest(R"(pipeline: pipelines/track.yaml
overrides: [--carve.sfs.voxel_size=0.03]
takes:
  - dataset: s01/walk
  - dataset: s02/walk/
    overrides: [--track.hierarchical.icp_iterations=5]
    frames: "10:20"
  - dataset: /abs/jog
    name: fast
    pipeline: /other/paper.yaml
  - s03/walk
)",
                                   "m.yaml", "/data");
  REQUIRE(m.takes.size() == 4);
  CHECK(m.takes[0].dataset == "/data/s01/walk");
  CHECK(m.takes[0].pipeline == "/data/pipelines/track.yaml");
  CHECK(m.takes[0].name == "walk");
  CHECK(m.takes[0].overrides == std::vector<std::string>{"--carve.sfs.voxel_size=0.03"});
  CHECK(m.takes[1].name == "walk-2");  // same folder name: made unique
  CHECK(m.takes[1].frames == "10:20");
  CHECK(m.takes[1].overrides == std::vector<std::string>{"--carve.sfs.voxel_size=0.03",
                                                         "--track.hierarchical.icp_iterations=5"});
  CHECK(m.takes[2].name == "fast");
  CHECK(m.takes[2].dataset == "/abs/jog");
  CHECK(m.takes[2].pipeline == "/other/paper.yaml");
  CHECK(m.takes[3].name == "walk-3");
  CHECK(m.takes[3].line == 11);
  // The command each take runs.
  const std::vector<std::string> args = takeArguments(m.takes[1], "/out", true);
  CHECK(args == std::vector<std::string>{
                    "run", "/data/pipelines/track.yaml", "--dataset", "/data/s02/walk/", "--out",
                    "/out/takes/walk-2", "--quiet", "--frames", "10:20", "--resume",
                    "--carve.sfs.voxel_size=0.03", "--track.hierarchical.icp_iterations=5"});
}

TEST_CASE("a CSV manifest reads its columns in any order, with quoted cells", "[batch]") {
  const Manifest m = parseManifest(
      "# takes of session 1\n"
      "name,dataset,overrides,pipeline\n"
      "a,s01/walk,--carve.sfs.voxel_size=0.03 --track.hierarchical.icp_iterations=5,p.yaml\n"
      "b,\"s01/jog, take 2\",,p.yaml\n",
      "m.csv", "/d");
  REQUIRE(m.takes.size() == 2);
  CHECK(m.takes[0].name == "a");
  CHECK(m.takes[0].pipeline == "/d/p.yaml");
  CHECK(m.takes[0].overrides.size() == 2);
  CHECK(m.takes[0].line == 3);
  CHECK(m.takes[1].dataset == "/d/s01/jog, take 2");
  CHECK(m.takes[1].overrides.empty());
}

TEST_CASE("a bad manifest is refused with the file, line and what is wrong", "[batch]") {
  auto error = [](const std::string& text, const std::string& name = "m.yaml") {
    try {
      parseManifest(text, name, "/d");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  CHECK_THAT(error("takes:\n  - dataset: a\n    pipline: p.yaml\n"),
             Catch::Contains("m.yaml:2: unknown key 'pipline'; valid keys: dataset, name, "
                             "pipeline, overrides, frames"));
  CHECK_THAT(error("pipelines: p.yaml\ntakes: [a]\n"),
             Catch::Contains("m.yaml:1: unknown key 'pipelines'; valid keys: pipeline, "
                             "overrides, takes"));
  CHECK_THAT(error("takes:\n  - dataset: a\n"), Catch::Contains("m.yaml:2: the take has no "
                                                                "pipeline"));
  CHECK_THAT(error("pipeline: p.yaml\ntakes:\n  - name: x\n"),
             Catch::Contains("m.yaml:3: the take has no dataset"));
  CHECK_THAT(error("pipeline: p.yaml\ntakes:\n  - {dataset: a, name: x}\n  - {dataset: b, name: "
                   "x}\n"),
             Catch::Contains("m.yaml:4: take name 'x' is used twice"));
  CHECK_THAT(error("pipeline: p.yaml\ntakes:\n  - {dataset: a, name: ../up}\n"),
             Catch::Contains("is not a folder name"));
  CHECK_THAT(error("pipeline: p.yaml\ntakes:\n  - {dataset: a, frames: 9-3}\n"),
             Catch::Contains("m.yaml:3: --frames '9-3'"));
  CHECK_THAT(error("pipeline: p.yaml\ntakes:\n  - {dataset: a, overrides: [voxel_size=2]}\n"),
             Catch::Contains("m.yaml:3:"));
  CHECK_THAT(error("pipeline: p.yaml\ntakes: []\n"), Catch::Contains("lists no takes"));
  CHECK_THAT(error("pipeline: p.yaml\n"), Catch::Contains("has no `takes` list"));
  CHECK_THAT(error("takes: [a\n"), Catch::Contains("not valid YAML"));
  CHECK_THAT(error("pipeline,name\np.yaml,x\n", "m.csv"),
             Catch::Contains("m.csv:1: the header has no `dataset` column"));
  CHECK_THAT(error("dataset,size\na,3\n", "m.csv"),
             Catch::Contains("m.csv:1: unknown column 'size'; valid columns: dataset"));
  CHECK_THAT(error("dataset,pipeline\na,p.yaml,extra\n", "m.csv"),
             Catch::Contains("m.csv:2: 3 cells under a header of 2"));
  CHECK_THROWS_WITH(readManifest("/nonexistent/m.yaml"),
                    Catch::Contains("/nonexistent/m.yaml: manifest not found"));
}

TEST_CASE("the summary reads each take's state and run outputs into batch.csv and batch.html",
          "[batch]") {
  test::TempDir dir;
  const Manifest m =
      parseManifest("pipeline: p.yaml\ntakes: [a/ok, a/bad, a/later]\n", "m.yaml", "/d");
  const std::string out = dir.file("out");
  // A finished take with its run's outputs, a failed one, and one never started.
  TakeRecord ok;
  ok.state = "ok";
  ok.exit_code = 0;
  ok.seconds = 2.5;
  fs::create_directories(takeFolder(out, m.takes[0]) + "/eval");
  writeTakeState(out, m.takes[0], ok);
  std::ofstream(takeFolder(out, m.takes[0]) + "/run.json")
      << R"({"frames": {"first": 10, "end": 14, "ok": 4, "total": 4, "failed": 0},
             "fps_end_to_end": 31.25})";
  std::ofstream(takeFolder(out, m.takes[0]) + "/joints.csv")
      << "frame,head_x,head_y,head_z\n10,1,2,3\n11,,,\n12,1,2,3\n13,1,2,3\n";
  std::ofstream(takeFolder(out, m.takes[0]) + "/eval/eval.json")
      << R"({"mean_mm": 42.04, "median_mm": 40.0})";
  std::ofstream(takeFolder(out, m.takes[0]) + "/report.html") << "<html></html>";
  TakeRecord bad;
  bad.state = "failed";
  bad.exit_code = 1;
  bad.seconds = 0.4;
  bad.error = "a/bad/rig.yaml: cameras[0] (C1): missing key 'K'";
  fs::create_directories(takeFolder(out, m.takes[1]));
  writeTakeState(out, m.takes[1], bad);

  const BatchSummary s = writeBatchSummary(m, out);
  CHECK(s.ok == 1);
  CHECK(s.failed == 1);
  CHECK(s.unfinished == 1);
  CHECK(s.records[0].frames == 4);
  CHECK(s.records[0].posed == 3);
  CHECK(s.records[2].state == "pending");
  std::ifstream csv(out + "/batch.csv");
  std::vector<std::string> lines;
  for (std::string l; std::getline(csv, l);) lines.push_back(l);
  REQUIRE(lines.size() == 4);
  CHECK(lines[0] ==
        "take,state,exit_code,frames,posed,fps,mean_mm,median_mm,seconds,dataset,error,report");
  CHECK(lines[1] == "ok,ok,0,4,3,31.2,42.0,40.0,2.5,/d/a/ok,,takes/ok/report.html");
  CHECK(lines[2] ==
        "bad,failed,1,0,0,,,,0.4,/d/a/bad,a/bad/rig.yaml: cameras[0] (C1): missing "
        "key 'K',");
  CHECK(lines[3] == "later,pending,-1,0,0,,,,,/d/a/later,,");
  std::ifstream page(out + "/batch.html");
  const std::string html((std::istreambuf_iterator<char>(page)), {});
  CHECK_THAT(html, Catch::Contains("<a href=\"takes/ok/report.html\">report</a>") &&
                       Catch::Contains("1 ok, 1 failed, 1 not finished") &&
                       Catch::Contains("missing key 'K'"));
}
