#include "study.hpp"
#include "flexmdo/translate/section.hpp"
#include "flexmdo/translate/loads.hpp"

#include "loads_node.hpp"

#include "flexmdo/loads/analysis.hpp"
#include "flexmdo/loads/bulk_data.hpp"
#include "flexmdo/loads/case_file.hpp"
#include "flexmdo/loads/structure.hpp"
#include "flexmdo/dds/request_reply.hpp"
#include "flexmdo/dds/validate.hpp"
#include "flexmdo/translate/idl.hpp"
#include "flexmdo/util/checksum.hpp"
#include "flexmdo/util/clock.hpp"
#include "flexmdo/util/errors.hpp"
#include "flexmdo/util/memory.hpp"
#include "flexmdo/util/yaml_reader.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>

namespace flexmdo::orchestrator {

namespace fs = std::filesystem;

// ---------------------------------------------------------------- the case

namespace {
// The key and its value: plain, or quoted (block or flow style).
const std::regex kDeckKey(R"((nastran_bulk_data\s*:[ \t]*)("[^"\n]*"|'[^'\n]*'|[^\s,}#]+))");
}  // namespace

bool case_names_deck(const std::string& text) { return std::regex_search(text, kDeckKey); }

std::string case_text_naming_deck(const std::string& text, const std::string& deck_file, const std::string& where) {
  const auto begin = std::sregex_iterator(text.begin(), text.end(), kDeckKey);
  const auto count = std::distance(begin, std::sregex_iterator());
  if (count != 1) {
    throw InvalidInput(where + ": the key nastran_bulk_data appears " + std::to_string(count) +
                       " times in the case's text; a Nastran aircraft names its deck once (aircraft.nastran_bulk_data)");
  }
  const std::smatch m = *begin;
  return text.substr(0, m.position(2)) + deck_file + text.substr(m.position(2) + m.length(2));
}

StudyCase read_study_case(const std::string& path) {
  StudyCase c;
  c.path = path;
  c.text = read_text_file(path);
  // Parsed once, the aircraft read once; every discipline gets its part.
  const YAML::Node root = load_yaml(c.text, path);
  c.aircraft = loads::read_case_yaml(root, path);
  c.sections = section::read_section_case(root, c.aircraft, path);
  c.condensation = condensation::request_from_case(root, loads::aft_fuselage_stations_m(c.aircraft), path);
  if (root["study"]) {
    MapReader r(root["study"], "study", path);
    StudyOptions& o = c.options;
    if (r.has("concepts")) {
      const YAML::Node list = r.child("concepts");
      if (!list.IsSequence()) r.fail(list, "study.concepts must be a list, e.g. [sandwich, stiffened]");
      for (std::size_t i = 0; i < list.size(); ++i) o.concepts.push_back(list[i].as<std::string>());
    }
    o.max_iterations = static_cast<int>(r.number("max_iterations", o.max_iterations));
    o.mass_tolerance = r.number("mass_tolerance", o.mass_tolerance);
    o.root_load_tolerance = r.number("root_load_tolerance", o.root_load_tolerance);
    o.layout_tolerance_m = r.number("layout_tolerance_m", o.layout_tolerance_m);
    o.layout_keep_tolerance = r.number("layout_keep_tolerance", o.layout_keep_tolerance);
    o.layout_search_tolerance = r.number("layout_search_tolerance", o.layout_search_tolerance);
    o.loads_reuse_tolerance = r.number("loads_reuse_tolerance", o.loads_reuse_tolerance);
    o.structural_mass_in_beam_kg = r.number("structural_mass_in_beam_kg", o.structural_mass_in_beam_kg);
    o.frequency_count = static_cast<int>(r.number("frequency_count", o.frequency_count));
  }
  try {
    validate(c.options, "");
  } catch (const InvalidInput& e) {
    throw InvalidInput(locate_message(root["study"] ? root["study"] : root, path, e.what()));
  }
  if (!c.options.concepts.empty()) {
    std::vector<section::SectionOptions> runs;
    for (const auto& name : c.options.concepts) {
      const auto it = std::find_if(c.sections.runs.begin(), c.sections.runs.end(),
                                   [&](const auto& o) { return name == section::concept_name(o.concept); });
      if (it == c.sections.runs.end()) {
        std::string have;
        for (const auto& o : c.sections.runs) have += std::string(have.empty() ? "" : ", ") + section::concept_name(o.concept);
        throw InvalidInput(path + ": study.concepts names '" + name + "' but sections.concepts has only: " + have);
      }
      runs.push_back(*it);
    }
    c.sections.runs = runs;
  }
  return c;
}

// ------------------------------------------------------- helpers of the loop

namespace {

template <class PS>
std::vector<unsigned char> to_cdr(const typename PS::type& value) {
  PS type;
  auto* data = const_cast<typename PS::type*>(&value);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
  if (!type.serialize(data, &payload)) throw std::runtime_error("could not serialize a " + std::string(type.getName()));
  return {payload.data, payload.data + payload.length};
}

template <class PS>
typename PS::type from_cdr(const std::vector<unsigned char>& bytes, const std::string& what) {
  PS type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  typename PS::type value;
  if (!type.deserialize(&payload, &value)) throw std::runtime_error("the study record's " + what + " does not deserialize");
  return value;
}

// The request's content without its header: what decides the reply.
template <class PS>
std::uint64_t request_hash(typename PS::type request) {
  request.header(flexmdo::Header{});
  const auto bytes = to_cdr<PS>(request);
  return fnv1a(bytes.data(), bytes.size());
}

std::string served_by(const flexmdo::Header& h) { return h.sender_implementation() + " (" + h.sender_instance() + ")"; }

std::string code_name(flexmdo::ReplyCode c) {
  switch (c) {
    case REPLY_OK: return "ok";
    case REPLY_ACCEPTED: return "accepted";
    case REPLY_INVALID_REQUEST: return "invalid request";
    case REPLY_INFEASIBLE: return "infeasible";
    case REPLY_FAILED: return "failed";
    case REPLY_PROGRESS: return "in progress";
  }
  return "?";
}

std::vector<double> elastic_frequencies_hz(const loads::Aircraft& aircraft) {
  const loads::LinearModel model(aircraft);
  std::vector<double> f;
  for (const auto& m : loads::free_modes(model)) if (m.frequency_hz > 0.05) f.push_back(m.frequency_hz);
  return f;
}

nlohmann::json loads_json(const domain::InternalLoads& r) {
  nlohmann::json j;
  for (int c = 0; c < domain::kLoadComponents; ++c) {
    const auto q = static_cast<domain::LoadComponent>(c);
    j[domain::kLoadKey[q]] = r[q];
  }
  return j;
}

class Clock {
 public:
  double elapsed_s() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }

