// The orchestrator's node without DDS: the study record, the plots, and
// whole studies of the example's sandwich concept in-process: convergence,
// loads reuse, a resume after lost steps that reaches the same design, and
// the errors a user meets (a folder holding a study, a changed case, bad
// study keys).
#include "orchestrator_node.hpp"
#include "plots.hpp"

#include "flexmdo/loads/bulk_data.hpp"
#include "flexmdo/util/errors.hpp"
#include "flexmdo/util/yaml_reader.hpp"

#include "same_numbers.hpp"
#include "study_files.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <atomic>
#include <cstdlib>
#include <mutex>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>

namespace fs = std::filesystem;
using namespace flexmdo::orchestrator;

namespace {

std::string temp_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("flexmdo-orch-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

// The example (or `example`) with only the sandwich concept (seconds, not
// minutes) and the given study keys replacing the example's.
std::string sandwich_case(const std::string& dir, const std::string& study_keys,
                          const std::string& example = "bizjet.yaml") {
  std::string text = flexmdo::read_text_file(std::string(std::getenv("FLEXMDO_SOURCE_DIR")) + "/examples/" + example);
  const auto at = text.find("\nstudy:");
  EXPECT_NE(at, std::string::npos);
  text = text.substr(0, at) + "\nstudy:\n  concepts: [sandwich]\n" + study_keys;
  const std::string path = dir + "/case.in.yaml";
  std::ofstream(path) << text;
  return path;
}

// Disciplines that count the calls in flight at once (of any discipline),
// and the per-section progress each concept's listener got.
class Counting final : public Disciplines {
  template <class F>
  auto counted(F&& f) {
    const int now = ++in_flight_;
    for (int m = most_; now > m && !most_.compare_exchange_weak(m, now);) {}
    struct Down {
      std::atomic<int>& n;
      ~Down() { --n; }
    } down{in_flight_};
    return f();
  }

 public:
  Counting() : inner_(in_process_disciplines({2, flexmdo::condensation::Implementation::Shell})) {}
  std::string transport() const override { return inner_->transport(); }
  flexmdo::LoadsReply loads(const flexmdo::LoadsRequest& r) override { return counted([&] { return inner_->loads(r); }); }
  flexmdo::SectionDesign sections(const flexmdo::SectionRequest& r, const SectionListener& listener) override {
    const std::string concept = r.concept() == flexmdo::CONCEPT_FOAM_FILLED_STIFFENED ? "stiffened" : "sandwich";
    return counted([&] {
      return inner_->sections(r, [&](int done, const std::string& phase) {
        {
          std::lock_guard<std::mutex> lock(mutex_);
          progress_[concept].push_back(phase);
        }
        listener(done, phase);
      });
    });
  }
  flexmdo::CondensationReply condense(const flexmdo::CondensationRequest& r) override {
    return counted([&] { return inner_->condense(r); });
  }
  void progress(const flexmdo::StudyProgress& p) override { inner_->progress(p); }
  void summary(const flexmdo::StudySummary& s) override { inner_->summary(s); }
  int most_in_flight() const { return most_; }
  std::map<std::string, std::vector<std::string>> progress_lines() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return progress_;
  }

 private:
  std::unique_ptr<Disciplines> inner_;
  std::atomic<int> in_flight_{0}, most_{0};
  mutable std::mutex mutex_;
  std::map<std::string, std::vector<std::string>> progress_;
};

StudyResult run(const std::string& case_path, const std::string& dir, bool resume = false) {
  const StudyCase c = read_study_case(case_path);
  StudySettings s;
  s.study_dir = dir;
  s.resume = resume;
  s.print = false;
  auto d = in_process_disciplines({2, flexmdo::condensation::Implementation::Shell});
  StudyResult r = run_study(c, s, *d);
  write_study_outputs(c, s, r);
  return r;
}

// Every number of two results.json, timing and provenance aside.
void expect_same_design(const nlohmann::json& a, const nlohmann::json& b) {
  flexmdo::testing::expect_same_numbers(a, b, {"served_by", "wall_time_s", "source", "transport", "study_id", "case",
                                             "checks", "counters"});
}

}  // namespace

