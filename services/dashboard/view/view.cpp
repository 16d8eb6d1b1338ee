#include "view.hpp"

#include "watch.hpp"

#include "flexmdo/domain/loads.hpp"

#include <chrono>
#include <set>

namespace flexmdo::dashboard {

namespace {
constexpr std::size_t kLogLength = 2000;  // events kept for browsers that fall behind
}

void View::publish_locked(const std::string& part, const std::string& key, nlohmann::json data) {
  parts_[part][key] = data;
  log_.push_back({++sequence_, part, key, std::move(data)});
  while (log_.size() > kLogLength) log_.pop_front();
  counts_[part]++;
  changed_.notify_all();
}

void View::set_services(nlohmann::json services) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = parts_.find("services");
  if (it != parts_.end() && it->second.count("") && it->second.at("") == services) return;  // unchanged
  publish_locked("services", "", std::move(services));
}

void View::apply_progress(const nlohmann::json& p) {
  nlohmann::json data = p;
  data["text"] = watch::progress_text(p);
  std::lock_guard<std::mutex> lock(mutex_);
  publish_locked("progress", p.value("study_id", ""), std::move(data));
}

void View::apply_summary(const nlohmann::json& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  publish_locked("summary", s.value("study_id", ""), s);
}

void View::apply_load_set(const nlohmann::json& set) {
  const std::string study = set.value("study_id", "");
  nlohmann::json view = load_set_view(set);
  std::lock_guard<std::mutex> lock(mutex_);
  auto& sets = parts_["load_set"];
  const auto it = sets.find(study);
  if (it != sets.end() && it->second.value("outer_iteration", -1) > set.value("outer_iteration", -1)) return;  // older
  publish_locked("load_set", study, std::move(view));
}

std::string part_of(const nlohmann::json& j) {
  if (!j.is_object()) return "";
  if (j.contains("components")) return "load_set";
  if (j.contains("concepts")) return "summary";
  if (j.contains("phase")) return "progress";
  if (j.contains("service_kind")) return "services";
  return "";
}

bool View::apply_any(const nlohmann::json& j) {
  const std::string part = part_of(j);
  if (part == "load_set") {
    apply_load_set(j);
  } else if (part == "summary") {
    apply_summary(j);
  } else if (part == "progress") {
    apply_progress(j);
  } else if (part == "services") {
    // A status sample on its own (a recording): the services part gains or updates it.
    std::lock_guard<std::mutex> lock(mutex_);
    nlohmann::json list = nlohmann::json::array();
    const auto it = parts_.find("services");
    if (it != parts_.end() && it->second.count("")) list = it->second.at("");
    bool found = false;
    for (auto& s : list) {
      if (s.value("instance_id", "") == j.value("instance_id", "")) {
        s = j;
        s["live"] = true;
        found = true;
      }
    }
    if (!found) {
      list.push_back(j);
      list.back()["live"] = true;
    }
    publish_locked("services", "", std::move(list));
  } else {
    return false;
  }
  return true;
}

std::vector<Event> View::snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<Event> out;
  for (const auto& [part, keyed] : parts_) {
    for (const auto& [key, data] : keyed) out.push_back({sequence_, part, key, data});
  }
  return out;
}

std::vector<Event> View::wait_after(std::uint64_t sequence, double timeout_s, bool& stale) const {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return sequence_ > sequence; });
  stale = !log_.empty() && log_.front().sequence > sequence + 1;
  std::vector<Event> out;
  if (stale) return out;
  for (const auto& e : log_) {
    if (e.sequence > sequence) out.push_back(e);
  }
  return out;
}

std::uint64_t View::sequence() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return sequence_;
}

std::map<std::string, std::uint64_t> View::counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counts_;
}

namespace {
std::string header_line(const nlohmann::json& set) {
  const std::string text = watch::load_set_text(set);
  return text.substr(0, text.find('\n'));
}
}  // namespace

nlohmann::json load_set_view(const nlohmann::json& set) {
  nlohmann::json v = {{"study_id", set.value("study_id", "")},
                      {"outer_iteration", set.value("outer_iteration", 0)},
                      {"aircraft", set.value("aircraft", "")},
                      {"stable", set.value("stable", false)},
                      {"header", header_line(set)},
                      {"frequencies_hz", set.value("frequencies_hz", std::vector<double>{})},
                      {"roots", watch::root_loads(set)},
                      {"components", nlohmann::json::array()}};
  if (!set.contains("components")) return v;
  for (const auto& c : set["components"]) {
    nlohmann::json cv = {{"beam", c.value("beam", "")}, {"role", c.value("role", "")}};
    std::vector<double> stations;
    if (c.contains("static")) {
      for (const auto& s : c["static"]) stations.push_back(s.value("station_m", 0.0));
    }
    cv["station_m"] = stations;
    auto index_of = [&](double x) -> long {
      for (std::size_t i = 0; i < stations.size(); ++i) {
        if (stations[i] == x) return static_cast<long>(i);
      }
      return -1;
    };
    for (const char* key : domain::kLoadKey) {
      std::vector<double> st;
      for (const auto& s : c["static"]) st.push_back(s.value(key, 0.0));
      cv["static"][key] = st;
      for (const char* side : {"max", "min"}) {
        // A station without an envelope point of this load keeps its 1 g value (as the report's plots do).
        cv[side][key] = st;
        cv[std::string(side) + "_gust"][key] = std::vector<std::string>(stations.size(), "");
        cv[std::string(side) + "_text"][key] = std::vector<std::string>(stations.size(), "");
      }
    }
    if (c.contains("envelope")) {
      for (const auto& e : c["envelope"]) {
        const long i = index_of(e.value("station_m", 0.0));
        const std::string key = e.value("quantity", ""), side = e.value("extreme", "");
        if (i < 0 || key.empty() || (side != "max" && side != "min") || !cv[side].contains(key)) continue;
        const double value = e["correlated"].value(key, 0.0);
        cv[side][key][i] = value;
        cv[side + "_text"][key][i] = watch::load_text(key, value);
        cv[side + "_gust"][key][i] =
            watch::gust_text(e.value("gust_gradient_m", 0.0), e.value("gust_sign", 1.0), e.value("time_s", 0.0));
      }
    }
    v["components"].push_back(std::move(cv));
  }
  return v;
}

std::string sse_text(const Event& e) {
  const nlohmann::json j = {{"sequence", e.sequence}, {"part", e.part}, {"key", e.key}, {"data", e.data}};
  return "event: change\ndata: " + j.dump() + "\n\n";
}

}  // namespace flexmdo::dashboard