 private:
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

// The loop of one study: the record, the counters, the progress.
class Loop {
 public:
  Loop(const StudyCase& c, const StudySettings& s, Disciplines& d, StudyRecord& record, StudyResult& result)
      : case_(c), settings_(s), disciplines_(d), record_(record), result_(result) {}

  /// Runs one concept's loop into `out`, whose concept name is set (what was
  /// computed stays there when it throws; it is then marked failed, naming the error).
  void run_concept(const section::SectionOptions& run, ConceptStudy& out);

 private:
  void run_concept(const section::SectionOptions& run, ConceptStudy& out, std::unique_lock<std::mutex>& lock);
  // f() with mutex_ released: work on this concept's own data only.
  template <class F>
  auto unlocked(std::unique_lock<std::mutex>& lock, F&& f) {
    lock.unlock();
    struct Relock {
      std::unique_lock<std::mutex>& lock;
      ~Relock() { lock.lock(); }
    } relock{lock};
    return f();
  }
  // One concept's loop state across its iterations, and the values one
  // iteration's steps hand each other.
  struct ConceptState {
    std::unique_lock<std::mutex>* lock = nullptr;  // on mutex_, held by this concept's thread
    loads::MatrixOverride own;           // the aft fuselage as the beam model has it
    std::vector<int> heave_rows;         // its TZ rows (the non-structural mass is added there)
    std::vector<int> tip_rows;           // the tip's TY, TZ, RX (the loads reuse watches their stiffness)
    loads::Aircraft aircraft;            // the aircraft the next loads call gets
    Eigen::MatrixXd used_stiffness;      // of the loads in use
    std::vector<double> used_frequencies;
    flexmdo::LoadsReply loads;
    int loads_iteration = -1;
    bool reuse_loads = false;
    std::vector<IterationState> designs;  // every iteration's, the last one's last
    const IterationState* previous() const { return designs.empty() ? nullptr : &designs.back(); }
    // this iteration
    domain::InternalLoads root;
    flexmdo::SectionDesign design;
    IterationState state;
    domain::StructuralMatrices condensed;
    Eigen::MatrixXd mass_for_loads;
    MatrixCheck mcheck;
    bool stable = false;
    // Two designs in turn (designs_alternate over `designs`, docs/orchestrator.md)
    std::vector<section::LoadTable> tables;            // every iteration's own loads
    std::vector<section::LoadTable> also_sized_for;    // once designs alternate: the loads of both
    std::string alternation;                           // what was said of it
    std::size_t sized_for_last = 0;                    // also_sized_for's size at the last section request
  };
  bool loads_step(ConceptState& s, ConceptStudy& out, int k, nlohmann::json& it);
  bool sections_step(ConceptState& s, const section::SectionOptions& run, ConceptStudy& out, int k, nlohmann::json& it);
  bool condensation_step(ConceptState& s, ConceptStudy& out, int k, nlohmann::json& it);
  bool convergence_step(ConceptState& s, ConceptStudy& out, int k, nlohmann::json& it, const Clock& iteration_clock);
  /// Ends the concept's loop with verdict v (false, for `return fail(...)`).
  bool fail(ConceptStudy& out, Verdict v, const std::string& message);
  /// Keeps iteration k's section layout (from `design`, when it is that iteration's) for the summary.
  void remember_layout(const ConceptStudy& out, const flexmdo::SectionDesign& design, int k);

  // A step: taken from the record when its request was completed before,
  // otherwise computed and recorded. `source` says which.
  // Called with mutex_ held; released while the discipline computes. A
  // request another concept has in flight is waited for, not sent twice.
  template <class ReqPS, class RepPS, class Call>
  typename RepPS::type step(const std::string& discipline, const std::string& concept, int iteration,
                            const typename ReqPS::type& request, Call&& call, nlohmann::json& entry,
                            std::unique_lock<std::mutex>& lock) {
    const std::uint64_t hash = request_hash<ReqPS>(request);
    const std::string key = discipline + std::to_string(hash);
    step_done_.wait(lock, [&] { return in_flight_.count(key) == 0; });
    if (auto recorded = record_.find(discipline, hash)) {
      const bool repeat = session_.count(key) != 0;
      (repeat ? result_.counters.steps_repeated : result_.counters.steps_recorded)++;
      const std::string of = recorded->concept + " iteration " + std::to_string(recorded->iteration + 1);
      entry["source"] = repeat ? "repeat of " + of : "study record (" + of + ")";
      entry["served_by"] = recorded->served_by;
      entry["wall_time_s"] = recorded->wall_time_s;
      return from_cdr<RepPS>(recorded->reply, discipline + " reply of " + of);
    }
    in_flight_.insert(key);
    struct Landed {  // however the call ends, the key leaves in_flight_ (under the lock)
      Loop& loop;
      const std::string& key;
      ~Landed() {
        loop.in_flight_.erase(key);
        loop.step_done_.notify_all();
      }
    } landed{*this, key};
    const Clock clock;
    typename RepPS::type reply = unlocked(lock, [&] { return call(request); });
    const double seconds = clock.elapsed_s();
    entry["source"] = "computed";
    entry["served_by"] = served_by(reply.header());
    entry["wall_time_s"] = seconds;
    ++result_.counters.steps_computed;
    const auto code = reply.status().code();
    if (code == REPLY_OK || code == REPLY_INFEASIBLE) {
      RecordedStep r;
      r.discipline = discipline;
      r.concept = concept;
      r.iteration = iteration;
      r.request_hash = hash;
      r.reply = to_cdr<RepPS>(reply);
      r.served_by = served_by(reply.header());
      r.wall_time_s = seconds;
      record_.add(r);
      session_.insert(key);
    }
    return reply;
  }

