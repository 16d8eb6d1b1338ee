#include "flexmdo/loads/bulk_data.hpp"
#include "flexmdo/loads/free_field.hpp"

#include "flexmdo/util/errors.hpp"
#include "flexmdo/util/yaml_reader.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <functional>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>

namespace flexmdo::loads {

namespace {

namespace fs = std::filesystem;
using Eigen::Matrix3d;
using Eigen::Vector3d;

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// Tabs to the next multiple of 8, as fixed-format columns expect.
std::string expand_tabs(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '\t') {
      do out += ' '; while (out.size() % 8 != 0);
    } else if (c != '\r') {
      out += c;
    }
  }
  return out;
}

// One card: its name and its data fields in small-field positions (8 per
// logical line, continuation markers removed), blank-padded.
struct RawCard {
  std::string name;
  std::vector<std::string> fields;
  CardSource source;
};

class CardReader {
 public:
  std::vector<RawCard> cards;

  void read_file(const std::string& path, int depth) {
    if (depth > 20) throw InvalidInput(path + ": INCLUDE nested more than 20 deep (a loop?)");
    read_text(read_text_file(path), path, fs::path(path).parent_path().string(), depth, false);
  }

  void read_text(const std::string& text, const std::string& source, const std::string& directory, int depth,
                 bool main_file) {
    std::vector<std::string> lines;
    {
      std::istringstream in(text);
      std::string l;
      while (std::getline(in, l)) lines.push_back(l);
    }
    std::size_t first = 0;
    if (main_file) {
      for (std::size_t i = 0; i < lines.size(); ++i) {
        const std::string u = upper(trim(lines[i]));
        if (u.rfind("BEGIN", 0) == 0 && u.find("BULK") != std::string::npos) {
          first = i + 1;
          break;
        }
      }
    }
    for (std::size_t i = first; i < lines.size(); ++i) {
      std::string line = expand_tabs(lines[i]);
      if (const auto c = line.find('$'); c != std::string::npos) line.resize(c);
      if (trim(line).empty()) continue;
      const std::string head = upper(trim(line));
      if (head.rfind("ENDDATA", 0) == 0) {
        finish();
        return;
      }
      if (head.rfind("INCLUDE", 0) == 0) {
        finish();
        const auto q1 = line.find_first_of("'\""), q2 = q1 == std::string::npos ? q1 : line.find(line[q1], q1 + 1);
        if (q1 == std::string::npos || q2 == std::string::npos) {
          throw InvalidInput(source + ":" + std::to_string(i + 1) + ": INCLUDE needs a quoted file name: INCLUDE 'part.bdf'");
        }
        fs::path inc = line.substr(q1 + 1, q2 - q1 - 1);
        if (inc.is_relative()) inc = fs::path(directory) / inc;
        read_file(inc.string(), depth + 1);
        continue;
      }
      add_line(line, source, static_cast<int>(i + 1));
    }
    finish();
  }

 private:
  void add_line(const std::string& line, const std::string& source, int number) {
    const bool free = line.find(',') != std::string::npos;
    const char c0 = line[0];
    const bool continuation = c0 == '+' || c0 == '*' || (free ? c0 == ',' : trim(line.substr(0, std::min<std::size_t>(8, line.size()))).empty());
    if (!continuation) finish();
    if (continuation && !open_) {
      throw InvalidInput(source + ":" + std::to_string(number) + ": a continuation line with no card before it");
    }
    std::vector<std::string> data;
    bool large = false;
    if (free) {
      std::vector<std::string> tokens;
      std::string t;
      std::istringstream in(line);
      while (std::getline(in, t, ',')) tokens.push_back(trim(t));
      if (line.back() == ',') tokens.emplace_back();
      const std::string first = upper(tokens.empty() ? "" : tokens[0]);
      large = continuation ? c0 == '*' : (!first.empty() && first.back() == '*');
      const std::size_t per_line = large ? 4 : 8;
      for (std::size_t k = 1; k <= per_line; ++k) data.push_back(k < tokens.size() ? tokens[k] : "");
      if (!continuation) start(first, source, number);
    } else {
      const std::string first = upper(trim(line.substr(0, std::min<std::size_t>(8, line.size()))));
      large = continuation ? c0 == '*' : (!first.empty() && first.back() == '*');
      const std::size_t width = large ? 16 : 8, per_line = large ? 4 : 8;
      for (std::size_t k = 0; k < per_line; ++k) {
        const std::size_t at = 8 + k * width;
        data.push_back(at < line.size() ? trim(line.substr(at, width)) : "");
      }
      if (!continuation) start(first, source, number);
    }
    for (auto& d : data) current_.fields.push_back(d);
  }

  void start(std::string name, const std::string& source, int number) {
    if (!name.empty() && name.back() == '*') name.pop_back();
    current_ = RawCard{};
    current_.name = name;
    current_.source = {source, number, name};
    open_ = true;
  }