TEST(Serve, StudyFoldersStayBelowTheStudiesRoot) {
  const fs::path root = fs::temp_directory_path() / ("flexmdo-root-" + std::to_string(::getpid()));
  fs::create_directories(root);
  const std::string r = fs::weakly_canonical(root).string();
  EXPECT_EQ(study_dir_below(root.string(), "a/b"), r + "/a/b");
  EXPECT_EQ(study_dir_below(root.string(), r + "/c"), r + "/c");
  for (const std::string& bad : std::vector<std::string>{"/etc/flexmdo", "../escape", "a/../../escape", "", ".", r}) {
    try {
      study_dir_below(root.string(), bad);
      ADD_FAILURE() << "'" << bad << "' was accepted";
    } catch (const flexmdo::InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("is not a folder below this serve's studies root " + r), std::string::npos)
          << e.what();
    }
  }
  fs::remove_all(root);
}

TEST(StudyRecord, StepsSurviveReopeningAndRepeatsAreIgnored) {
  const std::string dir = temp_dir("record");
  {
    StudyRecord r(dir + "/study.sqlite");
    r.set("case_text", "a: 1");
    RecordedStep s;
    s.discipline = "loads";
    s.concept = "sandwich";
    s.iteration = 2;
    s.request_hash = 0xfedcba9876543210ULL;
    s.reply = {0, 1, 2, 255, 0, 7};
    s.served_by = "flexmdo-loads (h/1)";
    s.wall_time_s = 1.5;
    r.add(s);
    s.reply = {9};
    r.add(s);  // the same request again: the first reply stays
    EXPECT_EQ(r.step_count(), 1);
  }
  StudyRecord r(dir + "/study.sqlite");
  EXPECT_EQ(r.get("case_text").value(), "a: 1");
  EXPECT_FALSE(r.get("missing"));
  const auto s = r.find("loads", 0xfedcba9876543210ULL);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->reply, (std::vector<unsigned char>{0, 1, 2, 255, 0, 7}));
  EXPECT_EQ(s->iteration, 2);
  EXPECT_EQ(s->served_by, "flexmdo-loads (h/1)");
  EXPECT_FALSE(r.find("section-sizer", 0xfedcba9876543210ULL));
  EXPECT_FALSE(r.find("loads", 1));
}

TEST(Plots, TicksCoverTheDataAndPointsStayInThePlot) {
  for (auto [lo, hi] : {std::pair{-55786.5, 173310.0}, {0.0, 7.1}, {40.57, 41.43}, {3.0, 3.0}}) {
    const auto t = nice_ticks(lo, hi, 6);
    ASSERT_GE(t.size(), 2u);
    EXPECT_LE(t.front(), lo);
    EXPECT_GE(t.back(), hi);
    EXPECT_LE(t.size(), 13u);
  }
  const std::string svg = svg_line_plot("t", "x", "y", {{"a", {0, 1, 2}, {-55786.5, 0, 173310}}});
  // Every polyline point inside the frame [80, 470] x [36, 328].
  const std::regex point(R"(([0-9.]+),([0-9.]+) )");
  const auto line = svg.substr(svg.find("points=\""));
  int n = 0;
  for (auto it = std::sregex_iterator(line.begin(), line.begin() + line.find("\"/>"), point); it != std::sregex_iterator(); ++it) {
    const double x = std::stod((*it)[1]), y = std::stod((*it)[2]);
    EXPECT_GE(x, 80 - 1e-9);
    EXPECT_LE(x, 470 + 1e-9);
    EXPECT_GE(y, 36 - 1e-9);
    EXPECT_LE(y, 328 + 1e-9);
    ++n;
  }
  EXPECT_EQ(n, 3);
}

// Round-off is not a load: 5e-8 N m of torsion beside 2e5 N m of bending
// is reported as zero; 1 N m beside it is a load.
TEST(Plots, RoundOffIsNotPlottedAndHistoriesShowWhereTheResponseIs) {
  EXPECT_TRUE(is_round_off({5e-8, -3e-8}, 2e5));
  EXPECT_FALSE(is_round_off({1.0, -0.5}, 2e5));
  EXPECT_TRUE(is_round_off({0.0}, 0.0));
  // A response that rings down by 1.2 s in a 10 s span: the plot shows
  // the first 1.5 s (1.25 x 1.2 s, rounded up to a tick), and no point
  // of it lies beyond its frame.
  Series s{"gust", {}, {}};
  for (int k = 0; k <= 2000; ++k) {
    const double t = k * 0.005;
    s.x.push_back(t);
    s.y.push_back(1e5 + (t < 1.2 ? 4e4 * std::sin(10 * t) * (1.2 - t) : 0.0));
  }
  const double span = active_span_s({s});
  EXPECT_GT(span, 1.2);
  EXPECT_LE(span, 2.0);
  const std::string svg = svg_line_plot("t", "time [s]", "My", {s}, 640, 380, span);
  const std::regex point(R"(([0-9.]+),([0-9.]+) )");
  const auto line = svg.substr(svg.find("points=\""));
  int n = 0;
  for (auto it = std::sregex_iterator(line.begin(), line.begin() + line.find("\"/>"), point); it != std::sregex_iterator(); ++it) {
    EXPECT_LE(std::stod((*it)[1]), 470 + 1e-9);
    ++n;
  }
  EXPECT_EQ(n, static_cast<int>(std::floor(span / 0.005 + 1e-9)) + 1);
  // A flat history keeps its whole span.
  EXPECT_DOUBLE_EQ(active_span_s({Series{"flat", {0, 5, 10}, {1, 1, 1}}}), 10.0);
}