  // A progress line on the terminal and, when `publish`, a StudyProgress sample.
  // Any thread, with or without mutex_.
  void say(const std::string& concept, int iteration, const std::string& discipline, const std::string& text,
           int sections_done = 0, bool publish = true) {
    std::lock_guard<std::mutex> said(say_mutex_);
    if (settings_.print) {
      std::printf("[%7.1f s] %-9s it %d  %-13s %s\n", clock_.elapsed_s(), concept.c_str(), iteration + 1,
                  discipline.c_str(), text.c_str());
      std::fflush(stdout);
    }
    if (!publish) return;
    flexmdo::StudyProgress p;
    p.study_id(result_.study_id);
    p.outer_iteration(iteration);
    p.discipline(discipline);
    p.phase(concept + ": " + text);
    p.sections_done(sections_done);
    p.sections_total(-1);
    p.elapsed_s(clock_.elapsed_s());
    p.finished(false);
    p.time_stamp_unix_ns(unix_time_ns());
    disciplines_.progress(p);
  }

  flexmdo::Header header(int iteration) const {
    flexmdo::Header h;
    h.study_id(result_.study_id);
    h.outer_iteration(iteration);
    return h;
  }

  const StudyCase& case_;
  const StudySettings& settings_;
  Disciplines& disciplines_;
  StudyRecord& record_;
  StudyResult& result_;
  std::set<std::string> session_;
  Clock clock_;
  // The concepts' loops run at once, one thread each (StudySettings::
  // concepts_at_once). mutex_ guards everything here and every concept's
  // ConceptStudy; a loop holds it except while a discipline computes.
  std::mutex mutex_;
  std::condition_variable step_done_;
  std::set<std::string> in_flight_;  // steps being computed (discipline + hash)
  std::mutex say_mutex_;             // the terminal and the progress topic
  /// Per concept (result_.concepts' order), per iteration: the section
  /// layout designed in it, for the study summary.
  std::vector<std::vector<std::vector<flexmdo::SectionSummary>>> layouts_;