  void finish() {
    if (!open_) return;
    cards.push_back(std::move(current_));
    open_ = false;
  }

  RawCard current_;
  bool open_ = false;
};

// The fields of one card, with the card named in every message.
class Fields {
 public:
  Fields(const RawCard& c, const std::vector<const char*>& names) : card_(c), names_(names) {}

  /// "deck.bdf:12: CBAR 101 X2" (the card's id is its first field).
  std::string where(std::size_t i) const {
    const std::string name = i < names_.size() && names_[i][0] != '\0'
                                 ? std::string(names_[i])
                                 : "field " + std::to_string(i % 8 + 2) + " of line " + std::to_string(i / 8 + 1);
    const std::string id = raw(0).empty() ? "" : " " + raw(0);
    return card_.source.file + ":" + std::to_string(card_.source.line) + ": " + card_.name + id + " " + name;
  }
  const std::string& raw(std::size_t i) const {
    static const std::string empty;
    return i < card_.fields.size() ? card_.fields[i] : empty;
  }
  bool blank(std::size_t i) const { return raw(i).empty(); }
  bool is_integer(std::size_t i) const {
    const std::string& s = raw(i);
    if (s.empty()) return false;
    std::size_t k = (s[0] == '+' || s[0] == '-') ? 1 : 0;
    if (k == s.size()) return false;
    for (; k < s.size(); ++k) if (!std::isdigit(static_cast<unsigned char>(s[k]))) return false;
    return true;
  }
  int integer(std::size_t i) const {
    if (blank(i)) throw InvalidInput(where(i) + " is blank; it needs an integer");
    return integer(i, 0);
  }
  int integer(std::size_t i, int fallback) const {
    if (blank(i)) return fallback;
    if (!is_integer(i)) throw InvalidInput(where(i) + " = '" + raw(i) + "' is not an integer");
    return std::stoi(raw(i));
  }
  double real(std::size_t i) const {
    if (blank(i)) throw InvalidInput(where(i) + " is blank; it needs a number");
    return nastran_real(raw(i), where(i));
  }
  double real(std::size_t i, double fallback) const { return blank(i) ? fallback : nastran_real(raw(i), where(i)); }
  std::string text(std::size_t i) const { return upper(raw(i)); }
  std::size_t size() const { return card_.fields.size(); }
  const CardSource& source() const { return card_.source; }

 private:
  const RawCard& card_;
  std::vector<const char*> names_;
};

// The PBARL shapes read and how many dimensions each has (NSM follows them).
const std::map<std::string, std::size_t> kPbarlDimensions = {{"BAR", 2}, {"TUBE", 2}, {"I", 6}, {"BOX", 4}};

struct Frame {
  Vector3d origin = Vector3d::Zero();
  Matrix3d axes = Matrix3d::Identity();  // columns: the system's axes in basic
};

Matrix3d inertia_tensor(double i11, double i21, double i22, double i31, double i32, double i33) {
  Matrix3d j;
  j << i11, -i21, -i31, -i21, i22, -i32, -i31, -i32, i33;
  return j;
}

}  // namespace

double nastran_real(const std::string& field, const std::string& where) {
  std::string s = upper(trim(field));
  std::replace(s.begin(), s.end(), 'D', 'E');
  // "1.5+3" / "1.-4": an exponent sign after the mantissa with no E.
  for (std::size_t k = 1; k < s.size(); ++k) {
    if ((s[k] == '+' || s[k] == '-') && s[k - 1] != 'E') {
      s.insert(k, "E");
      break;
    }
  }
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (s.empty() || used != s.size() || !std::isfinite(v)) {
    throw InvalidInput(where + " = '" + field + "' is not a number (Nastran reals: 1.5, -2., 1.5E3, 1.5+3, 1.-4)");
  }
  return v;
}