// The correlated-loads hull: the convex hull of a square's corners and
// points inside it is the four corners, counter-clockwise, closed.
TEST(Plots, TheHullOfCorrelatedLoadsIsConvexAndHoldsEveryPoint) {
  const Series h = convex_hull("hull", {0, 2, 2, 0, 1, 0.5, 2, 1}, {0, 0, 2, 2, 1, 1.5, 1, 0});
  ASSERT_EQ(h.x.size(), 5u);
  EXPECT_EQ(h.x.front(), h.x.back());
  EXPECT_EQ(h.y.front(), h.y.back());
  double area = 0;
  for (std::size_t i = 0; i + 1 < h.x.size(); ++i) area += h.x[i] * h.y[i + 1] - h.x[i + 1] * h.y[i];
  EXPECT_DOUBLE_EQ(area / 2, 4.0);  // counter-clockwise: positive
  // A cloud of points: each lies inside or on the hull (every edge has it on its left).
  std::vector<double> x, y;
  for (int k = 0; k < 200; ++k) {
    x.push_back(std::sin(0.37 * k) * (1 + 0.3 * std::cos(1.1 * k)));
    y.push_back(std::cos(0.53 * k) * 2);
  }
  const Series c = convex_hull("c", x, y);
  for (std::size_t p = 0; p < x.size(); ++p) {
    for (std::size_t i = 0; i + 1 < c.x.size(); ++i) {
      const double cross = (c.x[i + 1] - c.x[i]) * (y[p] - c.y[i]) - (c.y[i + 1] - c.y[i]) * (x[p] - c.x[i]);
      EXPECT_GE(cross, -1e-12) << "point " << p << " outside edge " << i;
    }
  }
}

// The layout's length labels never overlap: 24 sections of about 0.3 m on
// 7.1 m (the stiffened concept) get labels on two staggered lines where
// they fit; each label (about 6 px a character) clears its neighbours.
TEST(Plots, LayoutLabelsDoNotOverlap) {
  std::vector<double> b = {0};
  for (int i = 0; i < 24; ++i) b.push_back(b.back() + (i % 3 == 0 ? 0.25 : 0.31));
  const std::string svg = svg_layout("layout", {0, 2.0, b.back()}, {0.8, 0.8, 0.35}, {{"stiffened", b}});
  const std::regex label(R"re(<text x="([0-9.]+)" y="([0-9.]+)" text-anchor="middle" font-size="10">([^<]+)</text>)re");
  std::map<std::string, std::vector<std::pair<double, double>>> lines;  // y -> [left, right]
  int labels = 0;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), label); it != std::sregex_iterator(); ++it, ++labels) {
    const double x = std::stod((*it)[1]), half = 3.0 * (*it)[3].str().size();
    lines[(*it)[2]].push_back({x - half, x + half});
  }
  EXPECT_GE(labels, 12);  // at least every other section is labelled
  EXPECT_EQ(lines.size(), 2u);
  for (auto& [y, spans] : lines) {
    std::sort(spans.begin(), spans.end());
    for (std::size_t k = 1; k < spans.size(); ++k) EXPECT_GT(spans[k].first, spans[k - 1].second) << "line y = " << y;
  }
}