 public:
  /// The study's history so far as one StudySummary sample (DDS: on
  /// flexmdo/study/summary), and the same once more when it ends.
  void publish_summary(bool finished, const std::string& verdict);
};

void Loop::run_concept(const section::SectionOptions& run, ConceptStudy& out) {
  std::unique_lock<std::mutex> lock(mutex_);
  try {
    run_concept(run, out, lock);
  } catch (const std::exception& e) {
    // A service missing, a bad reply...: this concept fails, naming it;
    // what it computed stays in results.json and the study record.
    out.verdict = Verdict::Failed;
    out.message = e.what();
    // The step that failed left its member empty (null): drop it, so the
    // outputs see only what was computed.
    for (auto& it : out.iterations) {
      for (auto m = it.begin(); m != it.end();) m = m->is_null() ? it.erase(m) : std::next(m);
    }
    if (settings_.print) {
      std::lock_guard<std::mutex> said(say_mutex_);
      std::printf("  %s: FAILED: %s\n", out.concept.c_str(), e.what());
      std::fflush(stdout);
    }
  }
}

void Loop::run_concept(const section::SectionOptions& run, ConceptStudy& out, std::unique_lock<std::mutex>& lock) {
  ConceptState s;
  s.lock = &lock;
  // The aft fuselage as the beam model has it: the first loads call, and the
  // non-structural mass the condensed structure is added to.
  s.own = unlocked(lock, [&] { return loads::LinearModel(case_.aircraft).aft_fuselage_matrices(); });
  for (std::size_t i = 0; i < s.own.labels.size(); ++i) {
    if (s.own.labels[i].kind == loads::DofKind::TranslationZ) s.heave_rows.push_back(static_cast<int>(i));
  }
  // The static stiffness the loads reuse watches: the tip's TY, TZ and RX.
  for (std::size_t i = 0; i < s.own.labels.size(); ++i) {
    const auto& l = s.own.labels[i];
    if (l.station_id == s.own.labels.back().station_id &&
        (l.kind == loads::DofKind::TranslationY || l.kind == loads::DofKind::TranslationZ ||
         l.kind == loads::DofKind::RotationX)) {
      s.tip_rows.push_back(static_cast<int>(i));
    }
  }
  s.aircraft = case_.aircraft;   // the aircraft the next loads call gets
  s.used_stiffness = s.own.stiffness;
  s.used_frequencies = unlocked(lock, [&] { return elastic_frequencies_hz(s.aircraft); });
  for (int k = 0; k < case_.options.max_iterations; ++k) {
    const Clock iteration_clock;
    out.iterations.push_back({{"iteration", k + 1}});
    nlohmann::json& it = out.iterations.back();  // filled as the steps complete
    const bool go_on = loads_step(s, out, k, it) && sections_step(s, run, out, k, it) &&
                       condensation_step(s, out, k, it) && convergence_step(s, out, k, it, iteration_clock);
    remember_layout(out, s.design, k);
    publish_summary(false, "");
    if (!go_on) return;
  }
  say(out.concept, static_cast<int>(out.iterations.size()) - 1, "orchestrator",
      std::string(verdict_name(out.verdict)) + ": " + out.message);
}

void Loop::remember_layout(const ConceptStudy& out, const flexmdo::SectionDesign& design, int k) {
  const std::size_t c = static_cast<std::size_t>(&out - result_.concepts.data());
  if (layouts_.size() <= c) layouts_.resize(c + 1);
  auto& per_iteration = layouts_[c];
  per_iteration.resize(static_cast<std::size_t>(k) + 1);
  const auto& it = out.iterations.back();
  if (!it.contains("sections") || !it["sections"].contains("count")) return;  // no design this iteration
  std::vector<flexmdo::SectionSummary>& layout = per_iteration[static_cast<std::size_t>(k)];
  layout.clear();
  for (const auto& r : design.sections()) {
    flexmdo::SectionSummary x;
    x.section_index(r.section_index());
    x.start_station_m(r.start_station_m());
    x.length_m(r.frame_pitch_m());
    x.mass_per_length_kg_per_m(r.mass_per_length_kg_per_m());
    x.half_width_m(r.half_width_m());
    x.half_height_m(r.half_height_m());
    x.feasible(r.feasible());
    x.limiting(r.limiting());
    layout.push_back(std::move(x));
  }
}

void Loop::publish_summary(bool finished, const std::string& verdict) {
  auto number = [](const nlohmann::json& j, std::initializer_list<const char*> path) {
    const nlohmann::json* at = &j;
    for (const char* key : path) {
      if (!at->is_object() || !at->contains(key)) return 0.0;
      at = &(*at)[key];
    }
    return at->is_number() ? at->get<double>() : 0.0;
  };
  flexmdo::StudySummary sum;
  sum.study_id(result_.study_id);
  sum.case_name(case_.path);
  sum.finished(finished);
  sum.verdict(verdict);
  sum.elapsed_s(clock_.elapsed_s());
  for (std::size_t c = 0; c < result_.concepts.size(); ++c) {
    const ConceptStudy& cs = result_.concepts[c];
    flexmdo::ConceptSummary x;
    x.concept(cs.concept);
    x.verdict(verdict_name(cs.verdict));
    x.message(cs.message);
    for (std::size_t k = 0; k < cs.iterations.size(); ++k) {
      const nlohmann::json& it = cs.iterations[k];
      flexmdo::IterationSummary i;
      i.outer_iteration(static_cast<int>(k));
      i.structural_mass_kg(number(it, {"sections", "total_mass_kg"}));
      i.root_bending_moment_y_N_m(number(it, {"loads", "design_root_loads", "bending_moment_y_N_m"}));
      i.root_shear_z_N(number(it, {"loads", "design_root_loads", "shear_z_N"}));
      i.root_axial_N(number(it, {"loads", "design_root_loads", "shear_x_N"}));
      i.mass_change(number(it, {"convergence", "mass_change"}));
      i.root_load_change(number(it, {"convergence", "root_load_change"}));
      i.converged(it.contains("convergence") && it["convergence"].value("converged", false));
      i.stable(it.contains("stability") && it["stability"].value("stable", false));
      if (it.contains("convergence")) i.convergence(it["convergence"].value("summary", ""));
      if (it.contains("loads") && it["loads"].contains("frequencies_hz")) {
        i.frequencies_hz(it["loads"]["frequencies_hz"].get<std::vector<double>>());
      }
      if (c < layouts_.size() && k < layouts_[c].size()) i.sections(layouts_[c][k]);
      x.iterations().push_back(std::move(i));
    }
    sum.concepts().push_back(std::move(x));
  }
  sum.time_stamp_unix_ns(unix_time_ns());
  disciplines_.summary(sum);
}

bool Loop::fail(ConceptStudy& out, Verdict v, const std::string& message) {
  out.verdict = v;
  out.message = message;
  say(out.concept, std::max(0, static_cast<int>(out.iterations.size()) - 1), "orchestrator",
      std::string(verdict_name(v)) + ": " + message);
  return false;
}

// The loads of iteration k: a call, or the last ones again when the structure
// barely changed; the design root loads from them.
bool Loop::loads_step(ConceptState& s, ConceptStudy& out, int k, nlohmann::json& it) {
  const std::string& concept = out.concept;
  const flexmdo::LoadSet& set = s.loads.load_set();
  if (!s.reuse_loads) {
    flexmdo::LoadsRequest request = translate::to_idl(s.aircraft);
    request.header(header(k));
    say(concept, k, "loads", "analysing (aft fuselage: " +
                                 (s.aircraft.aft_fuselage_override ? s.aircraft.aft_fuselage_override->source
                                                                 : std::string("beam sections")) + ")");
    s.loads = step<LoadsRequestPubSubType, LoadsReplyPubSubType>(
        "loads", concept, k, request, [&](const auto& r) { return disciplines_.loads(r); }, it["loads"], *s.lock);
    if (it["loads"]["source"].get<std::string>().rfind("repeat", 0) != 0) ++result_.counters.loads_calls;
    s.loads_iteration = k;
    if (s.loads.status().code() != REPLY_OK) {
      return fail(out, Verdict::Failed, "the loads service answered " + code_name(s.loads.status().code()) + ": " +
                                       s.loads.status().message());
    }
    it["loads"]["reused"] = false;
  } else {
    ++result_.counters.loads_reused;
    it["loads"] = {{"reused", true}, {"reused_from_iteration", s.loads_iteration + 1}};
    say(concept, k, "loads", "reused from iteration " + std::to_string(s.loads_iteration + 1) +
                                 " (the structure changed less than study.loads_reuse_tolerance)");
  }
  s.root = design_root_loads(set);
  it["loads"]["stable"] = set.stable();
  it["loads"]["max_real_eigenvalue_per_s"] = set.max_real_eigenvalue_per_s();
  it["loads"]["aft_fuselage_matrices_source"] = set.aft_fuselage_matrices_source();
  it["loads"]["frequencies_hz"] = std::vector<double>(
      set.frequencies_hz().begin(), set.frequencies_hz().begin() + std::min<std::size_t>(8, set.frequencies_hz().size()));
  it["loads"]["design_root_loads"] = loads_json(s.root);
  {
    char line[200];
    std::snprintf(line, sizeof line, "%s, root My %.4g N m, Fz %.4g N, Mx %.4g N m", set.stable() ? "stable" : "UNSTABLE",
                  s.root.my_N_m, s.root.fz_N, s.root.mx_N_m);
    say(concept, k, "loads", line);
  }
  return true;
}

// The sections sized for the loads (the last layout preferred).
bool Loop::sections_step(ConceptState& s, const section::SectionOptions& run, ConceptStudy& out, int k, nlohmann::json& it) {
  const std::string& concept = out.concept;
  const flexmdo::LoadSet& set = s.loads.load_set();
  // The last layout as the preferred one: kept where it is as good within
  // the tie tolerance, so the layout settles (docs/orchestrator.md).
  // With reused loads the request is the last one again (a repeat).
  flexmdo::SectionRequest srequest;
  s.tables.push_back(section::load_table_of(set, "the loads of iteration " + std::to_string(s.loads_iteration + 1)));
  // Where two designs came in turn, the sections also carry the loads that
  // both of them gave; the design root loads the convergence test compares
  // are then those of every table the sections were sized for.
  section::LoadTable table = s.tables.back();
  domain::LoadVector root = s.root.vector().cwiseAbs();
  for (const auto& more : s.also_sized_for) {
    table = section::merge_load_tables(table, more);
    root = root.cwiseMax(section::design_loads_at(more, more.station_m.front()));
    it["sections"]["also_sized_for"].push_back(more.source);
  }
  if (s.reuse_loads && out.has_design && s.sized_for_last == s.also_sized_for.size()) {
    srequest = out.section_request;
  } else {
    section::SectionOptions options = run;
    if (s.previous()) options.preferred_frame_pitch_m = s.previous()->section_lengths_m;
    options.preferred_pitch_tolerance = case_.options.layout_keep_tolerance;
    // Loads that barely moved since the last layout was sized: that layout
    // without a pitch search (docs/orchestrator.md). Not where two designs
    // came in turn: their sections carry more than one aircraft's loads.
    if (s.previous() && s.tables.size() >= 2 && s.also_sized_for.empty()) {
      const double change = section::load_table_change(s.tables[s.tables.size() - 2], s.tables.back());
      options.keep_preferred_layout = change < case_.options.layout_search_tolerance;
      it["sections"]["load_change_since_last"] = change;
      it["sections"]["layout_kept_without_search"] = options.keep_preferred_layout;
      if (options.keep_preferred_layout) {
        char line[200];
        std::snprintf(line, sizeof line,
                      "the loads moved %.2e since the last layout (below study.layout_search_tolerance %.1e): "
                      "its pitches kept without a search, the panels sized again",
                      change, case_.options.layout_search_tolerance);
        say(concept, k, "section-sizer", line);
      }
    }
    srequest = translate::to_idl({case_.sections.outline, table, options, case_.sections.safety_factor});
  }
  s.sized_for_last = s.also_sized_for.size();
  srequest.header(header(k));
  // The sizer's per-section progress (over DDS it is on the topic already).
  const Disciplines::SectionListener listener = [&](int done, const std::string& phase) {
    say(concept, k, "section-sizer", phase, done, disciplines_.transport() != "dds");
  };
  s.design = step<SectionRequestPubSubType, SectionDesignPubSubType>(
      "section-sizer", concept, k, srequest, [&](const auto& r) { return disciplines_.sections(r, listener); },
      it["sections"], *s.lock);
  if (s.design.status().code() != REPLY_OK && s.design.status().code() != REPLY_INFEASIBLE) {
    return fail(out, Verdict::Failed, "the section sizer answered " + code_name(s.design.status().code()) + ": " +
                                     s.design.status().message());
  }
  if (it["sections"]["source"] == "computed") result_.counters.panels_sized += s.design.panels_sized();
  s.state = {};
  s.state.structural_mass_kg = s.design.total_mass_kg();
  s.state.root_loads = domain::InternalLoads::from(root);
  for (const auto& section : s.design.sections()) s.state.section_lengths_m.push_back(section.frame_pitch_m());
  it["sections"]["count"] = s.design.sections().size();
  it["sections"]["lengths_m"] = s.state.section_lengths_m;
  if (const IterationState* previous = s.previous()) {
    int kept = 0;
    for (std::size_t i = 0; i < std::min(previous->section_lengths_m.size(), s.state.section_lengths_m.size()); ++i) {
      kept += previous->section_lengths_m[i] == s.state.section_lengths_m[i] ? 1 : 0;
    }
    it["sections"]["kept_previous_pitch"] = kept;
  }
  {
    int unsearched = 0;
    for (const auto& section : s.design.sections()) unsearched += section.pitch_searched() ? 0 : 1;
    it["sections"]["pitches_not_searched"] = unsearched;
  }
  it["sections"]["total_mass_kg"] = s.design.total_mass_kg();
  it["sections"]["feasible"] = s.design.feasible();
  it["sections"]["panels_sized"] = s.design.panels_sized();
  out.section_request = srequest;
  out.design = s.design;
  out.has_design = true;
  out.loads = s.loads;
  {
    char line[160];
    std::snprintf(line, sizeof line, "%zu sections, %.2f kg%s", s.design.sections().size(), s.design.total_mass_kg(),
                  s.design.feasible() ? "" : " (NOT FEASIBLE)");
    say(concept, k, "section-sizer", line, static_cast<int>(s.design.sections().size()));
  }
  if (!s.design.feasible()) {
    return fail(out, Verdict::Infeasible, s.design.message());
  }
  return true;
}

// The condensed matrices of the design, checked against the loads model's
// aft fuselage, and the stability checks.
bool Loop::condensation_step(ConceptState& s, ConceptStudy& out, int k, nlohmann::json& it) {
  const std::string& concept = out.concept;
  const flexmdo::LoadSet& set = s.loads.load_set();
  flexmdo::CondensationRequest crequest = case_.condensation;
  condensation::set_sections(crequest, s.design, "the section design of iteration " + std::to_string(k + 1));
  crequest.header(header(k));
  say(concept, k, "condensation", "condensing " + std::to_string(s.design.sections().size()) + " sections");
  const flexmdo::CondensationReply cond = step<CondensationRequestPubSubType, CondensationReplyPubSubType>(
      "condensation", concept, k, crequest, [&](const auto& r) { return disciplines_.condense(r); },
      it["condensation"], *s.lock);
  if (cond.status().code() != REPLY_OK) {
    return fail(out, Verdict::Failed, "the condensation service answered " + code_name(cond.status().code()) + ": " +
                                     cond.status().message());
  }
  try {
    dds::validate_structural_matrices(cond.matrices(), "CondensationReply.matrices");
    s.condensed = translate::from_idl(cond.matrices(), "CondensationReply.matrices");
  } catch (const InvalidInput& e) {
    return fail(out, Verdict::Failed, std::string("the condensation's matrices are not usable: ") + e.what());
  }
  const std::size_t n = s.condensed.labels.size();
  if (n != s.own.labels.size()) {
    return fail(out, Verdict::Failed, "the condensed matrices have " + std::to_string(n) + " DOFs; the loads model's aft "
                                 "fuselage has " + std::to_string(s.own.labels.size()));
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (s.condensed.labels[i].station_id != s.own.labels[i].station_id || s.condensed.labels[i].kind != s.own.labels[i].kind) {
      return fail(out, Verdict::Failed, "condensed DOF " + std::to_string(i) + " is not the loads model's (station " +
                                       std::to_string(s.own.labels[i].station_id) + ")");
    }
  }
  const Eigen::MatrixXd& kc = s.condensed.stiffness;
  const Eigen::MatrixXd& mc = s.condensed.mass;
  s.mass_for_loads =
      combine_mass(s.own.mass, s.heave_rows, case_.options.structural_mass_in_beam_kg, mc);
  s.mcheck = check_matrices(kc, s.mass_for_loads);
  out.condensation_request = crequest;
  out.condensation = cond;
  out.mass_for_loads = s.mass_for_loads;
  out.has_condensation = true;
  it["condensation"]["implementation"] = s.condensed.source;
  it["condensation"]["frequencies_hz"] = cond.frequencies_hz();
  it["condensation"]["structural_mass_kg"] = cond.structural_mass_kg();
  it["condensation"]["held_root_mass_kg"] = cond.held_root_mass_kg();
  it["condensation"]["checks_passed"] = cond.checks_passed();
  it["condensation"]["checks"] = cond.checks_report();
  it["condensation"]["full_dofs"] = cond.full_dofs();
  it["condensation"]["aft_fuselage_mass_for_loads_kg"] = heave_mass_kg(s.mass_for_loads, s.heave_rows);
  s.stable = set.stable() && s.mcheck.stiffness_ok && s.mcheck.mass_ok;
  it["stability"] = {{"closed_loop_stable", set.stable()},
                     {"max_real_eigenvalue_per_s", set.max_real_eigenvalue_per_s()},
                     {"stiffness_positive_semidefinite", s.mcheck.stiffness_ok},
                     {"mass_positive_definite", s.mcheck.mass_ok},
                     {"matrices", s.mcheck.message},
                     {"stable", s.stable}};
  say(concept, k, "condensation",
      s.condensed.source + ": first frequency " +
          (cond.frequencies_hz().empty() ? std::string("?") : format_value(std::round(cond.frequencies_hz()[0] * 100) / 100)) +
          " Hz; " + s.mcheck.message);
  return true;
}

// Converged, or the next loads: called only when the structure changed enough.
bool Loop::convergence_step(ConceptState& s, ConceptStudy& out, int k, nlohmann::json& it, const Clock& iteration_clock) {
  const std::string& concept = out.concept;
  IterationOutcome outcome;
  outcome.iteration = k;
  outcome.closed_loop_stable = s.loads.load_set().stable();
  outcome.matrices_ok = s.mcheck.stiffness_ok && s.mcheck.mass_ok;
  outcome.matrix_message = s.mcheck.message;
  if (s.previous()) {
    const ConvergenceCheck c = check_convergence(*s.previous(), s.state, case_.options);
    it["convergence"] = {{"mass_change", c.mass_change},
                         {"root_load_change", c.root_load_change},
                         {"layout_change_m", std::isinf(c.layout_change_m) ? -1.0 : c.layout_change_m},
                         {"layout_stable", c.layout_stable},
                         {"converged", c.converged},
                         {"summary", c.summary}};
    outcome.converged = c.converged;
    say(concept, k, "orchestrator", std::string(c.converged ? "converged: " : "not converged: ") + c.summary);
  }
  it["wall_time_s"] = iteration_clock.elapsed_s();
  s.designs.push_back(s.state);
  const std::size_t n = s.designs.size();
  if (!outcome.converged && n >= 3 && designs_alternate(s.designs[n - 3], s.designs[n - 2], s.designs[n - 1], case_.options)) {
    // Each of the two designs was sized for the loads the other gives: from
    // the next iteration on the sections carry both loads (every table
    // once), so the design that comes carries its own loads too.
    bool added = false;
    for (std::size_t j : {n - 2, n - 1}) {
      const auto& t = s.tables[j];
      const bool known = std::any_of(s.also_sized_for.begin(), s.also_sized_for.end(),
                                     [&](const section::LoadTable& x) { return x.source == t.source; });
      if (!known) {
        s.also_sized_for.push_back(t);
        added = true;
      }
    }
    char line[320];
    std::snprintf(line, sizeof line,
                  "iterations %zu to %zu alternate between two designs, %.2f and %.2f kg, each sized for the loads the "
                  "other gives",
                  n - 2, n, s.designs[n - 1].structural_mass_kg, s.designs[n - 2].structural_mass_kg);
    s.alternation = line;
    if (added && k + 1 < case_.options.max_iterations) {
      s.alternation += "; from iteration " + std::to_string(n + 1) + " the sections carry the loads of both";
    } else if (added) {
      s.alternation += "; study.max_iterations ends the study before the sections could carry the loads of both";
    }
    it["alternation"] = {{"iterations", {n - 2, n - 1, n}}, {"message", s.alternation}, {"loads_added", added}};
    say(concept, k, "orchestrator", s.alternation);
  }
  // Not converged: how much the new structure changes the aircraft the loads saw.
  loads::Aircraft candidate;
  std::vector<double> candidate_frequencies;
  if (!outcome.converged) {
    candidate = case_.aircraft;
    loads::MatrixOverride ov = s.condensed;
    ov.labels = s.own.labels;
    ov.mass = s.mass_for_loads;
    candidate.aft_fuselage_override = ov;
    candidate_frequencies = unlocked(*s.lock, [&] { return elastic_frequencies_hz(candidate); });
    const StructureChange change = structure_change(s.used_frequencies, candidate_frequencies, s.used_stiffness,
                                                    s.condensed.stiffness, case_.options.frequency_count, s.tip_rows);
    outcome.structure_change = change.change();
    it["structure_change"] = {{"frequency_change", change.frequency_change},
                              {"stiffness_change", change.stiffness_change},
                              {"frequencies_before_hz", change.frequencies_before_hz},
                              {"frequencies_after_hz", change.frequencies_after_hz}};
  }
  const LoopDecision decision = decide(outcome, case_.options);
  if (!outcome.converged) it["structure_change"]["next_loads"] = decision.reuse_loads ? "reused" : "called";
  s.reuse_loads = decision.reuse_loads;
  if (!outcome.converged && !decision.reuse_loads) {
    s.aircraft = candidate;
    s.used_stiffness = s.condensed.stiffness;
    s.used_frequencies = candidate_frequencies;
  }
  if (decision.stop) {
    out.verdict = decision.verdict;
    out.message = decision.message;
    if (!s.alternation.empty()) out.message += " (" + s.alternation + ")";
    if (outcome.converged) {
      say(concept, k, "orchestrator", std::string(verdict_name(out.verdict)) + ": " + out.message);
      return false;
    }
  }
  return true;
}

}  // namespace

domain::InternalLoads design_root_loads(const flexmdo::LoadSet& set) {
  domain::LoadVector r = domain::LoadVector::Zero();
  for (const auto& c : set.components()) {
    if (c.role() != BEAM_AFT_FUSELAGE) continue;
    auto take = [&](const flexmdo::StationLoads& l) { r = r.cwiseMax(translate::from_idl(l).vector().cwiseAbs()); };
    if (!c.static_loads().empty()) take(c.static_loads()[0]);
    const double root = c.static_loads().empty() ? 0.0 : c.static_loads()[0].station_m();
    for (const auto& e : c.envelope()) if (e.station_m() == root) take(e.correlated());
  }
  return domain::InternalLoads::from(r);
}

Verdict StudyResult::verdict() const {
  Verdict worst = Verdict::Converged;
  const auto rank = [](Verdict v) {
    switch (v) {
      case Verdict::Converged: return 0;
      case Verdict::NotConverged: return 1;
      case Verdict::Infeasible: return 2;
      case Verdict::Unstable: return 3;
      case Verdict::Running: return 4;
      case Verdict::Failed: return 5;
    }
    return 5;
  };
  for (const auto& c : concepts) if (rank(c.verdict) > rank(worst)) worst = c.verdict;
  return worst;
}

StudyResult run_study(const StudyCase& c, const StudySettings& s, Disciplines& disciplines) {
  const Clock clock;
  fs::create_directories(s.study_dir);
  const std::string db_path = s.study_dir + "/study.sqlite";
  const bool existed = fs::exists(db_path);
  if (existed && !s.resume) {
    throw InvalidInput(s.study_dir + " already holds a study (study.sqlite): continue it with "
                       "`flexmdo-orchestrator resume " + s.study_dir + "`, or give another --out");
  }
  if (!existed && s.resume) throw InvalidInput(s.study_dir + ": no study.sqlite here, nothing to resume");
  StudyRecord record(db_path);
  StudyResult result;
  result.transport = disciplines.transport();
  result.study_id = s.study_id.empty() ? fs::path(s.study_dir).lexically_normal().filename().string() : s.study_id;
  if (result.study_id.empty()) result.study_id = "study";
  if (s.resume) {
    const auto text = record.get("case_text");
    if (text && *text != c.text) {
      throw InvalidInput(s.study_dir + ": the case differs from the one the study was started with; resume reads " +
                         s.study_dir + "/case.yaml");
    }
    if (auto id = record.get("study_id")) result.study_id = *id;
  } else {
    // A Nastran aircraft's deck goes into the folder, and its case names it there.
    std::string stored = c.text;
    if (c.aircraft.stick) {
      std::ofstream(s.study_dir + "/" + kStudyDeckFile) << loads::write_bulk_data(c.aircraft.stick->model);
      stored = case_text_naming_deck(c.text, kStudyDeckFile, c.path);
    }
    record.set("case_text", stored);
    record.set("case_path", c.path);
    record.set("study_id", result.study_id);
    std::ofstream(s.study_dir + "/case.yaml") << stored;
  }
  record.set("transport", disciplines.transport());
  if (s.print) {
    std::printf("flexmdo-orchestrator: study '%s' of %s in %s (%s)%s\n", result.study_id.c_str(), c.path.c_str(),
                s.study_dir.c_str(), disciplines.transport() == "dds" ? "disciplines over DDS" : "disciplines in-process",
                s.resume ? ", resumed from its study record" : "");
    std::fflush(stdout);
  }
  Loop loop(c, s, disciplines, record, result);
  // Every concept's entry exists before any loop starts (they refer to them).
  result.concepts.resize(c.sections.runs.size());
  for (std::size_t i = 0; i < c.sections.runs.size(); ++i) {
    result.concepts[i].concept = section::concept_name(c.sections.runs[i].concept);
  }
  if (s.concepts_at_once && c.sections.runs.size() > 1) {
    // One thread a concept: while one waits for its loads or condensation,
    // the other's section loop runs (docs/orchestrator.md).
    std::vector<std::thread> loops;
    for (std::size_t i = 0; i < c.sections.runs.size(); ++i) {
      loops.emplace_back([&, i] {
        loop.run_concept(c.sections.runs[i], result.concepts[i]);
        // What this thread's heap kept (its loads analyses) would otherwise
        // add to what the other loop's keeps: 187 against 106 MiB at the
        // peak of the example in-process.
        release_freed_memory();
      });
    }
    for (auto& t : loops) t.join();
  } else {
    for (std::size_t i = 0; i < c.sections.runs.size(); ++i) loop.run_concept(c.sections.runs[i], result.concepts[i]);
  }
  result.wall_time_s = clock.elapsed_s();
  // results.json
  nlohmann::json& j = result.results;
  j["study_id"] = result.study_id;
  j["case"] = c.path;
  j["transport"] = result.transport;
  j["verdict"] = verdict_name(result.verdict());
  j["flexmdo_version"] = FLEXMDO_VERSION;
  j["wall_time_s"] = result.wall_time_s;
  j["options"] = {{"concepts", c.options.concepts},
                  {"max_iterations", c.options.max_iterations},
                  {"mass_tolerance", c.options.mass_tolerance},
                  {"root_load_tolerance", c.options.root_load_tolerance},
                  {"layout_tolerance_m", c.options.layout_tolerance_m},
                  {"layout_keep_tolerance", c.options.layout_keep_tolerance},
                  {"layout_search_tolerance", c.options.layout_search_tolerance},
                  {"loads_reuse_tolerance", c.options.loads_reuse_tolerance},
                  {"structural_mass_in_beam_kg", c.options.structural_mass_in_beam_kg},
                  {"frequency_count", c.options.frequency_count}};
  const auto& k = result.counters;
  j["counters"] = {{"loads_calls", k.loads_calls},       {"loads_reused", k.loads_reused},
                   {"steps_computed", k.steps_computed}, {"steps_recorded", k.steps_recorded},
                   {"steps_repeated", k.steps_repeated}, {"panels_sized", k.panels_sized}};
  for (const auto& cs : result.concepts) {
    nlohmann::json cj = {{"concept", cs.concept}, {"verdict", verdict_name(cs.verdict)}, {"message", cs.message},
                         {"iterations", cs.iterations}};
    if (cs.has_design) {
      cj["final"] = {{"sections", cs.design.sections().size()}, {"total_mass_kg", cs.design.total_mass_kg()}};
      nlohmann::json secs = nlohmann::json::array();
      for (const auto& x : cs.design.sections()) {
        secs.push_back({{"section", x.section_index()}, {"start_station_m", x.start_station_m()},
                        {"length_m", x.frame_pitch_m()}, {"mass_per_length_kg_per_m", x.mass_per_length_kg_per_m()},
                        {"mass_kg", x.mass_kg()}});
      }
      cj["final"]["layout"] = secs;
    }
    if (cs.has_condensation) {
      cj["final"]["condensation_implementation"] = cs.condensation.matrices().implementation();
      cj["final"]["frequencies_hz"] = cs.condensation.frequencies_hz();
    }
    j["concepts"].push_back(cj);
  }
  loop.publish_summary(true, verdict_name(result.verdict()));
  flexmdo::StudyProgress p;
  p.study_id(result.study_id);
  p.outer_iteration(-1);
  p.discipline("orchestrator");
  p.phase("finished");
  p.sections_total(-1);
  p.elapsed_s(result.wall_time_s);
  p.finished(true);
  p.verdict(verdict_name(result.verdict()));
  p.time_stamp_unix_ns(unix_time_ns());
  disciplines.progress(p);
  return result;
}

}  // namespace flexmdo::orchestrator