SectionConstants pbarl_section(const std::string& type, const std::vector<double>& d, const std::string& where) {
  const auto it = kPbarlDimensions.find(type);
  if (it == kPbarlDimensions.end()) throw InvalidInput(where + ": TYPE = '" + type + "' is not read; allowed: BAR, TUBE, I, BOX");
  if (d.size() < it->second) {
    throw InvalidInput(where + ": a " + type + " needs " + std::to_string(it->second) + " dimensions; got " +
                       std::to_string(d.size()));
  }
  for (std::size_t k = 0; k < it->second; ++k) require_positive(where, "DIM" + std::to_string(k + 1), d[k]);
  SectionConstants s;
  if (type == "BAR") {
    const double b = d[0], h = d[1];
    s.area_m2 = b * h;
    s.i1_m4 = b * h * h * h / 12;
    s.i2_m4 = h * b * b * b / 12;
    // Saint-Venant torsion of a rectangle, long side a, short side c (Roark).
    const double a = std::max(b, h), c = std::min(b, h);
    s.j_m4 = a * c * c * c * (1.0 / 3 - 0.21 * (c / a) * (1 - std::pow(c / a, 4) / 12));
  } else if (type == "TUBE") {
    const double ro = d[0], ri = d[1];
    if (!(ri < ro)) throw InvalidInput(where + ": DIM2 (inner radius) = " + format_value(ri) + " must be below DIM1 = " + format_value(ro));
    s.area_m2 = M_PI * (ro * ro - ri * ri);
    s.i1_m4 = s.i2_m4 = M_PI * (std::pow(ro, 4) - std::pow(ri, 4)) / 4;
    s.j_m4 = 2 * s.i1_m4;
  } else if (type == "I") {
    const double h = d[0], wb = d[1], wt = d[2], tw = d[3], tb = d[4], tt = d[5];
    const double hw = h - tb - tt;
    if (!(hw > 0)) throw InvalidInput(where + ": the flanges (DIM5 + DIM6) are as deep as the section (DIM1)");
    const double ab = wb * tb, at = wt * tt, aw = tw * hw;
    s.area_m2 = ab + at + aw;
    // y from the bottom: flanges' and web's centroids, then about the section's.
    const double yb = tb / 2, yw = tb + hw / 2, yt = h - tt / 2;
    const double yc = (ab * yb + aw * yw + at * yt) / s.area_m2;
    s.i1_m4 = wb * tb * tb * tb / 12 + ab * (yb - yc) * (yb - yc) + tw * hw * hw * hw / 12 + aw * (yw - yc) * (yw - yc) +
              wt * tt * tt * tt / 12 + at * (yt - yc) * (yt - yc);
    s.i2_m4 = tb * wb * wb * wb / 12 + hw * tw * tw * tw / 12 + tt * wt * wt * wt / 12;
    s.j_m4 = (wb * tb * tb * tb + wt * tt * tt * tt + hw * tw * tw * tw) / 3;
  } else {  // BOX
    const double b = d[0], h = d[1], t1 = d[2], t2 = d[3];
    const double bi = b - 2 * t2, hi = h - 2 * t1;
    if (!(bi > 0 && hi > 0)) throw InvalidInput(where + ": the walls (DIM3, DIM4) fill the box (DIM1 x DIM2)");
    s.area_m2 = b * h - bi * hi;
    s.i1_m4 = (b * h * h * h - bi * hi * hi * hi) / 12;
    s.i2_m4 = (h * b * b * b - hi * bi * bi * bi) / 12;
    // Bredt: 4 A_m^2 / (sum of wall lengths over thicknesses), at the walls' mid-lines.
    const double bm = b - t2, hm = h - t1;
    s.j_m4 = 4 * (bm * hm) * (bm * hm) / (2 * bm / t1 + 2 * hm / t2);
  }
  return s;
}

StickModel read_bulk_data(const std::string& path) {
  return read_bulk_data_text(read_text_file(path), path, fs::path(path).parent_path().string());
}