TEST(Study, SandwichConvergesAndAResumeAfterLostStepsReachesTheSameDesign) {
  const std::string dir = temp_dir("converge");
  const std::string case_path = sandwich_case(dir, "  max_iterations: 6\n  structural_mass_in_beam_kg: 100\n");
  const StudyResult full = run(case_path, dir + "/full");
  ASSERT_EQ(full.concepts.size(), 1u);
  const auto& c = full.concepts[0];
  EXPECT_EQ(c.verdict, Verdict::Converged) << c.message;
  ASSERT_GE(c.iterations.size(), 2u);
  EXPECT_LE(c.iterations.size(), 6u);
  // The first loads see the beam's own sections, every later one the condensed structure.
  EXPECT_EQ(c.iterations[0]["loads"]["aft_fuselage_matrices_source"], "beam sections");
  EXPECT_EQ(c.iterations[1]["loads"]["aft_fuselage_matrices_source"], "flexmdo-condensation");
  // The mass the loads get: the beam's 1 - 100 kg share plus the condensed structure.
  const double beam_kg = c.iterations[0]["condensation"]["aft_fuselage_mass_for_loads_kg"].get<double>() -
                         c.iterations[0]["condensation"]["structural_mass_kg"].get<double>() + 100;
  EXPECT_GT(beam_kg, 1000);
  EXPECT_TRUE(c.iterations.back()["stability"]["stable"].get<bool>());
  EXPECT_TRUE(c.iterations.back()["convergence"]["converged"].get<bool>());
  EXPECT_EQ(full.counters.loads_calls, static_cast<int>(c.iterations.size()));
  EXPECT_EQ(full.counters.steps_recorded, 0);
  for (const auto& it : c.iterations) EXPECT_FALSE(it.contains("alternation")) << it["iteration"];
  for (const char* f : {"results.json", "report.html", "sections.csv", "layout.svg", "convergence_mass.svg",
                        "sandwich/sections.csv", "sandwich/aft_fuselage_loads.csv", "sandwich/aft_root_histories.csv",
                        "sandwich/condensation/stiffness.mtx", "sandwich/condensation/mass_for_loads.mtx",
                        "sandwich/aft_fuselage_bending_moment_y_N_m.svg", "case.yaml", "study.sqlite",
                        "sandwich/load_factor_history.svg", "sandwich/aft_root_correlated_My_Fz.svg",
                        "iterations/sandwich-1.json"}) {
    EXPECT_TRUE(fs::exists(dir + "/full/" + f)) << f;
  }
  {
    // The report: every iteration linked to its entry, the wings' and tails' root loads, and no
    // My-Mx plot of a symmetric gust (Mx round-off) but a note saying why.
    const std::string report = flexmdo::read_text_file(dir + "/full/report.html");
    for (std::size_t k = 1; k <= c.iterations.size(); ++k) {
      const std::string file = "iterations/sandwich-" + std::to_string(k) + ".json";
      EXPECT_NE(report.find("href=\"" + file + "\""), std::string::npos) << file;
      EXPECT_EQ(nlohmann::json::parse(flexmdo::read_text_file(dir + "/full/" + file)), c.iterations[k - 1]);
    }
    for (const char* beam : {"right_wing", "left_wing", "right_horizontal_tail", "vertical_tail", "aft_fuselage"}) {
      EXPECT_NE(report.find("<td class=l>" + std::string(beam) + "</td>"), std::string::npos) << beam;
    }
    EXPECT_FALSE(fs::exists(dir + "/full/sandwich/aft_root_correlated_My_Mx.svg"));
    EXPECT_NE(report.find("no My against Mx plot at the aft root"), std::string::npos);
    // The load factor history starts at 1 g.
    const std::string nz = flexmdo::read_text_file(dir + "/full/sandwich/load_factor_history.svg");
    EXPECT_NE(nz.find("load factor n_z"), std::string::npos);
  }
  // Lose the last two steps as a kill would (each step is its own row), resume.
  fs::copy(dir + "/full/study.sqlite", dir + "/cut.sqlite");
  fs::create_directories(dir + "/resumed");
  fs::copy(dir + "/cut.sqlite", dir + "/resumed/study.sqlite");
  fs::copy(dir + "/full/case.yaml", dir + "/resumed/case.yaml");
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open((dir + "/resumed/study.sqlite").c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "DELETE FROM steps WHERE id IN (SELECT id FROM steps ORDER BY id DESC LIMIT 2)", nullptr,
                           nullptr, nullptr),
              SQLITE_OK);
    sqlite3_close(db);
  }
  const StudyResult resumed = run(dir + "/resumed/case.yaml", dir + "/resumed", true);
  EXPECT_EQ(resumed.counters.steps_computed, 2);
  EXPECT_EQ(resumed.counters.steps_recorded, 3 * static_cast<int>(c.iterations.size()) - 2);
  expect_same_design(full.results, resumed.results);
  // The folder now holds a study: run refuses it and says how to go on.
  try {
    run(case_path, dir + "/full");
    FAIL();
  } catch (const flexmdo::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("flexmdo-orchestrator resume " + dir + "/full"), std::string::npos) << e.what();
  }
  // A resume with another case refuses.
  std::ofstream(dir + "/changed.yaml") << flexmdo::read_text_file(case_path) << "\n# changed\n";
  EXPECT_THROW(run(dir + "/changed.yaml", dir + "/full", true), flexmdo::InvalidInput);
}

