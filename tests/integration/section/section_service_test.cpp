// flexmdo-section-sizer as its own process with two flexmdo-panel-sizer
// workers: the design over DDS equals the in-process one exactly; bad
// requests are answered with an error naming the case and station, and the
// service goes on; with no panel sizer the request fails in bounded time
// naming the missing service; a short request sent beside a long one is
// answered first (requests are sized at once); a slow panel worker beside
// a fast one gets its share of each batch by its speed, not half. Then the paper's example through the
// executables (flexmdo-loads analyze, flexmdo-section-sizer size), with the
// trends of the paper's Table 3 checked and the numbers printed side by side.
#include "flexmdo/panel/batch.hpp"
#include "flexmdo/translate/section.hpp"
#include "section_node.hpp"
#include "process.hpp"

#include "flexmdo/dds/request_reply.hpp"

#include <gtest/gtest.h>

#include <thread>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>

namespace flexmdo {
namespace {

using SectionClient = dds::RequestClient<SectionRequestPubSubType, SectionDesignPubSubType>;

std::string source(const std::string& rel) {
  const char* src = std::getenv("FLEXMDO_SOURCE_DIR");
  return std::string(src ? src : ".") + "/" + rel;
}

/// Root loads of a tail-loaded cantilever: 1 g and two gusts.
section::LoadTable synthetic_loads(double length) {
  section::LoadTable t;
  t.source = "synthetic";
  for (int i = 0; i <= 10; ++i) t.station_m.push_back(length * i / 10);
  for (double f : {1.0, 2.1, -0.3}) {
    section::LoadCaseTable c;
    c.name = f == 1.0 ? "1g" : f > 0 ? "gust up" : "gust down";
    for (double x : t.station_m) {
      domain::InternalLoads l;
      l.my_N_m = f * 9e4 * (1 - x / length);
      l.fz_N = -f * 9e4 / length;
      l.fx_N = 1000;
      c.at_station.push_back(l);
    }
    t.cases.push_back(c);
  }
  return t;
}

/// The example's run `run` (0: sandwich, 1: stiffened) on the synthetic loads.
section::SectionJob example_job(std::size_t run = 0, domain::PanelConcept concept = domain::PanelConcept::Sandwich) {
  const section::SectionCase c = section::read_section_case(source("examples/bizjet.yaml"));
  section::SectionJob job{c.outline, synthetic_loads(c.outline.length_m), c.runs.at(run), c.safety_factor};
  EXPECT_EQ(job.options.concept, concept);
  return job;
}

TEST(SectionService, OverTwoPanelWorkersEqualsInProcessAndSurvivesBadInput) {
  testing::ChildProcess p1({testing::bin("flexmdo-panel-sizer"), "serve"});
  testing::ChildProcess p2({testing::bin("flexmdo-panel-sizer"), "serve"});
  testing::ChildProcess sizer({testing::bin("flexmdo-section-sizer"), "serve", "--panel-timeout-s", "4"});
  ASSERT_TRUE(p1.wait_for_output("serving as", 20) && p2.wait_for_output("serving as", 20));
  ASSERT_TRUE(sizer.wait_for_output("serving as", 20));
  const section::SectionJob job = example_job();
  const auto local = section::size_sections(job.outline, job.loads, job.options,
                                            panel::batch_sizer(job.options.concept, job.safety_factor, 2));
  ASSERT_TRUE(local.feasible) << local.message;

  dds::Participant participant;
  dds::StatusTracker tracker(participant);
  SectionClient client(participant, dds::service_topics("section-sizer"), dds::make_identity("test", "section_service_test"),
                       tracker);
  ASSERT_TRUE(tracker.wait_for("panel-sizer", 2, 10));
  // The section sizer splits a batch over the workers *it* sees live: give
  // its own discovery of the second worker the same time ours took, and more.
  std::this_thread::sleep_for(std::chrono::seconds(1));
  dds::CallOptions call;
  call.timeout_s = 120;
  const SectionDesign remote = client.call(translate::to_idl(job), call);
  ASSERT_EQ(remote.status().code(), REPLY_OK) << remote.status().message();
  ASSERT_EQ(remote.sections().size(), local.sections.size());
  EXPECT_EQ(remote.panels_sized(), static_cast<unsigned long long>(local.panels_sized));
  for (std::size_t i = 0; i < local.sections.size(); ++i) {
    const auto& a = local.sections[i];
    const auto& b = remote.sections()[i];
    EXPECT_EQ(b.frame_pitch_m(), a.frame_pitch_m) << "section " << i + 1;
    EXPECT_EQ(b.mass_per_length_kg_per_m(), a.mass_per_length_kg_per_m);
    ASSERT_EQ(b.panels().size(), 12u);
    for (std::size_t k = 0; k < 12; ++k) {
      EXPECT_EQ(b.panels()[k].mass_per_length_kg_per_m(), a.panels[k].sized.design.mass_per_length_kg_per_m);
      EXPECT_EQ(b.panels()[k].equivalent().skin_e1_Pa(), a.panels[k].sized.design.equivalent.skin_e1_Pa);
    }
  }
  EXPECT_EQ(remote.total_mass_kg(), local.total_mass_kg);

  // Bad input: a NaN root load is named with its case and station.
  SectionRequest bad = translate::to_idl(job);
  bad.load_cases()[14].bending_moment_y_N_m(std::nan(""));
  const SectionDesign error = client.call(bad, call);
  EXPECT_EQ(error.status().code(), REPLY_INVALID_REQUEST);
  EXPECT_NE(error.status().message().find("case 'gust up' at station 2.13 m: bending_moment_y_N_m = NaN"), std::string::npos)
      << error.status().message();
  SectionRequest inverted = translate::to_idl(job);
  inverted.min_frame_pitch_m(3);
  inverted.max_frame_pitch_m(2);
  const SectionDesign e2 = client.call(inverted, call);
  EXPECT_EQ(e2.status().code(), REPLY_INVALID_REQUEST);
  EXPECT_NE(e2.status().message().find("exceeds max_frame_pitch_m"), std::string::npos) << e2.status().message();

  // Both workers took part; then without them the request fails in bounded time.
  EXPECT_EQ(p1.stop(), 0);
  EXPECT_EQ(p2.stop(), 0);
  const auto served = [](const std::string& out) {
    const auto at = out.rfind("served ");
    return at == std::string::npos ? -1 : std::stoi(out.substr(at + 7));
  };
  EXPECT_GT(served(p1.output()), 0) << p1.output();
  EXPECT_GT(served(p2.output()), 0) << p2.output();
  const auto t0 = std::chrono::steady_clock::now();
  const SectionDesign orphan = client.call(translate::to_idl(job), call);
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(orphan.status().code(), REPLY_FAILED);
  EXPECT_NE(orphan.status().message().find("panel-sizer"), std::string::npos) << orphan.status().message();
  EXPECT_LT(waited, 30);
  // And it still serves once a worker is back.
  testing::ChildProcess p3({testing::bin("flexmdo-panel-sizer"), "serve"});
  ASSERT_TRUE(p3.wait_for_output("serving as", 20));
  ASSERT_TRUE(tracker.wait_for("panel-sizer", 1, 10));
  EXPECT_EQ(client.call(translate::to_idl(job), call).status().code(), REPLY_OK);
  EXPECT_EQ(sizer.stop(), 0);
  EXPECT_EQ(p3.stop(), 0);
}

// A study's concepts size their sections at once: a short section request
// (the sandwich's) sent while a long one (the stiffened's) is being sized
// is answered first; with --concurrent-requests 1 it waits for the long one.
// Either way each design equals the in-process one.
struct ShortAndLong {
  section::SectionJob sandwich, stiffened;
  section::SectionLoopResult local_sandwich, local_stiffened;
  ShortAndLong() : sandwich(example_job()), stiffened(example_job(1, domain::PanelConcept::Stiffened)) {
    // Over 20 sections without the pitch refinement: about 2 s on one worker.
    auto& o = stiffened.options;
    o.max_frame_pitch_m = 1.0;
    o.refine_evaluations = 0;
    const auto local = [](const section::SectionJob& j) {
      return section::size_sections(j.outline, j.loads, j.options, panel::batch_sizer(j.options.concept, j.safety_factor, 1));
    };
    local_sandwich = local(sandwich);
    local_stiffened = local(stiffened);
  }
};

void short_request_beside_a_long_one(const ShortAndLong& jobs, const std::string& concurrency, bool answered_first) {
  SCOPED_TRACE("--concurrent-requests " + concurrency);
  testing::ChildProcess panels({testing::bin("flexmdo-panel-sizer"), "serve"});
  testing::ChildProcess sizer({testing::bin("flexmdo-section-sizer"), "serve", "--concurrent-requests", concurrency});
  ASSERT_TRUE(panels.wait_for_output("serving as", 20) && sizer.wait_for_output("serving as", 20));
  dds::Participant participant;
  dds::StatusTracker tracker(participant);
  SectionClient client(participant, dds::service_topics("section-sizer"), dds::make_identity("test", "section_service_test"),
                       tracker);
  ASSERT_TRUE(tracker.wait_for("section-sizer", 1, 10));
  dds::CallOptions call;
  call.timeout_s = 120;
  auto long_call = client.call_async(translate::to_idl(jobs.stiffened), call);
  const auto t0 = std::chrono::steady_clock::now();
  while (client.stats().accepted == 0 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(client.stats().accepted, 1u) << "the stiffened request was not accepted";
  auto short_call = client.call_async(translate::to_idl(jobs.sandwich), call);
  const SectionDesign short_reply = short_call.get();
  const bool long_running = long_call.wait_for(std::chrono::seconds(0)) != std::future_status::ready;
  EXPECT_EQ(long_running, answered_first);
  const SectionDesign long_reply = long_call.get();
  ASSERT_EQ(short_reply.status().code(), REPLY_OK) << short_reply.status().message();
  ASSERT_EQ(long_reply.status().code(), REPLY_OK) << long_reply.status().message();
  EXPECT_GT(long_reply.wall_time_s(), 5 * short_reply.wall_time_s()) << "not a long request beside a short one";
  EXPECT_EQ(short_reply.total_mass_kg(), jobs.local_sandwich.total_mass_kg);
  EXPECT_EQ(long_reply.total_mass_kg(), jobs.local_stiffened.total_mass_kg);
  EXPECT_EQ(long_reply.sections().size(), jobs.local_stiffened.sections.size());
  std::printf("--concurrent-requests %s: stiffened %.2f s (%zu sections), sandwich %.3f s\n", concurrency.c_str(),
              long_reply.wall_time_s(), long_reply.sections().size(), short_reply.wall_time_s());
  EXPECT_EQ(sizer.stop(), 0) << sizer.output();
  EXPECT_EQ(panels.stop(), 0);
}

/// Two panel sizers of unequal speed: one on a core of its own, one at nice
/// 10 on another core shared with a busy process (about a tenth of that core).
/// The section loop's DDS sizer learns their speeds from its round trips
/// (domain::WorkerSpeeds) and gives the slow one its share of each batch,
/// not half; the designs are the in-process ones exactly, whoever sized them.
TEST(SectionService, ASlowPanelWorkerGetsItsShareOfEachBatchNotHalf) {
  // Two of the cores this process may run on (a container may allow others than 0 and 1).
  const std::vector<std::string> core = testing::allowed_cores();
  ASSERT_GE(core.size(), 2u) << "the test pins the two workers to two cores of their own";
  std::map<std::string, std::string> tool;  // name -> path (util-linux, coreutils, dash: in every Debian)
  for (const std::string name : {"taskset", "nice", "sh", "timeout"}) {
    for (const std::string dir : {"/usr/bin/", "/bin/"}) {
      if (tool[name].empty() && std::filesystem::exists(dir + name)) tool[name] = dir + name;
    }
    ASSERT_FALSE(tool[name].empty()) << name << " is missing (util-linux, coreutils and dash are in every Debian)";
  }
  // It ends by itself should this test not stop it.
  testing::ChildProcess hog({tool["taskset"], "-c", core[1], tool["timeout"], "120", tool["sh"], "-c", "while :; do :; done"});
  const std::string panel_sizer = std::filesystem::absolute(testing::bin("flexmdo-panel-sizer")).string();
  testing::ChildProcess fast({tool["taskset"], "-c", core[0], panel_sizer, "serve"});
  testing::ChildProcess slow({tool["taskset"], "-c", core[1], tool["nice"], "-n", "10", panel_sizer, "serve"});
  ASSERT_TRUE(fast.wait_for_output("serving as", 30)) << fast.output();
  ASSERT_TRUE(slow.wait_for_output("serving as", 60)) << slow.output();
  dds::Participant participant;
  dds::StatusTracker tracker(participant);
  section::PanelClient client(participant, dds::service_topics("panel-sizer"),
                              dds::make_identity("test", "section_service_test"), tracker);
  ASSERT_TRUE(tracker.wait_for("panel-sizer", 2, 30));
  std::string fast_id, slow_id;
  for (const auto& s : tracker.live("panel-sizer")) {
    if (s.pid() == fast.pid()) fast_id = s.instance_id();
    if (s.pid() == slow.pid()) slow_id = s.instance_id();
  }
  ASSERT_FALSE(fast_id.empty());
  ASSERT_FALSE(slow_id.empty());
  const section::SectionJob job = example_job();
  dds::CallOptions call;
  call.timeout_s = 120;
  auto speeds = std::make_shared<domain::WorkerSpeeds>();
  const section::SectionLoopResult remote = section::size_sections(
      job.outline, job.loads, job.options,
      section::dds_sizer(client, tracker, job.options.concept, job.safety_factor, call, 1, speeds));
  const section::SectionLoopResult local = section::size_sections(
      job.outline, job.loads, job.options, panel::batch_sizer(job.options.concept, job.safety_factor, 1));
  ASSERT_TRUE(remote.feasible) << remote.message;
  ASSERT_EQ(remote.sections.size(), local.sections.size());
  for (std::size_t i = 0; i < local.sections.size(); ++i) {
    EXPECT_EQ(remote.sections[i].frame_pitch_m, local.sections[i].frame_pitch_m) << "section " << i + 1;
    EXPECT_EQ(remote.sections[i].mass_kg, local.sections[i].mass_kg) << "section " << i + 1;
  }
  EXPECT_EQ(remote.total_mass_kg, local.total_mass_kg);
  const auto f = speeds->tally(fast_id), s = speeds->tally(slow_id);
  const std::vector<double> relative = speeds->relative({fast_id, slow_id});
  std::printf("fast worker: %zu panels in %zu units (%zu resent to it), %.3f s; slow worker: %zu panels in %zu units "
              "(%zu resent to it), %.3f s; speed of the slow one over the fast one %.3f\n",
              f.panels, f.units, f.resent_units, f.wall_s, s.panels, s.units, s.resent_units, s.wall_s, relative[1]);
  EXPECT_EQ(static_cast<long>(f.panels + s.panels), remote.panels_sized);
  EXPECT_LT(relative[1], 0.85) << "the slow worker was not found slower";
  EXPECT_LT(static_cast<double>(s.panels), 0.35 * static_cast<double>(remote.panels_sized))
      << "an equal split would give it about half";
}

TEST(SectionService, ConcurrentRequestsDoNotQueueBehindEachOther) {
  const ShortAndLong jobs;
  ASSERT_TRUE(jobs.local_sandwich.feasible && jobs.local_stiffened.feasible);
  ASSERT_GE(jobs.local_stiffened.sections.size(), 10u);
  short_request_beside_a_long_one(jobs, "4", true);
  short_request_beside_a_long_one(jobs, "1", false);
}

// ------------------------------------------------------------------------

nlohmann::json run_sizer(const std::string& loads, const std::string& out, const std::vector<std::string>& extra) {
  std::vector<std::string> argv = {testing::bin("flexmdo-section-sizer"), "size", source("examples/bizjet.yaml"),
                                   "--loads", loads, "--out", out};
  argv.insert(argv.end(), extra.begin(), extra.end());
  testing::ChildProcess p(argv);
  EXPECT_EQ(p.wait(1000), 0) << p.output();
  std::cout << p.output();
  std::ifstream in(out + "/sections.json");
  nlohmann::json j;
  in >> j;
  EXPECT_TRUE(std::filesystem::exists(out + "/sections.csv"));
  return j["runs"];
}

void check_run(const nlohmann::json& run, double lf) {
  ASSERT_TRUE(run["feasible"].get<bool>()) << run["message"];
  double sum = 0;
  for (const auto& s : run["sections"]) {
    sum += s["length_m"].get<double>();
    for (const auto& p : s["panels"]) {
      EXPECT_EQ(p["status"], "feasible") << p.dump();
      for (const auto& rf : p["reserve_factors"]) {  // null: infinite (a constraint the loads do not load)
        if (!rf["value"].is_null()) {
          EXPECT_GE(rf["value"].get<double>(), 1.0 - 1e-9) << p.dump();
        }
      }
    }
  }
  EXPECT_NEAR(sum, lf, 1e-9);
}

TEST(PaperExample, Table3TrendsOnTheExample) {
  const std::string dir = std::filesystem::temp_directory_path() / ("flexmdo-paper-" + std::to_string(getpid()));
  testing::ChildProcess loads({testing::bin("flexmdo-loads"), "analyze", source("examples/bizjet.yaml"), "--out", dir + "/loads"});
  ASSERT_EQ(loads.wait(300), 0) << loads.output();
  const std::string l = dir + "/loads/loads.json";
  // The paper's formulation (frames excluded) for the sandwich, and both
  // concepts with Shanley frames (the case's default). The stiffened concept
  // without frames takes about 70 sections of Lmin and four minutes here: it
  // is in flexmdo-bench-sections --frame none and docs/section.md, not in CI.
  const auto none = run_sizer(l, dir + "/none", {"--frame", "none", "--concept", "sandwich"});
  const auto framed = run_sizer(l, dir + "/shanley", {"--frame", "shanley"});
  ASSERT_EQ(none.size(), 1u);
  ASSERT_EQ(framed.size(), 2u);
  check_run(none[0], 7.1);
  for (const auto& r : framed) check_run(r, 7.1);
  auto table = [](const nlohmann::json& r) {
    std::string out;
    for (const auto& s : r["sections"]) {
      char line[160];
      std::snprintf(line, sizeof line, "    %2d: %.4f m, %.3f kg/m\n", s["section"].get<int>(), s["length_m"].get<double>(),
                    s["mass_per_length_kg_per_m"].get<double>());
      out += line;
    }
    return out;
  };
  std::printf("paper Table 3: sandwich 2 sections (3.63, 3.48 m), stiffened (Ls <= 2 m) 5 sections\n");
  for (const auto& r : {none[0], framed[0], framed[1]}) {
    std::printf("  %s, frames %s: %zu sections, %.2f kg\n%s", r["concept"].get<std::string>().c_str(),
                r["options"]["frame_model"].get<std::string>().c_str(), r["sections"].size(),
                r["total_mass_kg"].get<double>(), table(r).c_str());
  }
  // Trends that hold for this aircraft and match the paper's (docs/section.md
  // explains where and why the numbers differ): few long sandwich sections,
  // with or without frames, and more for the stiffened concept capped at 2 m.
  EXPECT_GT(framed[1]["sections"].size(), framed[0]["sections"].size());
  EXPECT_LE(framed[0]["sections"].size(), 2u);
  EXPECT_LE(none[0]["sections"].size(), 2u);
  for (const auto& s : framed[1]["sections"]) EXPECT_LE(s["length_m"].get<double>(), 2.0 + 1e-12);
  // The sized sandwich goes on to both condensation implementations.
  for (const char* exe : {"flexmdo-condensation", "flexmdo-condensation-beam"}) {
    const std::string out = dir + "/" + exe;
    testing::ChildProcess c({testing::bin(exe), "condense", source("examples/bizjet.yaml"), "--sections",
                             dir + "/shanley/sections.json", "--concept", "sandwich", "--out", out});
    ASSERT_EQ(c.wait(120), 0) << c.output();
    std::cout << c.output();
    nlohmann::json j;
    std::ifstream(out + "/condensation.json") >> j;
    EXPECT_EQ(j["implementation"], exe);
    EXPECT_EQ(j["dof_count"], 50);
    EXPECT_TRUE(j["checks_passed"].get<bool>());
    EXPECT_TRUE(std::filesystem::exists(out + "/stiffness.mtx") && std::filesystem::exists(out + "/mass.mtx"));
    if (std::string(exe) == "flexmdo-condensation") {
      std::ifstream bdf(out + "/aft_fuselage.bdf");
      std::string line;
      int quads = 0, rbe2 = 0, pcomp = 0;
      while (std::getline(bdf, line)) {
        quads += line.rfind("CQUAD4", 0) == 0;
        rbe2 += line.rfind("RBE2", 0) == 0;
        pcomp += line.rfind("PCOMP", 0) == 0;
      }
      EXPECT_EQ(rbe2, 11);            // one rigid ring per loads-model station
      EXPECT_EQ(pcomp, 12 * static_cast<int>(framed[0]["sections"].size()));
      EXPECT_GT(quads, 1000);
    }
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace flexmdo
