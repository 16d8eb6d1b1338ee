// The closed loop end to end with every service as its own process, over
// DDS on this host: the example's sandwich study converges within its
// iteration limit and gives the same design as in-process; a monitor
// started mid-run shows the current load set at once; an orchestrator
// killed (SIGKILL) and resumed reaches the same design without redoing the
// recorded steps; flexmdo-condensation-beam swapped in runs to the end and
// is named in the results; a panel-sizer worker killed mid-study does not
// lose the study; a missing service fails the study naming it; a study
// submitted to `flexmdo-orchestrator serve` runs like `run`.
#include "process.hpp"

#include "flexmdo/util/yaml_reader.hpp"

#include "study_files.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>

namespace fs = std::filesystem;
using flexmdo::testing::bin;
using flexmdo::testing::ChildProcess;
using flexmdo::testing::expect_same_design;
using flexmdo::testing::results;
using flexmdo::testing::write_example_case;

namespace {

std::string temp_dir(const std::string& name) { return flexmdo::testing::fresh_temp_dir("it-" + name); }

const char* kSandwich = "  concepts: [sandwich]\n  max_iterations: 6\n  structural_mass_in_beam_kg: 100\n";

// The services of a study on this host, stopped when it goes away.
struct Services {
  std::vector<std::unique_ptr<ChildProcess>> p;
  /// Every service's output, for a failure message.
  std::string outputs() const {
    std::string all;
    for (const auto& c : p) all += "--- service pid " + std::to_string(c->pid()) + "\n" + c->output() + "\n";
    return all;
  }
  ChildProcess* start(std::vector<std::string> argv) {
    p.push_back(std::make_unique<ChildProcess>(std::move(argv)));
    EXPECT_TRUE(p.back()->wait_for_output("serving as", 30)) << p.back()->output();
    return p.back().get();
  }
  explicit Services(const std::string& condensation = "flexmdo-condensation", int panel_sizers = 2) {
    start({bin("flexmdo-loads"), "serve", "--threads", "2"});
    for (int i = 0; i < panel_sizers; ++i) start({bin("flexmdo-panel-sizer"), "serve"});
    start({bin("flexmdo-section-sizer"), "serve"});
    if (!condensation.empty()) start({bin(condensation), "serve"});
  }
};

ChildProcess orchestrator(std::vector<std::string> args) {
  std::vector<std::string> argv = {bin("flexmdo-orchestrator")};
  argv.insert(argv.end(), args.begin(), args.end());
  return ChildProcess(argv);
}

class StudyOverDds : public ::testing::Test {
 protected:
  // The in-process design of the sandwich study: the reference of every test here.
  static void SetUpTestSuite() {
    dir_ = temp_dir("reference");
    case_ = write_example_case(dir_, kSandwich);
    ChildProcess o({bin("flexmdo-orchestrator"), "run", case_, "--out", dir_ + "/in-process", "--in-process", "--quiet"});
    ASSERT_EQ(o.wait(120), 0) << o.output();
    reference_ = new nlohmann::json(results(dir_ + "/in-process"));
  }
  static void TearDownTestSuite() {
    delete reference_;
    fs::remove_all(dir_);
  }
  static std::string dir_, case_;
  static nlohmann::json* reference_;
};
std::string StudyOverDds::dir_, StudyOverDds::case_;
nlohmann::json* StudyOverDds::reference_ = nullptr;

TEST_F(StudyOverDds, ConvergesLikeInProcessAndAMonitorStartedMidRunSeesTheLoads) {
  ASSERT_EQ((*reference_)["verdict"], "converged") << reference_->dump(1);
  Services services;
  const std::string out = dir_ + "/dds";
  ChildProcess o = orchestrator({"run", case_, "--out", out, "--study-id", "mid-run"});
  ASSERT_TRUE(o.wait_for_output("it 2  loads         analysing", 60)) << o.output();
  // Started now, the monitor shows the load set of iteration 1 at once.
  ChildProcess monitor({bin("flexmdo-monitor"), "loads", "--study", "mid-run", "--count", "1", "--timeout-s", "30"});
  EXPECT_EQ(monitor.wait(40), 0) << monitor.output();
  EXPECT_NE(monitor.output().find("mid-run"), std::string::npos) << monitor.output();
  ASSERT_EQ(o.wait(120), 0) << o.output();
  EXPECT_NE(o.output().find("section-sizer section 1:"), std::string::npos) << "per-section progress\n" << o.output();
  const auto r = results(out);
  EXPECT_EQ(r["transport"], "dds");
  EXPECT_EQ(r["verdict"], "converged");
  const auto& it = r["concepts"][0]["iterations"];
  EXPECT_LE(it.size(), 6u);
  for (const auto& i : it) {
    EXPECT_EQ(i["loads"]["served_by"].get<std::string>().rfind("flexmdo-loads (", 0), 0u) << i["loads"];
    EXPECT_EQ(i["sections"]["served_by"].get<std::string>().rfind("flexmdo-section-sizer (", 0), 0u);
    EXPECT_EQ(i["condensation"]["implementation"], "flexmdo-condensation");
  }
  expect_same_design(*reference_, r);
  EXPECT_TRUE(fs::exists(out + "/report.html"));
}

// Both concepts at once over DDS, every service its own process: the
// in-process study's numbers, and each section sizer's progress sample
// shown under its own concept (the sandwich has one section an iteration).
TEST(StudyOverDdsTwoConcepts, ConceptsAtOnceGiveTheInProcessStudy) {
  const std::string dir = temp_dir("two-concepts");
  const std::string case_path = flexmdo::testing::write_two_concept_case(dir);
  ChildProcess local({bin("flexmdo-orchestrator"), "run", case_path, "--out", dir + "/in-process", "--in-process",
                      "--quiet"});
  ASSERT_EQ(local.wait(120), 0) << local.output();
  Services services;
  ChildProcess o = orchestrator({"run", case_path, "--out", dir + "/dds"});
  ASSERT_EQ(o.wait(180), 0) << o.output() << services.outputs();
  const auto r = results(dir + "/dds");
  EXPECT_EQ(r["verdict"], "converged") << o.output();
  ASSERT_EQ(r["concepts"].size(), 2u);
  expect_same_design(results(dir + "/in-process"), r);
  EXPECT_EQ(r["counters"]["steps_repeated"], 1);
  const std::string out = o.output();
  EXPECT_NE(out.find("  section-sizer section 1:"), std::string::npos) << out;
  EXPECT_EQ(out.find("sandwich  it 1  section-sizer section 2:"), std::string::npos) << out;
  EXPECT_EQ(out.find("sandwich  it 2  section-sizer section 2:"), std::string::npos) << out;
  fs::remove_all(dir);
}

TEST_F(StudyOverDds, KilledOrchestratorResumesToTheSameDesign) {
  Services services;
  const std::string out = dir_ + "/killed";
  {
    ChildProcess o = orchestrator({"run", case_, "--out", out});
    ASSERT_TRUE(o.wait_for_output("it 2  section-sizer", 90)) << o.output();
    o.signal(SIGKILL);
    EXPECT_EQ(o.wait(10), 128 + SIGKILL);
  }
  EXPECT_FALSE(fs::exists(out + "/results.json"));
  ChildProcess o = orchestrator({"resume", out});
  ASSERT_EQ(o.wait(120), 0) << o.output() << services.outputs();
  const auto r = results(out);
  // Iteration 1 (loads, sections, condensation) and the loads of iteration 2 were recorded.
  EXPECT_GE(r["counters"]["steps_recorded"].get<int>(), 4) << r["counters"];
  EXPECT_NE(o.output().find("resumed from its study record"), std::string::npos);
  expect_same_design(*reference_, r);
}

TEST_F(StudyOverDds, BeamCondensationSwappedInRunsToTheEndAndIsNamed) {
  Services services("flexmdo-condensation-beam");
  const std::string out = dir_ + "/beam";
  ChildProcess o = orchestrator({"run", case_, "--out", out});
  const int rc = o.wait(120);
  ASSERT_TRUE(rc == 0 || rc == 3) << o.output();
  const auto r = results(out);
  for (const auto& i : r["concepts"][0]["iterations"]) {
    EXPECT_EQ(i["condensation"]["implementation"], "flexmdo-condensation-beam");
    EXPECT_EQ(i["condensation"]["served_by"].get<std::string>().rfind("flexmdo-condensation-beam (", 0), 0u);
  }
  EXPECT_EQ(r["concepts"][0]["final"]["condensation_implementation"], "flexmdo-condensation-beam");
  EXPECT_EQ(r["verdict"], "converged") << r.dump(1);
  EXPECT_NE(flexmdo::read_text_file(out + "/report.html").find("flexmdo-condensation-beam"), std::string::npos);
}

TEST_F(StudyOverDds, ServeRunsASubmittedStudy) {
  Services services;
  ChildProcess serve = orchestrator({"serve", "--studies-root", dir_});
  ASSERT_TRUE(serve.wait_for_output("serving as", 30)) << serve.output();
  const std::string out = dir_ + "/served";
  // Issue 15: a folder outside the serve's root is refused before anything is written.
  const std::string outside = temp_dir("outside") + "/planted";
  ChildProcess planted = orchestrator({"submit", case_, "--out", outside});
  EXPECT_EQ(planted.wait(60), 2) << planted.output();
  EXPECT_NE(planted.output().find("is not a folder below this serve's studies root"), std::string::npos) << planted.output();
  EXPECT_FALSE(std::filesystem::exists(outside));
  ChildProcess climbing = orchestrator({"submit", case_, "--out", "../escape"});
  EXPECT_EQ(climbing.wait(60), 2) << climbing.output();
  ChildProcess submit = orchestrator({"submit", case_, "--out", "served", "--study-id", "submitted"});
  ASSERT_EQ(submit.wait(120), 0) << submit.output() << serve.output();
  EXPECT_NE(submit.output().find("study 'submitted' converged"), std::string::npos) << submit.output();
  expect_same_design(*reference_, results(out));
  // A second submit to the same folder is refused, and the serve goes on.
  ChildProcess again = orchestrator({"submit", case_, "--out", out});
  EXPECT_EQ(again.wait(60), 2) << again.output();
  EXPECT_NE(again.output().find("already holds a study"), std::string::npos) << again.output();
  EXPECT_TRUE(serve.running());
  // A Nastran aircraft: submit sends the deck with the case (the serve's
  // host need not have it), the serve puts it in the study folder, and the
  // study is the in-process one's.
  const std::string nastran_dir = temp_dir("nastran-case");
  const std::string stick = flexmdo::testing::write_stick_case(nastran_dir, kSandwich);
  ChildProcess local({bin("flexmdo-orchestrator"), "run", stick, "--out", nastran_dir + "/in-process", "--in-process", "--quiet"});
  ASSERT_EQ(local.wait(120), 0) << local.output();
  ChildProcess nastran = orchestrator({"submit", stick, "--out", "nastran"});
  ASSERT_EQ(nastran.wait(120), 0) << nastran.output() << serve.output();
  EXPECT_TRUE(fs::exists(dir_ + "/nastran/aircraft.bdf"));
  EXPECT_NE(flexmdo::read_text_file(dir_ + "/nastran/case.yaml").find("nastran_bulk_data: aircraft.bdf"), std::string::npos);
  expect_same_design(results(nastran_dir + "/in-process"), results(dir_ + "/nastran"));
  fs::remove_all(nastran_dir);
}

TEST_F(StudyOverDds, MissingServiceFailsTheStudyNamingIt) {
  Services services("");  // no condensation service
  ChildProcess o = orchestrator({"run", case_, "--out", dir_ + "/missing", "--discovery-timeout-s", "3"});
  EXPECT_EQ(o.wait(90), 1) << o.output();
  EXPECT_NE(o.output().find("condensation"), std::string::npos) << o.output();
  const auto r = results(dir_ + "/missing");
  EXPECT_EQ(r["verdict"], "failed");
  // What was computed before is kept: the loads and sections of iteration 1.
  EXPECT_TRUE(r["concepts"][0]["iterations"][0].contains("sections"));
  // And the failure path writes its report (issue 15: it crashed on a null step).
  EXPECT_EQ(o.output().find("json.exception"), std::string::npos) << o.output();
  EXPECT_TRUE(std::filesystem::exists(dir_ + "/missing/report.html"));
  EXPECT_FALSE(r["concepts"][0]["iterations"][0].contains("condensation"));
  // With no service at all (a domain nobody else uses), nothing is
  // computed, and still a report says so.
  ChildProcess none({bin("flexmdo-orchestrator"), "run", case_, "--out", dir_ + "/no-loads", "--discovery-timeout-s", "3"},
                    {"FLEXMDO_DOMAIN_ID=231"});
  EXPECT_EQ(none.wait(90), 1) << none.output();
  EXPECT_NE(none.output().find("no service 'loads'"), std::string::npos) << none.output();
  EXPECT_EQ(none.output().find("json.exception"), std::string::npos) << none.output();
  EXPECT_TRUE(std::filesystem::exists(dir_ + "/no-loads/report.html"));
  EXPECT_EQ(results(dir_ + "/no-loads")["verdict"], "failed");
}

TEST(StudyWorkerLoss, APanelSizerKilledMidStudyDoesNotLoseTheStudy) {
  const std::string dir = temp_dir("worker");
  // The stiffened concept, one iteration, frames at least 0.3 m apart: about
  // 20 sections of a tenth of a second each, so that the worker dies with
  // most of them still to size (the first section's line may be left out
  // of the progress, which is throttled: any section's).
  const std::string case_path = write_example_case(dir, "  concepts: [stiffened]\n  max_iterations: 1\n  structural_mass_in_beam_kg: 100\n",
                                           "min_frame_pitch_m: 0.1", "min_frame_pitch_m: 0.3");
  Services services;
  ChildProcess* worker = services.p[1].get();
  ChildProcess o = orchestrator({"run", case_path, "--out", dir + "/study"});
  ASSERT_TRUE(o.wait_for_output("section-sizer section ", 120)) << o.output();
  ASSERT_EQ(o.output().find(" sections, "), std::string::npos) << "the loop ended before the worker was killed";
  worker->signal(SIGKILL);
  EXPECT_EQ(worker->wait(10), 128 + SIGKILL);
  EXPECT_EQ(o.wait(240), 3) << o.output();  // one iteration: not converged, by design of the case
  const auto r = results(dir + "/study");
  const auto& it = r["concepts"][0]["iterations"];
  ASSERT_EQ(it.size(), 1u);
  EXPECT_TRUE(it[0]["sections"]["feasible"].get<bool>());
  EXPECT_GE(it[0]["sections"]["count"].get<int>(), 5);
  EXPECT_EQ(r["concepts"][0]["verdict"], "not-converged");
  EXPECT_TRUE(it[0]["condensation"]["checks_passed"].get<bool>());
  fs::remove_all(dir);
}

}  // namespace