// The concepts' loops at once: every number of results.json as one concept
// after the other, the first loads (the same request for both) computed
// once, the calls really in flight together, each concept's per-section
// progress its own.
TEST(Study, ConceptsAtOnceGiveTheSameStudyAsOneAfterTheOther) {
  const std::string dir = temp_dir("at-once");
  const StudyCase c = read_study_case(flexmdo::testing::write_two_concept_case(dir));
  ASSERT_EQ(c.sections.runs.size(), 2u);
  auto study = [&](bool at_once, Counting& d) {
    StudySettings s;
    s.study_dir = dir + (at_once ? "/at-once" : "/serial");
    s.print = false;
    s.concepts_at_once = at_once;
    return run_study(c, s, d);
  };
  Counting serial_d, at_once_d;
  const StudyResult serial = study(false, serial_d);
  const StudyResult at_once = study(true, at_once_d);
  ASSERT_EQ(serial.concepts.size(), 2u);
  for (const auto& cs : serial.concepts) EXPECT_EQ(cs.verdict, Verdict::Converged) << cs.concept << ": " << cs.message;
  EXPECT_EQ(serial_d.most_in_flight(), 1);
  EXPECT_EQ(at_once_d.most_in_flight(), 2);
  // The same study: only which concept computed the shared first loads (and
  // so the order of the record's rows) may differ.
  expect_same_design(serial.results, at_once.results);
  EXPECT_EQ(at_once.counters.loads_calls, serial.counters.loads_calls);
  EXPECT_EQ(at_once.counters.steps_computed, serial.counters.steps_computed);
  EXPECT_EQ(at_once.counters.steps_repeated, 1);
  EXPECT_EQ(at_once.counters.panels_sized, serial.counters.panels_sized);
  int repeats = 0;
  for (const auto& cs : at_once.concepts) {
    const std::string source = cs.iterations.at(0)["loads"]["source"].get<std::string>();
    repeats += source.rfind("repeat of ", 0) == 0 ? 1 : 0;
  }
  EXPECT_EQ(repeats, 1);
  // Each listener heard its own concept's sections: the sandwich one
  // section an iteration, the stiffened concept its whole layout.
  const auto lines = at_once_d.progress_lines();
  ASSERT_EQ(lines.count("sandwich"), 1u);
  ASSERT_EQ(lines.count("stiffened"), 1u);
  std::size_t stiffened_sections = 0, sandwich_sections = 0;
  for (const auto& cs : at_once.concepts) {
    for (const auto& it : cs.iterations) {
      (cs.concept == "sandwich" ? sandwich_sections : stiffened_sections) += it["sections"]["count"].get<std::size_t>();
    }
  }
  EXPECT_EQ(lines.at("sandwich").size(), sandwich_sections);
  EXPECT_EQ(lines.at("stiffened").size(), stiffened_sections);
  EXPECT_GT(stiffened_sections, 3 * sandwich_sections);
}