StickModel read_bulk_data_text(const std::string& text, const std::string& source, const std::string& directory) {
  CardReader reader;
  reader.read_text(text, source, directory.empty() ? "." : directory, 0, true);
  StickModel model;
  model.source = source;
  std::map<std::string, std::vector<const RawCard*>> by;
  static const std::set<std::string> known = {"GRID", "CORD2R", "CBAR", "CBEAM", "PBAR", "PBARL", "PBEAM",
                                              "MAT1", "CONM1", "CONM2", "RBE2", "SPC1",
                                              "CAERO1", "PAERO1", "AEFACT"};
  for (const auto& c : reader.cards) {
    if (known.count(c.name)) by[c.name].push_back(&c);
    else model.ignored_cards[c.name]++;
  }
  auto named = [](const RawCard& c, int id) {
    CardSource s = c.source;
    s.card = c.name + " " + std::to_string(id);
    return s;
  };

  // Coordinate systems: CORD2R, each in its RID (resolved in any order).
  struct Cord {
    int rid = 0;
    Vector3d a, b, c;
    CardSource source;
  };
  std::map<int, Cord> cords;
  for (const RawCard* c : by["CORD2R"]) {
    Fields f(*c, {"CID", "RID", "A1", "A2", "A3", "B1", "B2", "B3", "C1", "C2", "C3"});
    const int cid = f.integer(0);
    Cord k{f.integer(1, 0), {f.real(2), f.real(3), f.real(4)}, {f.real(5), f.real(6), f.real(7)},
           {f.real(8), f.real(9), f.real(10)}, named(*c, cid)};
    if (cid <= 0) throw InvalidInput(f.where(0) + " = " + std::to_string(cid) + " must be > 0");
    if (!cords.emplace(cid, k).second) throw InvalidInput(k.source.where() + ": CID " + std::to_string(cid) + " is defined twice");
  }
  std::map<int, Frame> frames = {{0, Frame{}}};
  std::set<int> resolving;
  std::function<const Frame&(int, const CardSource&)> frame_of = [&](int cid, const CardSource& by_card) -> const Frame& {
    if (const auto it = frames.find(cid); it != frames.end()) return it->second;
    const auto ct = cords.find(cid);
    if (ct == cords.end()) {
      throw InvalidInput(by_card.where() + ": coordinate system " + std::to_string(cid) + " has no CORD2R (only CORD2R is read)");
    }
    if (!resolving.insert(cid).second) throw InvalidInput(ct->second.source.where() + ": RID chains form a loop");
    const Frame& ref = frame_of(ct->second.rid, ct->second.source);
    auto to_basic = [&](const Vector3d& p) { return Vector3d(ref.origin + ref.axes * p); };
    const Vector3d a = to_basic(ct->second.a), b = to_basic(ct->second.b), c = to_basic(ct->second.c);
    Vector3d z = b - a, xz = c - a;
    if (z.norm() == 0 || z.cross(xz).norm() <= 1e-12 * z.norm() * std::max(xz.norm(), 1e-300)) {
      throw InvalidInput(ct->second.source.where() + ": A, B and C do not define axes (coincident or collinear points)");
    }
    z.normalize();
    const Vector3d y = z.cross(xz).normalized();
    const Vector3d x = y.cross(z);
    Frame fr;
    fr.origin = a;
    fr.axes.col(0) = x;
    fr.axes.col(1) = y;
    fr.axes.col(2) = z;
    resolving.erase(cid);
    return frames.emplace(cid, fr).first->second;
  };

  std::unordered_map<int, std::size_t> grid_index;
  for (const RawCard* c : by["GRID"]) {
    Fields f(*c, {"ID", "CP", "X1", "X2", "X3", "CD", "PS", "SEG"});
    StickNode n;
    n.id = f.integer(0);
    n.source = named(*c, n.id);
    if (n.id <= 0) throw InvalidInput(f.where(0) + " = " + std::to_string(n.id) + " must be > 0");
    const Frame& cp = frame_of(f.integer(1, 0), n.source);
    n.position_m = cp.origin + cp.axes * Vector3d(f.real(2, 0), f.real(3, 0), f.real(4, 0));
    const int cd = f.integer(5, 0);
    if (cd > 0) n.displacement_axes = frame_of(cd, n.source).axes;
    if (!f.blank(6)) throw InvalidInput(f.where(6) + " = '" + f.raw(6) + "': permanent constraints on GRID are not read; use SPC1");
    if (!grid_index.emplace(n.id, model.nodes.size()).second) {
      throw InvalidInput(n.source.where() + ": GRID " + std::to_string(n.id) + " is defined twice");
    }
    model.nodes.push_back(n);
  }
  auto grid = [&](int id, const CardSource& s, const char* field) -> const StickNode& {
    const auto it = grid_index.find(id);
    if (it == grid_index.end()) throw InvalidInput(s.where() + ": " + field + " = " + std::to_string(id) + " is not a GRID");
    return model.nodes[it->second];
  };

  struct Material {
    double e = 0, g = 0, rho = 0;
  };
  std::map<int, Material> materials;
  for (const RawCard* c : by["MAT1"]) {
    Fields f(*c, {"MID", "E", "G", "NU", "RHO"});
    const int mid = f.integer(0);
    Material m;
    const bool has_e = !f.blank(1), has_g = !f.blank(2), has_nu = !f.blank(3);
    if (!has_e && !has_g) throw InvalidInput(named(*c, mid).where() + ": E and G are both blank; give E (and G or NU)");
    const double nu = f.real(3, 0.0);
    m.e = has_e ? f.real(1) : 2 * (1 + nu) * f.real(2);
    m.g = has_g ? f.real(2) : (has_nu ? m.e / (2 * (1 + nu)) : 0.0);
    if (!has_g && !has_nu) {
      throw InvalidInput(named(*c, mid).where() + ": G and NU are both blank; the beams need G (give G or NU)");
    }
    m.rho = f.real(4, 0.0);
    if (!materials.emplace(mid, m).second) throw InvalidInput(named(*c, mid).where() + ": MID " + std::to_string(mid) + " is defined twice");
  }
  auto with_material = [&](BeamProperty& p, int mid, const Fields& f) {
    const auto it = materials.find(mid);
    if (it == materials.end()) throw InvalidInput(f.where(1) + " = " + std::to_string(mid) + " has no MAT1");
    p.e_Pa = it->second.e;
    p.g_Pa = it->second.g;
    p.density_kg_per_m3 = it->second.rho;
  };
  // A property's id, source and material (every beam property card starts with PID, MID).
  auto property_of = [&](const RawCard& c, const Fields& f) {
    BeamProperty p;
    p.id = f.integer(0);
    p.source = named(c, p.id);
    with_material(p, f.integer(1), f);
    return p;
  };
  for (const RawCard* c : by["PBAR"]) {
    Fields f(*c, {"PID", "MID", "A", "I1", "I2", "J", "NSM", "", "C1", "C2", "D1", "D2", "E1", "E2", "F1", "F2", "K1", "K2",
                  "I12"});
    BeamProperty p = property_of(*c, f);
    p.area_m2 = f.real(2, 0);
    p.i1_m4 = f.real(3, 0);
    p.i2_m4 = f.real(4, 0);
    p.j_m4 = f.real(5, 0);
    p.nonstructural_mass_kg_per_m = f.real(6, 0);
    p.k1 = f.real(16, 0);
    p.k2 = f.real(17, 0);
    p.i12_m4 = f.real(18, 0);
    model.properties.push_back(p);
  }
  for (const RawCard* c : by["PBARL"]) {
    Fields f(*c, {"PID", "MID", "GROUP", "TYPE"});
    BeamProperty p = property_of(*c, f);
    const std::string type = f.text(3);
    std::vector<double> dims;
    std::size_t k = 8;
    for (; k < f.size() && !f.blank(k); ++k) dims.push_back(f.real(k));
    const auto n = kPbarlDimensions.count(type) ? kPbarlDimensions.at(type) : 0;
    if (n > 0 && dims.size() > n) {  // the value after the dimensions is NSM
      p.nonstructural_mass_kg_per_m = dims[n];
      dims.resize(n);
    }
    const SectionConstants s = pbarl_section(type, dims, p.source.where());
    p.area_m2 = s.area_m2;
    p.i1_m4 = s.i1_m4;
    p.i2_m4 = s.i2_m4;
    p.j_m4 = s.j_m4;
    model.properties.push_back(p);
  }
  for (const RawCard* c : by["PBEAM"]) {
    Fields f(*c, {"PID", "MID", "A(A)", "I1(A)", "I2(A)", "I12(A)", "J(A)", "NSM(A)"});
    BeamProperty p = property_of(*c, f);
    p.area_m2 = f.real(2, 0);
    p.i1_m4 = f.real(3, 0);
    p.i2_m4 = f.real(4, 0);
    p.i12_m4 = f.real(5, 0);
    p.j_m4 = f.real(6, 0);
    p.nonstructural_mass_kg_per_m = f.real(7, 0);
    model.properties.push_back(p);
  }
  for (const std::string kind : {"CBAR", "CBEAM"}) {
    for (const RawCard* c : by[kind]) {
      Fields f(*c, {"EID", "PID", "GA", "GB", "X1 or G0", "X2", "X3", "OFFT", "PA", "PB", "W1A", "W2A", "W3A", "W1B", "W2B",
                    "W3B"});
      BeamElement e;
      e.id = f.integer(0);
      e.source = named(*c, e.id);
      e.property = f.integer(1, e.id);
      e.node_a = f.integer(2);
      e.node_b = f.integer(3);
      const StickNode& ga = grid(e.node_a, e.source, "GA");
      const StickNode& gb = grid(e.node_b, e.source, "GB");
      // OFFT (CBAR; CBEAM's field 8 may be BIT, a real, read as GGG): the
      // system of v (G: GA's displacement system, B: basic), then of the
      // offsets at A and at B (G: that GRID's displacement system, O: the
      // element's, its x from GA to GB and v, as before the offsets move it).
      std::string offt = f.blank(7) ? "GGG" : f.raw(7);
      for (char& ch : offt) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
      const bool bit = kind == "CBEAM" && offt.find_first_not_of("0123456789.+-EeDd") == std::string::npos;
      if (bit) offt = "GGG";
      if (offt.size() != 3 || (offt[0] != 'G' && offt[0] != 'B') || (offt[1] != 'G' && offt[1] != 'O') ||
          (offt[2] != 'G' && offt[2] != 'O')) {
        throw InvalidInput(f.where(7) + " = '" + f.raw(7) + "': allowed GGG (blank), BGG, GGO, BGO, GOG, BOG, GOO, BOO "
                           "(v in GA's displacement system or basic; each end's offset in its GRID's or the element's)");
      }
      if (f.is_integer(4)) {
        e.orientation = grid(f.integer(4), e.source, "G0").position_m - ga.position_m;
      } else {
        const Vector3d v(f.real(4), f.real(5, 0), f.real(6, 0));
        e.orientation = offt[0] == 'B' ? v : Vector3d(ga.displacement_axes * v);
      }
      auto element_axes = [&]() {
        const Vector3d d = gb.position_m - ga.position_m;
        const Vector3d z = d.cross(e.orientation);
        if (!(d.norm() > 0) || z.norm() <= 1e-9 * d.norm() * std::max(1.0, e.orientation.norm())) {
          throw InvalidInput(e.source.where() + ": OFFT = " + offt + " gives offsets in the element's system, but GA and "
                             "GB coincide or v lies along GA-GB; give v across the element");
        }
        Eigen::Matrix3d axes;
        axes.col(0) = d.normalized();
        axes.col(2) = z.normalized();
        axes.col(1) = axes.col(2).cross(axes.col(0));
        return axes;
      };
      auto pins = [&](std::size_t k) {
        if (f.blank(k)) return std::string();
        const std::string p = f.raw(k);
        for (char ch : p) {
          if (ch < '1' || ch > '6') throw InvalidInput(f.where(k) + " = '" + p + "' must be digits 1 to 6 (released element DOFs)");
        }
        return p == "0" ? std::string() : p;
      };
      e.pins_a = pins(8);
      e.pins_b = pins(9);
      const Vector3d wa(f.real(10, 0), f.real(11, 0), f.real(12, 0)), wb(f.real(13, 0), f.real(14, 0), f.real(15, 0));
      e.offset_a_m = offt[1] == 'O' ? Vector3d(element_axes() * wa) : Vector3d(ga.displacement_axes * wa);
      e.offset_b_m = offt[2] == 'O' ? Vector3d(element_axes() * wb) : Vector3d(gb.displacement_axes * wb);
      model.beams.push_back(e);
    }
  }
  for (const RawCard* c : by["CONM2"]) {
    Fields f(*c, {"EID", "G", "CID", "M", "X1", "X2", "X3", "", "I11", "I21", "I22", "I31", "I32", "I33"});
    PointMass m;
    m.id = f.integer(0);
    m.source = named(*c, m.id);
    m.node = f.integer(1);
    const StickNode& g = grid(m.node, m.source, "G");
    const int cid = f.integer(2, 0);
    m.mass_kg = f.real(3, 0);
    const Vector3d x(f.real(4, 0), f.real(5, 0), f.real(6, 0));
    const Matrix3d j = inertia_tensor(f.real(8, 0), f.real(9, 0), f.real(10, 0), f.real(11, 0), f.real(12, 0), f.real(13, 0));
    if (cid == -1) {  // X is the centre of gravity in basic
      m.offset_m = x - g.position_m;
      m.inertia_kg_m2 = j;
    } else {
      const Frame& fr = frame_of(cid, m.source);
      m.offset_m = fr.axes * x;
      m.inertia_kg_m2 = fr.axes * j * fr.axes.transpose();
    }
    model.masses.push_back(m);
  }
  for (const RawCard* c : by["CONM1"]) {
    // The lower triangle, row by row: M11, M21, M22, M31, ..., M66.
    Fields f(*c, {"EID", "G", "CID", "M11", "M21", "M22", "M31", "M32", "M33", "M41", "M42", "M43", "M44", "M51",
                  "M52", "M53", "M54", "M55", "M61", "M62", "M63", "M64", "M65", "M66"});
    NodeMassMatrix m;
    m.id = f.integer(0);
    m.source = named(*c, m.id);
    m.node = f.integer(1);
    grid(m.node, m.source, "G");  // the GRID must exist
    const int cid = f.integer(2, 0);
    std::size_t k = 3;
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j <= i; ++j, ++k) m.mass(i, j) = m.mass(j, i) = f.real(k, 0);
    }
    // CID: the system the matrix is given in (0 or blank: basic).
    const Matrix3d axes = frame_of(cid, m.source).axes;
    Eigen::Matrix<double, 6, 6> r = Eigen::Matrix<double, 6, 6>::Zero();
    r.topLeftCorner<3, 3>() = axes;
    r.bottomRightCorner<3, 3>() = axes;
    m.mass = r * m.mass * r.transpose();
    model.mass_matrices.push_back(m);
  }
  // AEFACT lists (CAERO1's LSPAN); PAERO1 carries nothing a flat lattice uses.
  std::map<int, std::vector<double>> aefact;
  for (const RawCard* c : by["AEFACT"]) {
    Fields f(*c, {"SID"});
    std::vector<double>& list = aefact[f.integer(0)];
    for (std::size_t k = 1; k < f.size(); ++k) {
      if (!f.blank(k)) list.push_back(f.real(k));
    }
  }
  for (const RawCard* c : by["CAERO1"]) {
    Fields f(*c, {"EID", "PID", "CP", "NSPAN", "NCHORD", "LSPAN", "LCHORD", "IGID", "X1", "Y1", "Z1", "X12", "X4", "Y4",
                  "Z4", "X43"});
    AeroPanels p;
    p.id = f.integer(0);
    p.source = named(*c, p.id);
    const Frame& cp = frame_of(f.integer(2, 0), p.source);
    p.root_leading_edge_m = cp.origin + cp.axes * Vector3d(f.real(8), f.real(9), f.real(10));
    p.tip_leading_edge_m = cp.origin + cp.axes * Vector3d(f.real(12), f.real(13), f.real(14));
    p.root_chord_m = f.real(11);
    p.tip_chord_m = f.real(15);
    if (!(p.root_chord_m >= 0) || !(p.tip_chord_m >= 0) || !(p.root_chord_m + p.tip_chord_m > 0)) {
      throw InvalidInput(p.source.where() + ": X12 = " + format_value(p.root_chord_m) + " and X43 = " +
                         format_value(p.tip_chord_m) + " must be >= 0 and not both 0 (the chords)");
    }
    const int nspan = f.integer(3, 0), nchord = f.integer(4, 0), lspan = f.integer(5, 0), lchord = f.integer(6, 0);
    // LSPAN / LCHORD: an AEFACT of fractions rising from 0 to 1 (then
    // NSPAN / NCHORD are not read), or NSPAN / NCHORD equal divisions.
    auto divisions = [&](int list, std::size_t list_field, int count, std::size_t count_field, int most,
                         const char* what) {
      std::vector<double> out;
      if (list != 0) {
        const auto it = aefact.find(list);
        if (it == aefact.end()) throw InvalidInput(f.where(list_field) + " = " + std::to_string(list) + " has no AEFACT");
        out = it->second;
        for (std::size_t k = 0; k < out.size(); ++k) {
          const bool rising = k == 0 || out[k] > out[k - 1];
          if (!rising || out[k] < 0 || out[k] > 1) {
            throw InvalidInput(p.source.where() + ": AEFACT " + std::to_string(list) + " must rise from 0 to 1 (" + what +
                               " fractions), has " + format_value(out[k]) + " at position " + std::to_string(k + 1));
          }
        }
        if (out.size() < 2 || out.front() != 0 || out.back() != 1) {
          throw InvalidInput(p.source.where() + ": AEFACT " + std::to_string(list) + " must start at 0 and end at 1");
        }
        if (static_cast<int>(out.size()) - 1 > most) {
          throw InvalidInput(p.source.where() + ": AEFACT " + std::to_string(list) + " gives " +
                             std::to_string(out.size() - 1) + " " + what + " divisions; at most " + std::to_string(most));
        }
      } else {
        if (count < 1 || count > most) {
          throw InvalidInput(f.where(count_field) + " = " + std::to_string(count) + " must be in [1, " +
                             std::to_string(most) + "]");
        }
        for (int k = 0; k <= count; ++k) out.push_back(static_cast<double>(k) / count);
      }
      return out;
    };
    p.span_fractions = divisions(lspan, 5, nspan, 3, 200, "span");
    p.chord_fractions = divisions(lchord, 6, nchord, 4, 50, "chord");
    model.aero_panels.push_back(p);
  }
  for (const RawCard* c : by["RBE2"]) {
    Fields f(*c, {"EID", "GN", "CM"});
    RigidLink r;
    r.id = f.integer(0);
    r.source = named(*c, r.id);
    r.independent = f.integer(1);
    r.components = f.raw(2);
    for (std::size_t k = 3; k < f.size(); ++k) {
      if (f.blank(k)) continue;
      if (!f.is_integer(k)) break;  // ALPHA, a real, ends the list
      r.dependent.push_back(f.integer(k));
    }
    if (r.dependent.empty()) throw InvalidInput(r.source.where() + ": no dependent GRID (GM1, ...)");
    model.rigid_links.push_back(r);
  }
  for (const RawCard* c : by["SPC1"]) {
    Fields f(*c, {"SID", "C", "G1", "G2 or THRU"});
    Constraint k;
    k.source = named(*c, f.integer(0));
    k.components = f.raw(1);
    if (f.text(3) == "THRU") {
      const int a = f.integer(2), b = f.integer(4);
      for (const auto& n : model.nodes) if (n.id >= a && n.id <= b) k.nodes.push_back(n.id);
      if (k.nodes.empty()) throw InvalidInput(k.source.where() + ": no GRID in " + std::to_string(a) + " THRU " + std::to_string(b));
    } else {
      for (std::size_t i = 2; i < f.size(); ++i) if (!f.blank(i)) k.nodes.push_back(f.integer(i));
    }
    model.constraints.push_back(k);
  }
  return model;
}