// The kinked-wing example's sandwich concept sits on a ply-count boundary:
// its bottom panels need 2-ply facings under the loads the 3-ply design
// gives and 3 plies under those the 2-ply design gives, so the loop went
// 45.9, 49.1, 41.5, 49.2, 41.5, 49.2 kg and ended not converged. Once the
// designs alternate the sections carry the loads of both, and the study
// converges on the heavier design, which carries its own loads (the
// lighter one does not).
TEST(Study, TwoDesignsInTurnAreSizedForTheLoadsOfBothAndTheStudyConverges) {
  const std::string dir = temp_dir("alternate");
  const StudyResult r = run(sandwich_case(dir, "  max_iterations: 6\n  structural_mass_in_beam_kg: 100\n", "kinked-wing.yaml"),
                            dir + "/study");
  const auto& c = r.concepts.at(0);
  EXPECT_EQ(c.verdict, Verdict::Converged) << c.message;
  EXPECT_NE(c.message.find("alternate between two designs"), std::string::npos) << c.message;
  std::size_t told = 0;
  for (std::size_t k = 0; k < c.iterations.size(); ++k) {
    if (c.iterations[k].contains("alternation")) told = k + 1;
  }
  ASSERT_GE(told, 3u) << "no iteration told of two designs in turn";
  const auto mass = [&](std::size_t iteration) {
    return c.iterations.at(iteration - 1)["sections"]["total_mass_kg"].get<double>();
  };
  EXPECT_EQ(c.iterations[told - 1]["alternation"]["iterations"], nlohmann::json({told - 2, told - 1, told}));
  // Two designs apart by more than 10 %, the first and the last of the three alike.
  EXPECT_GT(std::abs(mass(told) - mass(told - 1)), 0.1 * mass(told));
  EXPECT_LT(std::abs(mass(told) - mass(told - 2)), 0.01 * mass(told));
  // Every iteration after it carries the loads of both.
  ASSERT_GT(c.iterations.size(), told);
  for (std::size_t k = told + 1; k <= c.iterations.size(); ++k) {
    EXPECT_EQ(c.iterations[k - 1]["sections"]["also_sized_for"],
              nlohmann::json({"the loads of iteration " + std::to_string(told - 1),
                              "the loads of iteration " + std::to_string(told)}));
  }
  // The converged design is the heavier of the two.
  const double heavier = std::max(mass(told), mass(told - 1));
  EXPECT_NEAR(mass(c.iterations.size()), heavier, 0.01 * heavier);
  EXPECT_TRUE(c.iterations.back()["stability"]["stable"].get<bool>());
  // Told at the last iteration the study allows: not converged, and the
  // message says why and what would let the sections carry both.
  const std::string last = std::to_string(told);
  const StudyResult cut = run(sandwich_case(dir, "  max_iterations: " + last + "\n  structural_mass_in_beam_kg: 100\n",
                                            "kinked-wing.yaml"),
                              dir + "/cut");
  const auto& d = cut.concepts.at(0);
  EXPECT_EQ(d.verdict, Verdict::NotConverged) << d.message;
  EXPECT_NE(d.message.find("alternate between two designs"), std::string::npos) << d.message;
  EXPECT_NE(d.message.find("study.max_iterations ends the study before the sections could carry the loads of both"),
            std::string::npos)
      << d.message;
}

TEST(Study, LoadsAreReusedWhenTheStructureHardlyChanges) {
  const std::string dir = temp_dir("reuse");
  // A 50 % tolerance: after the first condensation the aircraft changes by
  // more than that (beam sections -> condensed: 51 % in frequency, 11 times
  // the tip compliance), after the second by less (6 % and 36 %).
  const StudyResult r = run(sandwich_case(dir, "  loads_reuse_tolerance: 0.5\n  structural_mass_in_beam_kg: 100\n"),
                            dir + "/study");
  const auto& c = r.concepts.at(0);
  EXPECT_EQ(c.verdict, Verdict::Converged) << c.message;
  EXPECT_GE(r.counters.loads_reused, 1);
  EXPECT_EQ(r.counters.loads_calls + r.counters.loads_reused, static_cast<int>(c.iterations.size()));
  const auto& last = c.iterations.back();
  EXPECT_TRUE(last["loads"]["reused"].get<bool>());
  // Same loads, same request: the sizing and condensation are repeats, not recomputed.
  EXPECT_EQ(last["sections"]["source"].get<std::string>().rfind("repeat of sandwich iteration", 0), 0u);
  EXPECT_DOUBLE_EQ(last["convergence"]["mass_change"].get<double>(), 0.0);
  const auto& before = c.iterations[c.iterations.size() - 2]["structure_change"];
  EXPECT_LT(std::max(before["frequency_change"].get<double>(), before["stiffness_change"].get<double>()), 0.5);
}