using free_field::Card;

std::string write_bulk_data(const StickModel& model) {
  // No file name: the same model gives the same text wherever it was read from
  // (a study folder's copy of a deck is the same LoadsRequest as the deck).
  std::string out = "$ flexmdo: a stick model written back as read (free field, SI)\nBEGIN BULK\n";
  // Displacement systems other than basic: a CORD2R each (origin, z, x in basic).
  std::map<int, int> cd_of;  // node index -> CORD2R id
  int next_cord = 900000;
  for (std::size_t n = 0; n < model.nodes.size(); ++n) {
    const Matrix3d& a = model.nodes[n].displacement_axes;
    if ((a - Matrix3d::Identity()).cwiseAbs().maxCoeff() == 0) continue;
    const int id = next_cord++;
    cd_of[static_cast<int>(n)] = id;
    const Vector3d z = a.col(2), x = a.col(0);
    out += Card("CORD2R").i(id).i(0).r(0).r(0).r(0).r(z.x()).r(z.y()).r(z.z()).r(x.x()).r(x.y()).r(x.z()).line();
  }
  std::map<int, const StickNode*> by_id;
  for (std::size_t n = 0; n < model.nodes.size(); ++n) {
    const StickNode& g = model.nodes[n];
    by_id[g.id] = &g;
    Card c("GRID");
    c.i(g.id).blank().r(g.position_m.x()).r(g.position_m.y()).r(g.position_m.z());
    if (cd_of.count(static_cast<int>(n))) c.i(cd_of[static_cast<int>(n)]);
    out += c.line();
  }
  for (const BeamProperty& p : model.properties) {
    out += Card("MAT1").i(p.id).r(p.e_Pa).r(p.g_Pa).blank().r(p.density_kg_per_m3).line();
    out += Card("PBAR").i(p.id).i(p.id).r(p.area_m2).r(p.i1_m4).r(p.i2_m4).r(p.j_m4).r(p.nonstructural_mass_kg_per_m)
               .blank().blank(8).r(p.k1).r(p.k2).r(p.i12_m4).line();
  }
  for (const BeamElement& e : model.beams) {
    const Matrix3d& ga = by_id.at(e.node_a)->displacement_axes;
    const Matrix3d& gb = by_id.at(e.node_b)->displacement_axes;
    const Vector3d v = ga.transpose() * e.orientation;  // X1-X3 are in GA's displacement system
    const Vector3d wa = ga.transpose() * e.offset_a_m, wb = gb.transpose() * e.offset_b_m;
    out += Card("CBAR").i(e.id).i(e.property).i(e.node_a).i(e.node_b).r(v.x()).r(v.y()).r(v.z()).blank()
               .f(e.pins_a).f(e.pins_b).r(wa.x()).r(wa.y()).r(wa.z()).r(wb.x()).r(wb.y()).r(wb.z()).line();
  }
  for (const PointMass& m : model.masses) {
    const Matrix3d& j = m.inertia_kg_m2;  // Nastran's signs: I21 = -J_yx, ...
    out += Card("CONM2").i(m.id).i(m.node).i(0).r(m.mass_kg).r(m.offset_m.x()).r(m.offset_m.y()).r(m.offset_m.z())
               .blank().r(j(0, 0)).r(-j(1, 0)).r(j(1, 1)).r(-j(2, 0)).r(-j(2, 1)).r(j(2, 2)).line();
  }
  for (const NodeMassMatrix& m : model.mass_matrices) {
    Card c("CONM1");
    c.i(m.id).i(m.node).i(0);
    for (int i = 0; i < 6; ++i)
      for (int k = 0; k <= i; ++k) c.r(m.mass(i, k));
    out += c.line();
  }
  for (const RigidLink& r : model.rigid_links) {
    Card c("RBE2");
    c.i(r.id).i(r.independent).f(r.components);
    for (int d : r.dependent) c.i(d);
    out += c.line();
  }
  int factors = 800000;
  for (const AeroPanels& p : model.aero_panels) {
    const int list = factors++, chord_list = factors++;
    Card a("AEFACT"), c("AEFACT");
    a.i(list);
    for (double e : p.span_fractions) a.r(e);
    c.i(chord_list);
    for (double e : p.chord_fractions) c.r(e);
    out += a.line();
    out += c.line();
    out += Card("CAERO1").i(p.id).blank().i(0).blank().blank().i(list).i(chord_list).blank()
               .r(p.root_leading_edge_m.x()).r(p.root_leading_edge_m.y()).r(p.root_leading_edge_m.z()).r(p.root_chord_m)
               .r(p.tip_leading_edge_m.x()).r(p.tip_leading_edge_m.y()).r(p.tip_leading_edge_m.z()).r(p.tip_chord_m)
               .line();
  }
  int sid = 1;
  for (const Constraint& k : model.constraints) {
    Card c("SPC1");
    c.i(sid).f(k.components);
    for (int n : k.nodes) c.i(n);
    out += c.line();
  }
  return out + "ENDDATA\n";
}

}  // namespace flexmdo::loads