// Loads that moved less than study.layout_search_tolerance since the last
// layout: the sections take that layout's pitches without a search (their
// panels sized again, every one feasible), far fewer panels sized; with 0,
// every iteration searches. The stiffened concept on the two-concept test's
// coarse pitch search, five iterations.
TEST(Study, LoadsThatBarelyMovedKeepTheLastLayoutWithoutAPitchSearch) {
  const std::string dir = temp_dir("keep-layout");
  auto study = [&](const std::string& tolerance) {
    const std::string d = dir + "/" + tolerance;
    fs::create_directories(d);
    const std::string path = flexmdo::testing::write_example_case(
        d,
        "  concepts: [stiffened]\n  structural_mass_in_beam_kg: 100\n  max_iterations: 5\n  mass_tolerance: 1.0e-6\n"
        "  layout_search_tolerance: " + tolerance + "\n",
        "\n  min_frame_pitch_m: 0.1\n",
        "\n  min_frame_pitch_m: 0.8\n  search: {scan_points: 3, refine_evaluations: 0, max_stiffness_iterations: 2}\n");
    return run(path, d + "/study");
  };
  // Five iterations (a mass tolerance of 1e-6 is never met): the later
  // ones see loads that moved little.
  const StudyResult kept = study("0.05"), searched = study("0");
  const auto& k = kept.concepts.at(0).iterations;
  const auto& s = searched.concepts.at(0).iterations;
  int kept_iterations = 0;
  for (std::size_t i = 1; i < k.size(); ++i) {
    const auto& sec = k[i]["sections"];
    const double change = sec["load_change_since_last"].get<double>();
    EXPECT_GE(change, 0.0);
    EXPECT_EQ(sec["layout_kept_without_search"].get<bool>(), change < 0.05) << "iteration " << i + 1;
    if (!sec["layout_kept_without_search"].get<bool>()) continue;
    ++kept_iterations;
    EXPECT_EQ(sec["pitches_not_searched"].get<int>(), sec["count"].get<int>()) << "iteration " << i + 1;
    EXPECT_EQ(sec["lengths_m"], k[i - 1]["sections"]["lengths_m"]) << "iteration " << i + 1;
    EXPECT_TRUE(sec["feasible"].get<bool>());
  }
  ASSERT_GE(kept_iterations, 1) << "no iteration kept its layout: the test checks nothing";
  for (std::size_t i = 1; i < s.size(); ++i) {
    EXPECT_FALSE(s[i]["sections"]["layout_kept_without_search"].get<bool>());
    EXPECT_EQ(s[i]["sections"]["pitches_not_searched"].get<int>(), 0);
  }
  // Only the kept iterations differ: the same first iteration, fewer panels sized after it.
  EXPECT_EQ(k[0]["sections"]["panels_sized"], s[0]["sections"]["panels_sized"]);
  EXPECT_LT(kept.counters.panels_sized, searched.counters.panels_sized);
}

// A Nastran aircraft closes the loop on its aft chain (GRIDs 1, 201 ..
// 210 of stick-aircraft.bdf): the first loads see the deck's own aft
// fuselage, every later one the condensed structure; the mass the loads
// get is the deck's masses on the aft GRIDs (summed here from the deck
// itself) less the 100 kg structural share plus the condensed structure.
TEST(Study, ANastranAircraftClosesTheLoopOnItsAftChain) {
  const std::string dir = temp_dir("nastran");
  const std::string src = std::getenv("FLEXMDO_SOURCE_DIR");
  const StudyResult r = run(flexmdo::testing::write_stick_case(
                                dir, "  concepts: [sandwich]\n  max_iterations: 6\n  structural_mass_in_beam_kg: 100\n"),
                            dir + "/study");
  const auto& c = r.concepts.at(0);
  EXPECT_EQ(c.verdict, Verdict::Converged) << c.message;
  ASSERT_GE(c.iterations.size(), 2u);
  EXPECT_EQ(c.iterations[0]["loads"]["aft_fuselage_matrices_source"], "Nastran bulk data");
  EXPECT_EQ(c.iterations[1]["loads"]["aft_fuselage_matrices_source"], "flexmdo-condensation");
  EXPECT_TRUE(c.iterations.back()["stability"]["stable"].get<bool>());
  double aft_grids_kg = 0;
  const flexmdo::loads::StickModel deck = flexmdo::loads::read_bulk_data(src + "/examples/stick-aircraft.bdf");
  for (const auto& m : deck.masses) aft_grids_kg += (m.node >= 201 && m.node <= 210) ? m.mass_kg : 0.0;
  EXPECT_GT(aft_grids_kg, 1000);
  // (The condensed mass on the labels is the design's structure less what
  // sits at the held root and what the shell's consistent mass puts
  // elsewhere: within 15 % of it, where one GRID's mass, 31 kg or more,
  // counted wrongly would be far outside.)
  for (const auto& it : c.iterations) {
    if (!it.contains("condensation")) continue;
    const double structure = it["condensation"]["structural_mass_kg"].get<double>();
    EXPECT_NEAR(it["condensation"]["aft_fuselage_mass_for_loads_kg"].get<double>(), aft_grids_kg - 100 + structure,
                0.15 * structure);
  }
  // The condensed aft fuselage is another structure: the aircraft's first
  // elastic frequency moves between the first loads and the second.
  const double f1 = c.iterations[0]["loads"]["frequencies_hz"][0].get<double>();
  const double f2 = c.iterations[1]["loads"]["frequencies_hz"][0].get<double>();
  EXPECT_GT(std::abs(f2 / f1 - 1), 0.05) << f1 << " Hz -> " << f2 << " Hz";
  // The folder holds the deck its case.yaml names, so it resumes alone:
  // every step from the record, the same design.
  EXPECT_TRUE(fs::exists(dir + "/study/" + kStudyDeckFile));
  EXPECT_NE(flexmdo::read_text_file(dir + "/study/case.yaml").find(std::string("nastran_bulk_data: ") + kStudyDeckFile),
            std::string::npos);
  const StudyResult again = run(dir + "/study/case.yaml", dir + "/study", true);
  EXPECT_EQ(again.counters.steps_computed, 0);
  expect_same_design(r.results, again.results);
}

TEST(Study, TheDeckKeyOfACaseIsRenamedInPlace) {
  const std::string block = "aircraft:\n  name: a  # the deck\n  nastran_bulk_data: ../decks/jet.bdf   # comment\n  x: 1\n";
  EXPECT_TRUE(case_names_deck(block));
  EXPECT_EQ(case_text_naming_deck(block, "aircraft.bdf", "c.yaml"),
            "aircraft:\n  name: a  # the deck\n  nastran_bulk_data: aircraft.bdf   # comment\n  x: 1\n");
  EXPECT_EQ(case_text_naming_deck("aircraft: {nastran_bulk_data: 'my deck.bdf', reference_grid: 1}", "aircraft.bdf", "c"),
            "aircraft: {nastran_bulk_data: aircraft.bdf, reference_grid: 1}");
  EXPECT_FALSE(case_names_deck("aircraft:\n  name: a\n"));
  try {
    case_text_naming_deck("aircraft:\n  name: a\n", "aircraft.bdf", "c.yaml");
    FAIL();
  } catch (const flexmdo::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("c.yaml: the key nastran_bulk_data appears 0 times"), std::string::npos) << e.what();
  }
}

TEST(Study, BadStudyKeysAndAnImpossibleStructuralShareAreNamed) {
  const std::string dir = temp_dir("bad");
  try {
    read_study_case(sandwich_case(dir, "  mass_tolerance: 2\n"));
    FAIL();
  } catch (const flexmdo::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("study.mass_tolerance = 2 is outside (0, 1)"), std::string::npos) << e.what();
  }
  try {
    read_study_case(sandwich_case(dir, "  layout_search_tolerance: 0.06\n"));
    FAIL();
  } catch (const flexmdo::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("layout_search_tolerance = 0.06"), std::string::npos) << e.what();
  }
  try {
    read_study_case(sandwich_case(dir, "  max_iteration: 3\n"));
    FAIL();
  } catch (const flexmdo::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key 'max_iteration' in study"), std::string::npos) << e.what();
  }
  std::string text = flexmdo::read_text_file(sandwich_case(dir, ""));
  text = std::regex_replace(text, std::regex("concepts: \\[sandwich\\]"), "concepts: [sandwich, honeycomb]");
  std::ofstream(dir + "/two.yaml") << text;
  try {
    read_study_case(dir + "/two.yaml");
    FAIL();
  } catch (const flexmdo::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("study.concepts names 'honeycomb'"), std::string::npos) << e.what();
  }
  // More structure than the beam weighs: the concept fails, naming the key; nothing is lost.
  const StudyResult r = run(sandwich_case(dir, "  structural_mass_in_beam_kg: 1.0e6\n"), dir + "/study");
  EXPECT_EQ(r.concepts.at(0).verdict, Verdict::Failed);
  EXPECT_NE(r.concepts[0].message.find("study.structural_mass_in_beam_kg = 1000000 is outside [0, "),
            std::string::npos)
      << r.concepts[0].message;
  EXPECT_TRUE(fs::exists(dir + "/study/results.json"));
}
