// DAVE-ML 2.0 (AIAA S-119-2011) and JSBSim output of aerodynamic tables, and the DAVE-ML reader.
#include "capsule/common/fingerprint.hpp"
#include "capsule/common/angles.hpp"
#include "capsule/common/units.hpp"
#include "capsule/aero/daveml.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <ctime>
#include <fstream>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>

#include <pugixml.hpp>

#include "capsule/common/atomic_file.hpp"
#include "capsule/common/interpolation.hpp"
#include "capsule/common/error.hpp"
#include "capsule/common/input_file.hpp"
#include "capsule/geometry/mesh.hpp"

namespace capsule::aero {
namespace {

namespace fs = std::filesystem;

constexpr double kFoot_m = 0.3048;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kSlots = 1 + static_cast<int>(kNumParts);
constexpr const char* kDaveNamespace = "http://daveml.org/2010/DAVEML";
constexpr const char* kDaveDoctype =
    "DAVEfunc PUBLIC \"-//AIAA//DTD for Flight Dynamic Models - Functions 2.0//EN\" "
    "\"http://daveml.org/DTDs/2p0/DAVEfunc.dtd\"";

// The three inputs, in the order of the table's axes.
constexpr std::array<const char*, 3> kInputIDs = {"MACH", "ALPHA", "BETA"};
constexpr std::array<const char*, 3> kInputNames = {"mach", "angleOfAttack", "angleOfSideslip"};
constexpr std::array<const char*, 3> kInputUnits = {"nd", "deg", "deg"};

// Long names of the coefficients (kCoefNames order) and their sign conventions (docs/notation.md).
constexpr std::array<const char*, kNumCoefs> kCoefLongNames = {
    "axialForceCoefficient",    "sideForceCoefficient",      "normalForceCoefficient",
    "rollingMomentCoefficient", "pitchingMomentCoefficient", "yawingMomentCoefficient",
    "liftCoefficient",          "dragCoefficient",           "crosswindForceCoefficient"};
constexpr std::array<const char*, kNumCoefs> kCoefMeanings = {
    "Axial-force coefficient C_A = -F_x/(q S) in body axes B (x_B along the symmetry axis, forward, out of the "
    "heat shield): positive for a force pushing aft.",
    "Side-force coefficient C_Y = F_y/(q S) in body axes B (y_B completes the right-handed frame).",
    "Normal-force coefficient C_N = -F_z/(q S) in body axes B (z_B toward the side of the CG offset): positive "
    "for a force toward -z_B.",
    "Rolling-moment coefficient C_l = M_x/(q S c) about the moment reference point (MRC_X, MRC_Y, MRC_Z), "
    "right-handed about +x_B.",
    "Pitching-moment coefficient C_m = M_y/(q S c) about the moment reference point (MRC_X, MRC_Y, MRC_Z), "
    "right-handed about +y_B: positive nose-up.",
    "Yawing-moment coefficient C_n = M_z/(q S c) about the moment reference point (MRC_X, MRC_Y, MRC_Z), "
    "right-handed about +z_B.",
    "Lift coefficient C_L = -F.z_W/(q S), wind axis z_W = (-sin a, 0, cos a) in body axes; at beta = 0, "
    "C_L = C_N cos a - C_A sin a. A Gemini-type capsule trimmed at alpha > 0 with its CG toward +z_B has "
    "C_L < 0: its lift points toward +z_B (lift-up flight rolls +z_B away from the Earth).",
    "Drag coefficient C_D = -F.x_W/(q S), x_W the direction of the capsule's velocity relative to the air, "
    "(cos a cos b, sin b, sin a cos b) in body axes; at beta = 0, C_D = C_A cos a + C_N sin a.",
    "Crosswind-force coefficient C_C = F.y_W/(q S), wind axis y_W = (-cos a sin b, cos b, -sin a sin b) in body "
    "axes."};

std::string part_name(int slot) { return std::string(geometry::to_string(geometry::kAllParts[slot - 1])); }
std::string output_id(int slot, std::size_t coef) {
  return slot == 0 ? std::string(kCoefNames[coef]) : std::string(kCoefNames[coef]) + "_" + part_name(slot);
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string collapse_space(const std::string& s) {
  std::string out;
  bool space = false;
  for (char ch : s) {
    if (std::isspace(static_cast<unsigned char>(ch))) {
      space = !out.empty();
    } else {
      if (space) out += ' ';
      space = false;
      out += ch;
    }
  }
  return out;
}


// The checks both writers make; `where` names the file.
void check_writable(const AeroTable& t, const std::string& where) {
  if (t.mach().empty() || t.alpha_rad().empty() || t.beta_rad().empty())
    throw InputError(where + ": the aero table is empty");
  const Reference& r = t.reference();
  if (!(r.area_m2 > 0.0) || !std::isfinite(r.area_m2) || !(r.length_m > 0.0) || !std::isfinite(r.length_m) ||
      !r.point_B.allFinite())
    throw InputError(where + ": the table's reference area and length must be positive and its moment point finite");
  for (std::size_t im = 0; im < t.mach().size(); ++im)
    for (std::size_t ia = 0; ia < t.alpha_rad().size(); ++ia)
      for (std::size_t ib = 0; ib < t.beta_rad().size(); ++ib)
        for (int slot = 0; slot < kSlots; ++slot) {
          if (slot > 0 && !t.parts_present()[slot - 1]) continue;
          for (std::size_t j = 0; j < kNumCoefs; ++j)
            if (!std::isfinite(t.at(im, ia, ib, slot, static_cast<Coef>(j))))
              throw InputError(where + ": non-finite " + output_id(slot, j) + " at M " + number_text(t.mach()[im]) +
                               ", alpha " + number_text(t.alpha_rad()[ia] / kDeg) + " deg, beta " +
                               number_text(t.beta_rad()[ib] / kDeg) + " deg");
        }
}

// Small builders over pugixml (which escapes text and attributes).
pugi::xml_node add(pugi::xml_node parent, const char* name) { return parent.append_child(name); }
/// Text XML 1.0 can hold: the C0 control characters other than tab, newline and carriage
/// return are not allowed even as references, so they become '?' (a case name with an ESC).
std::string xml_safe(std::string t) {
  for (char& c : t)
    if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') c = '?';
  return t;
}
pugi::xml_node add(pugi::xml_node parent, const char* name, const std::string& text) {
  pugi::xml_node n = parent.append_child(name);
  n.text().set(xml_safe(text).c_str());
  return n;
}
void attr(pugi::xml_node n, const char* name, const std::string& value) {
  n.append_attribute(name).set_value(xml_safe(value).c_str());
}
void comment(pugi::xml_node parent, const std::string& text) {
  // "--" may not appear inside an XML comment.
  std::string t = xml_safe(text);
  for (std::size_t p; (p = t.find("--")) != std::string::npos;) t.replace(p, 2, "- -");
  parent.append_child(pugi::node_comment).set_value(t.c_str());
}
std::string to_xml(const pugi::xml_document& doc) {
  std::ostringstream os;
  doc.save(os, "  ", pugi::format_indent, pugi::encoding_utf8);
  return os.str();
}
void add_declaration(pugi::xml_document& doc) {
  pugi::xml_node decl = doc.append_child(pugi::node_declaration);
  decl.append_attribute("version").set_value("1.0");
  decl.append_attribute("encoding").set_value("UTF-8");
}

// Numbers, `per_line` to a line, comma separated, indented for a child of a child of the root.
std::string number_block(const std::vector<double>& v, std::size_t per_line, const std::string& indent) {
  std::string s = "\n";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i % per_line == 0) s += indent;
    s += number_text(v[i]);
    if (i + 1 < v.size()) s += (i + 1) % per_line == 0 ? ",\n" : ", ";
  }
  s += "\n" + indent.substr(0, indent.size() >= 2 ? indent.size() - 2 : 0);
  return s;
}


// ---- reading ----

struct Reader {
  fs::path path;
  std::string text;

  std::string file() const { return "DAVE-ML file '" + path.string() + "'"; }
  std::size_t line_of(std::ptrdiff_t offset) const {
    const auto end = text.begin() + std::min<std::ptrdiff_t>(offset, static_cast<std::ptrdiff_t>(text.size()));
    return 1 + static_cast<std::size_t>(std::count(text.begin(), end, '\n'));
  }
  std::string at(pugi::xml_node n) const {
    const std::ptrdiff_t off = n.offset_debug();
    return off >= 0 ? file() + " line " + std::to_string(line_of(off)) : file();
  }
  [[noreturn]] void fail(pugi::xml_node n, const std::string& what) const { throw InputError(at(n) + ": " + what); }

  // The text of an element, its comments left out (data tables often carry them).
  static std::string text_of(pugi::xml_node n) {
    std::string s;
    for (pugi::xml_node c : n.children())
      if (c.type() == pugi::node_pcdata || c.type() == pugi::node_cdata) s += c.value();
    return s;
  }
  double number(pugi::xml_node n, std::string token, const std::string& what) const {
    if (!token.empty() && token[0] == '+') token.erase(0, 1);
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
    if (token.empty() || ec != std::errc() || ptr != token.data() + token.size() || !std::isfinite(v))
      fail(n, what + ": '" + token + "' is not a finite number");
    return v;
  }
  std::vector<double> numbers(pugi::xml_node n, const std::string& what) const {
    std::string s = text_of(n);
    std::replace(s.begin(), s.end(), ',', ' ');
    std::istringstream is(s);
    std::vector<double> out;
    for (std::string tok; is >> tok;) out.push_back(number(n, tok, what));
    return out;
  }
  double attribute_number(pugi::xml_node n, const char* name, const std::string& what) const {
    return number(n, collapse_space(n.attribute(name).value()), what + " " + name);
  }
};

struct Var {
  std::string id, name, units;
  bool has_initial = false, has_calculation = false;
  double initial = 0.0, min_value = -kInf, max_value = kInf;
  pugi::xml_node node;
};

int input_of(const Var& v) {
  for (int k = 0; k < 3; ++k)
    if (v.id == kInputIDs[k] || v.name == kInputNames[k]) return k;
  return -1;
}

// Factor from `units` to the canonical units of input k (Mach nd, angles rad); 0 if not allowed.
double input_factor(int k, const std::string& units) {
  const std::string u = lower(collapse_space(units));
  if (k == 0) return u.empty() || u == "nd" ? 1.0 : 0.0;
  if (u == "deg") return kDeg;
  if (u == "rad") return 1.0;
  return 0.0;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// DAVE-ML writer

void write_daveml(const AeroTable& t, const fs::path& path, const DaveMLOptions& o) {
  const std::string where = "DAVE-ML file '" + path.string() + "'";
  check_writable(t, where);
  if (!(o.check_tolerance >= 0.0) || !std::isfinite(o.check_tolerance))
    throw InputError(where + ": the check tolerance must be finite and non-negative");
  const auto& M = t.mach();
  const auto& A = t.alpha_rad();
  const auto& B = t.beta_rad();
  const Reference& ref = t.reference();

  std::vector<std::array<double, 3>> checks = o.check_points_mach_alpha_rad_beta_rad;
  if (checks.empty()) {
    auto mid = [](const std::vector<double>& v) {
      if (v.size() == 1) return v[0];
      const std::size_t i = (v.size() - 2) / 2;
      return 0.5 * (v[i] + v[i + 1]);
    };
    checks = {{M.front(), A.front(), B.front()}, {mid(M), mid(A), mid(B)}, {M.back(), A.back(), B.back()}};
  }
  for (const auto& c : checks)
    if (!std::isfinite(c[0]) || !std::isfinite(c[1]) || !std::isfinite(c[2]))
      throw InputError(where + ": a check point is not finite");

  std::vector<std::pair<int, std::size_t>> outputs;  // (slot, coefficient)
  for (int slot = 0; slot < kSlots; ++slot) {
    if (slot > 0 && !t.parts_present()[slot - 1]) continue;
    for (std::size_t j = 0; j < kNumCoefs; ++j) outputs.emplace_back(slot, j);
  }

  pugi::xml_document doc;
  add_declaration(doc);
  doc.append_child(pugi::node_doctype).set_value(kDaveDoctype);
  pugi::xml_node root = doc.append_child("DAVEfunc");
  attr(root, "xmlns", kDaveNamespace);
  comment(root,
          " Written by capsule: static hypersonic aerodynamics of a blunt capsule (modified Newtonian panel "
          "method). Conventions (capsule docs/notation.md): body axes B with the origin at the heat-shield apex "
          "(the nose), x_B along the symmetry axis pointing forward out of the heat shield, z_B toward the side "
          "of the CG offset, y_B completing a right-handed frame; the capsule's velocity relative to the air is "
          "v_B = V (cos a cos b, sin b, sin a cos b). Forces over q S, moments about the moment reference point "
          "(MRC_X, MRC_Y, MRC_Z) over q S c. Each gridded table varies the last breakpoint (BETA) fastest, then "
          "ALPHA, then MACH. Outputs are clamped at the table's ends. ");

  // fileHeader
  pugi::xml_node header = add(root, "fileHeader");
  attr(header, "name", o.name.empty() ? "capsule aerodynamic table" : o.name);
  pugi::xml_node author = add(header, "author");
  attr(author, "name", o.creator.empty() ? "capsule" : o.creator);
  attr(author, "org", o.organisation.empty() ? "capsule" : o.organisation);
  attr(add(header, "creationDate"), "date", o.creation_date.empty() ? today_utc() : o.creation_date);
  add(header, "fileVersion", "capsule DAVE-ML writer 1");
  std::string description = o.description.empty() ? t.description : o.description;
  if (description.empty())
    description = "Aerodynamic coefficients of a capsule over Mach number, angle of attack and sideslip.";
  add(header, "description", description);
  pugi::xml_node reference = add(header, "reference");
  attr(reference, "refID", "NAL_TR_651");
  attr(reference, "author", "H. Mori");
  attr(reference, "title", "Trajectories and Dynamics for the Recovery of Space Vehicles of Gemini Capsule Type");
  attr(reference, "accession", "NAL TR-651, National Aerospace Laboratory, Japan");
  attr(reference, "date", "1981-01");

  // Constants: the reference quantities.
  struct Constant {
    const char* id;
    const char* name;
    const char* units;
    double value;
    const char* text;
  };
  const std::array<Constant, 5> constants = {{
      {"REF_AREA", "referenceArea", "m2", ref.area_m2, "Reference area S of all coefficients, m^2."},
      {"REF_LENGTH", "referenceLength", "m", ref.length_m,
       "Reference length c of all three moment coefficients (C_l, C_m and C_n alike), m."},
      {"MRC_X", "momentReferencePoint_X", "m", ref.point_B.x(),
       "Moment reference point (usually the CG), x_B from the heat-shield apex, m (the afterbody lies at "
       "negative x_B)."},
      {"MRC_Y", "momentReferencePoint_Y", "m", ref.point_B.y(), "Moment reference point, y_B, m."},
      {"MRC_Z", "momentReferencePoint_Z", "m", ref.point_B.z(),
       "Moment reference point, z_B (toward the CG offset), m."},
  }};
  for (const Constant& c : constants) {
    pugi::xml_node v = add(root, "variableDef");
    attr(v, "name", c.name);
    attr(v, "varID", c.id);
    attr(v, "units", c.units);
    attr(v, "initialValue", number_text(c.value));
    add(v, "description", c.text);
  }

  // Inputs.
  const std::array<const char*, 3> input_text = {
      "Mach number of the free stream.",
      "Angle of attack a, deg: v_B = V (cos a cos b, sin b, sin a cos b) is the capsule's velocity relative to "
      "the air in body axes, a = atan2(v_z, v_x).",
      "Angle of sideslip b, deg: b = asin(v_y / V)."};
  for (int k = 0; k < 3; ++k) {
    pugi::xml_node v = add(root, "variableDef");
    attr(v, "name", kInputNames[k]);
    attr(v, "varID", kInputIDs[k]);
    attr(v, "units", kInputUnits[k]);
    add(v, "description", input_text[k]);
    add(v, "isInput");
  }

  // Outputs.
  for (const auto& [slot, j] : outputs) {
    pugi::xml_node v = add(root, "variableDef");
    attr(v, "name", slot == 0 ? std::string(kCoefLongNames[j]) : std::string(kCoefLongNames[j]) + "_" + part_name(slot));
    attr(v, "varID", output_id(slot, j));
    attr(v, "units", "nd");
    std::string text = kCoefMeanings[j];
    if (slot > 0)
      text += " The share of the part '" + part_name(slot) + "' alone (the parts present add up to the total).";
    add(v, "description", text);
    add(v, "isOutput");
  }

  // Breakpoints (angles in degrees).
  std::vector<double> A_deg(A.size()), B_deg(B.size());
  // As the case gave them (30, not 29.999999999999996); the same radians either way.
  std::transform(A.begin(), A.end(), A_deg.begin(), [](double a) { return capsule::degrees_as_given(a); });
  std::transform(B.begin(), B.end(), B_deg.begin(), [](double b) { return capsule::degrees_as_given(b); });
  const std::array<const char*, 3> bp_ids = {"MACH_PTS", "ALPHA_PTS", "BETA_PTS"};
  const std::array<const std::vector<double>*, 3> bp_vals = {&M, &A_deg, &B_deg};
  for (int k = 0; k < 3; ++k) {
    pugi::xml_node bp = add(root, "breakpointDef");
    attr(bp, "name", std::string(kInputNames[k]) + "_breakpoints");
    attr(bp, "bpID", bp_ids[k]);
    attr(bp, "units", kInputUnits[k]);
    add(bp, "description", std::string("Breakpoints of ") + kInputIDs[k] + ", " + kInputUnits[k] + ".");
    add(bp, "bpVals", number_block(*bp_vals[k], 6, "      "));
  }

  // Tables: Mach, alpha, beta nested, beta fastest (the DAVE-ML order and AeroTable's own).
  for (const auto& [slot, j] : outputs) {
    const std::string id = output_id(slot, j);
    pugi::xml_node gt = add(root, "griddedTableDef");
    attr(gt, "name", id + "_table");
    attr(gt, "gtID", id + "_table");
    attr(gt, "units", "nd");
    pugi::xml_node refs = add(gt, "breakpointRefs");
    for (const char* b : bp_ids) attr(add(refs, "bpRef"), "bpID", b);
    std::vector<double> data;
    data.reserve(M.size() * A.size() * B.size());
    for (std::size_t im = 0; im < M.size(); ++im)
      for (std::size_t ia = 0; ia < A.size(); ++ia)
        for (std::size_t ib = 0; ib < B.size(); ++ib) data.push_back(t.at(im, ia, ib, slot, static_cast<Coef>(j)));
    add(gt, "dataTable", number_block(data, std::max<std::size_t>(B.size(), 1), "      "));
  }

  // Functions.
  for (const auto& [slot, j] : outputs) {
    const std::string id = output_id(slot, j);
    pugi::xml_node fn = add(root, "function");
    attr(fn, "name", id + "_fn");
    add(fn, "description", id + " as a function of MACH, ALPHA and BETA: multilinear, clamped at the ends.");
    for (const char* in : kInputIDs) {
      pugi::xml_node r = add(fn, "independentVarRef");
      attr(r, "varID", in);
      attr(r, "interpolate", "linear");
      attr(r, "extrapolate", "neither");
    }
    attr(add(fn, "dependentVarRef"), "varID", id);
    pugi::xml_node defn = add(fn, "functionDefn");
    attr(defn, "name", id + "_defn");
    attr(add(defn, "griddedTableRef"), "gtID", id + "_table");
  }

  // Check data: the table's own interpolation at each point.
  pugi::xml_node check = add(root, "checkData");
  for (std::size_t s = 0; s < checks.size(); ++s) {
    const auto& [m, a, b] = checks[s];
    const TableSample sample = t.lookup(m, a, b);
    pugi::xml_node shot = add(check, "staticShot");
    attr(shot, "name", "check " + std::to_string(s + 1) + ": M " + number_text(m) + ", alpha " + number_text(a / kDeg) + " deg, beta " +
                           number_text(b / kDeg) + " deg" + (sample.clamped ? " (outside the table: clamped)" : ""));
    pugi::xml_node in = add(shot, "checkInputs");
    const std::array<double, 3> values = {m, capsule::degrees_as_given(a), capsule::degrees_as_given(b)};
    for (int k = 0; k < 3; ++k) {
      pugi::xml_node sig = add(in, "signal");
      add(sig, "signalName", kInputNames[k]);
      add(sig, "signalUnits", kInputUnits[k]);
      add(sig, "signalValue", number_text(values[k]));
    }
    pugi::xml_node out = add(shot, "checkOutputs");
    for (const auto& [slot, j] : outputs) {
      pugi::xml_node sig = add(out, "signal");
      add(sig, "signalName",
          slot == 0 ? std::string(kCoefLongNames[j]) : std::string(kCoefLongNames[j]) + "_" + part_name(slot));
      add(sig, "signalUnits", "nd");
      add(sig, "signalValue", number_text(sample.values[slot][j]));
      add(sig, "tol", number_text(o.check_tolerance));
    }
  }

  capsule::write_file_atomically(path, to_xml(doc));
}

// ---------------------------------------------------------------------------------------------
// DAVE-ML reader

DaveMLModel DaveMLModel::read(const fs::path& path) {
  Reader rd{path, {}};
  rd.text = read_input_file(path, "DAVE-ML file", kMaxTableFileBytes);
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_buffer(rd.text.data(), rd.text.size(), pugi::parse_default);
  if (!parsed)
    throw InputError(rd.file() + ": not XML: " + parsed.description() + " at byte " + std::to_string(parsed.offset) +
                     " (line " + std::to_string(rd.line_of(parsed.offset)) + ")");
  const pugi::xml_node root = doc.document_element();
  if (!root) throw InputError(rd.file() + ": no root element (expected <DAVEfunc>)");
  if (std::string(root.name()) != "DAVEfunc")
    rd.fail(root, "the root element is <" + std::string(root.name()) + ">, not <DAVEfunc>: not a DAVE-ML file");

  DaveMLModel model;
  model.path_ = path;
  model.description_ = collapse_space(Reader::text_of(root.child("fileHeader").child("description")));

  // Variables.
  std::map<std::string, Var> vars;
  std::map<std::string, std::string> id_of_name;
  for (pugi::xml_node v : root.children("variableDef")) {
    Var var;
    var.id = v.attribute("varID").value();
    var.name = v.attribute("name").value();
    var.units = v.attribute("units").value();
    var.node = v;
    if (var.id.empty()) rd.fail(v, "a variableDef without a varID");
    if (vars.count(var.id)) rd.fail(v, "varID '" + var.id + "' is defined twice");
    if (v.attribute("initialValue")) {
      var.has_initial = true;
      var.initial = rd.attribute_number(v, "initialValue", "variableDef '" + var.id + "'");
    }
    if (v.attribute("minValue")) var.min_value = rd.attribute_number(v, "minValue", "variableDef '" + var.id + "'");
    if (v.attribute("maxValue")) var.max_value = rd.attribute_number(v, "maxValue", "variableDef '" + var.id + "'");
    var.has_calculation = static_cast<bool>(v.child("calculation"));
    if (!var.name.empty() && !id_of_name.count(var.name)) id_of_name[var.name] = var.id;
    vars[var.id] = var;
  }
  auto variable = [&](pugi::xml_node n, const std::string& id, const std::string& role) -> const Var& {
    const auto it = vars.find(id);
    if (it == vars.end()) rd.fail(n, role + " refers to the unknown varID '" + id + "' (no variableDef defines it)");
    return it->second;
  };

  // Breakpoint sets and tables.
  struct Bp {
    std::vector<double> vals;
    std::string units;
    pugi::xml_node node;
  };
  std::map<std::string, Bp> bps;
  for (pugi::xml_node b : root.children("breakpointDef")) {
    const std::string id = b.attribute("bpID").value();
    if (id.empty()) rd.fail(b, "a breakpointDef without a bpID");
    if (bps.count(id)) rd.fail(b, "bpID '" + id + "' is defined twice");
    Bp bp{rd.numbers(b.child("bpVals"), "breakpointDef '" + id + "'"), b.attribute("units").value(), b};
    if (bp.vals.empty()) rd.fail(b, "breakpointDef '" + id + "' has no values");
    for (std::size_t i = 1; i < bp.vals.size(); ++i)
      if (!(bp.vals[i] > bp.vals[i - 1])) rd.fail(b, "the breakpoints of '" + id + "' are not strictly ascending");
    bps[id] = bp;
  }
  struct Table {
    std::vector<std::string> bp_ids;
    std::vector<double> data;
    pugi::xml_node node;
  };
  auto parse_table = [&](pugi::xml_node g) {
    Table tab;
    tab.node = g;
    const std::string label = std::string("table '") + (g.attribute("gtID") ? g.attribute("gtID").value() : g.attribute("name").value()) + "'";
    for (pugi::xml_node r : g.child("breakpointRefs").children("bpRef")) {
      const std::string id = r.attribute("bpID").value();
      if (!bps.count(id)) rd.fail(r, label + " refers to the unknown bpID '" + id + "'");
      tab.bp_ids.push_back(id);
    }
    if (tab.bp_ids.empty()) rd.fail(g, label + " has no breakpointRefs");
    if (!g.child("dataTable")) rd.fail(g, label + " has no dataTable");
    tab.data = rd.numbers(g.child("dataTable"), label);
    std::size_t need = 1;
    std::string dims;
    for (const auto& id : tab.bp_ids) {
      need *= bps[id].vals.size();
      dims += (dims.empty() ? "" : " x ") + id + " " + std::to_string(bps[id].vals.size());
    }
    if (tab.data.size() != need)
      rd.fail(g, label + " has " + std::to_string(tab.data.size()) + " values, but its breakpoints (" + dims +
                     ") need " + std::to_string(need));
    return tab;
  };
  std::map<std::string, Table> tables;
  for (pugi::xml_node g : root.children("griddedTableDef")) {
    const std::string id = g.attribute("gtID").value();
    if (id.empty()) rd.fail(g, "a top-level griddedTableDef without a gtID");
    if (tables.count(id)) rd.fail(g, "gtID '" + id + "' is defined twice");
    tables[id] = parse_table(g);
  }

  // Functions.
  std::set<std::string> defined_outputs;
  std::array<bool, 3> used{};
  for (pugi::xml_node fn : root.children("function")) {
    Function f;
    f.name = fn.attribute("name").value();
    const std::string label = "function '" + f.name + "'";
    struct In {
      const Var* var;
      pugi::xml_node node;
      std::vector<double> bp;  // file units (the breakpoints')
      std::string bp_units;
    };
    std::vector<In> ins;
    if (fn.child("independentVarPts")) {  // the simple form
      for (pugi::xml_node p : fn.children("independentVarPts")) {
        const Var& v = variable(p, p.attribute("varID").value(), label + "'s independentVarPts");
        In in{&v, p, rd.numbers(p, label), p.attribute("units") ? p.attribute("units").value() : v.units};
        for (std::size_t i = 1; i < in.bp.size(); ++i)
          if (!(in.bp[i] > in.bp[i - 1])) rd.fail(p, label + ": independentVarPts not strictly ascending");
        if (in.bp.empty()) rd.fail(p, label + ": empty independentVarPts");
        ins.push_back(in);
      }
      const pugi::xml_node dep = fn.child("dependentVarPts");
      if (!dep) rd.fail(fn, label + " has independentVarPts but no dependentVarPts");
      f.output = variable(dep, dep.attribute("varID").value(), label + "'s dependentVarPts").id;
      f.data = rd.numbers(dep, label);
      std::size_t need = 1;
      for (const In& in : ins) need *= in.bp.size();
      if (f.data.size() != need)
        rd.fail(dep, label + " has " + std::to_string(f.data.size()) + " dependent values, but its independentVarPts need " +
                         std::to_string(need));
    } else {
      std::vector<pugi::xml_node> refs;
      for (pugi::xml_node r : fn.children("independentVarRef")) refs.push_back(r);
      if (refs.empty()) rd.fail(fn, label + " has neither independentVarRef nor independentVarPts");
      const pugi::xml_node dep = fn.child("dependentVarRef");
      if (!dep) rd.fail(fn, label + " has no dependentVarRef");
      f.output = variable(dep, dep.attribute("varID").value(), label + "'s dependentVarRef").id;
      const pugi::xml_node defn = fn.child("functionDefn");
      if (!defn) rd.fail(fn, label + " has no functionDefn");
      Table tab;
      if (pugi::xml_node r = defn.child("griddedTableRef")) {
        const std::string id = r.attribute("gtID").value();
        if (!tables.count(id)) rd.fail(r, label + " refers to the unknown gtID '" + id + "'");
        tab = tables[id];
      } else if (pugi::xml_node g = defn.child("griddedTableDef")) {
        tab = parse_table(g);
      } else if (pugi::xml_node g1 = defn.child("griddedTable")) {  // DAVE-ML 1.x
        tab = parse_table(g1);
      } else if (defn.child("ungriddedTableRef") || defn.child("ungriddedTableDef") || defn.child("ungriddedTable")) {
        rd.fail(defn, label + " uses an ungridded table, which this reader does not read");
      } else {
        rd.fail(defn, label + "'s functionDefn has no gridded table");
      }
      if (tab.bp_ids.size() != refs.size())
        rd.fail(fn, label + " has " + std::to_string(refs.size()) + " independentVarRefs but its table has " +
                        std::to_string(tab.bp_ids.size()) + " breakpointRefs");
      for (std::size_t d = 0; d < refs.size(); ++d) {
        const Var& v = variable(refs[d], refs[d].attribute("varID").value(), label + "'s independentVarRef");
        const Bp& bp = bps[tab.bp_ids[d]];
        ins.push_back({&v, refs[d], bp.vals, bp.units.empty() ? v.units : bp.units});
      }
      f.data = std::move(tab.data);
    }
    if (defined_outputs.count(f.output)) rd.fail(fn, "varID '" + f.output + "' is the output of two functions");
    defined_outputs.insert(f.output);

    std::array<bool, 3> seen{};
    for (const In& in : ins) {
      const Var& v = *in.var;
      const int k = input_of(v);
      if (k < 0)
        rd.fail(in.node, label + " depends on '" + v.id + "', which is not one of MACH, ALPHA and BETA (by varID) "
                         "or mach, angleOfAttack and angleOfSideslip (by name)");
      if (v.has_calculation)
        rd.fail(v.node, "input '" + v.id + "' is computed by a MathML calculation, which this reader does not evaluate");
      if (seen[k]) rd.fail(in.node, label + " depends on " + kInputIDs[k] + " twice");
      seen[k] = used[k] = true;
      const double var_factor = input_factor(k, v.units);
      if (var_factor == 0.0)
        rd.fail(v.node, "variable '" + v.id + "' has units '" + v.units + "': " +
                            (k == 0 ? "Mach must be \"nd\"" : "an angle must be in \"deg\" or \"rad\""));
      const double bp_factor = input_factor(k, in.bp_units);
      if (bp_factor == 0.0) rd.fail(in.node, label + ": breakpoints of " + v.id + " in units '" + in.bp_units + "'");
      Dim dim;
      dim.input = k;
      dim.bp.resize(in.bp.size());
      std::transform(in.bp.begin(), in.bp.end(), dim.bp.begin(), [&](double x) { return x * bp_factor; });
      for (std::size_t i = 1; i < dim.bp.size(); ++i)
        if (!(dim.bp[i] > dim.bp[i - 1])) rd.fail(in.node, label + ": breakpoints of " + v.id + " not ascending");
      double lo = v.min_value, hi = v.max_value;
      if (in.node.attribute("min")) lo = std::max(lo, rd.attribute_number(in.node, "min", label));
      if (in.node.attribute("max")) hi = std::min(hi, rd.attribute_number(in.node, "max", label));
      dim.lo = lo * var_factor;
      dim.hi = hi * var_factor;
      const std::string interp = in.node.attribute("interpolate").value();
      if (interp == "discrete") dim.interpolation = Interpolation::discrete;
      else if (interp == "floor") dim.interpolation = Interpolation::floor;
      else if (interp == "ceiling") dim.interpolation = Interpolation::ceiling;
      else if (!interp.empty() && interp != "linear")
        rd.fail(in.node, label + ": interpolate=\"" + interp +
                             "\" is not supported (linear, discrete, floor and ceiling are)");
      const std::string extra = in.node.attribute("extrapolate").value();
      if (extra == "min" || extra == "both") dim.extrapolate_below = true;
      if (extra == "max" || extra == "both") dim.extrapolate_above = true;
      if (!extra.empty() && extra != "neither" && extra != "min" && extra != "max" && extra != "both")
        rd.fail(in.node, label + ": extrapolate=\"" + extra + "\" is not one of neither, min, max, both");
      f.dims.push_back(std::move(dim));
    }
    model.functions_.push_back(std::move(f));
  }
  for (const auto& [id, v] : vars)
    if (v.has_initial && !v.has_calculation && !defined_outputs.count(id) && input_of(v) < 0) {
      model.constants_[id] = v.initial;
      model.constant_units_[id] = v.units;
    }

  // Check data.
  auto signal_var = [&](pugi::xml_node sig) -> const Var& {
    if (pugi::xml_node n = sig.child("signalName")) {
      const std::string name = collapse_space(Reader::text_of(n));
      const auto it = id_of_name.find(name);
      if (it != id_of_name.end()) return vars[it->second];
      if (vars.count(name)) return vars[name];
      rd.fail(sig, "check signal '" + name + "' names no variableDef (unknown varID)");
    }
    pugi::xml_node idn = sig.child("varID") ? sig.child("varID") : sig.child("signalID");
    if (!idn) rd.fail(sig, "a check signal without signalName or varID");
    return variable(sig, collapse_space(Reader::text_of(idn)), "a check signal");
  };
  for (pugi::xml_node shot : root.child("checkData").children("staticShot")) {
    CheckShot cs;
    cs.name = shot.attribute("name").value();
    std::array<double, 3> x{0.0, 0.0, 0.0};
    std::array<bool, 3> given{};
    for (pugi::xml_node sig : shot.child("checkInputs").children("signal")) {
      const Var& v = signal_var(sig);
      const double value = rd.number(sig, collapse_space(Reader::text_of(sig.child("signalValue"))),
                                     "staticShot '" + cs.name + "' input " + v.id);
      const int k = input_of(v);
      if (k < 0) {
        cs.inputs[v.id] = value;  // an input no function here uses
        continue;
      }
      const std::string units = sig.child("signalUnits") ? collapse_space(Reader::text_of(sig.child("signalUnits"))) : v.units;
      const double factor = input_factor(k, units);
      if (factor == 0.0) rd.fail(sig, "staticShot '" + cs.name + "': " + v.id + " in units '" + units + "'");
      x[k] = value * factor;
      given[k] = true;
      cs.inputs[v.id] = k == 0 || factor == kDeg ? value : value / kDeg;  // angles in degrees
    }
    for (int k = 0; k < 3; ++k)
      if (used[k] && !given[k]) rd.fail(shot, "staticShot '" + cs.name + "' gives no value for " + kInputIDs[k]);
    for (pugi::xml_node sig : shot.child("checkOutputs").children("signal")) {
      const Var& v = signal_var(sig);
      if (!defined_outputs.count(v.id) && !model.constants_.count(v.id))
        rd.fail(sig, "staticShot '" + cs.name + "' checks '" + v.id + "', which is neither a function's output nor a constant");
      cs.outputs[v.id] = rd.number(sig, collapse_space(Reader::text_of(sig.child("signalValue"))),
                                   "staticShot '" + cs.name + "' output " + v.id);
      if (pugi::xml_node tol = sig.child("tol"))
        cs.tolerances[v.id] = rd.number(tol, collapse_space(Reader::text_of(tol)), "staticShot '" + cs.name + "' tol");
    }
    model.shots_.push_back(std::move(cs));
    model.shot_inputs_.push_back(x);
  }
  return model;
}

std::vector<std::string> DaveMLModel::outputs() const {
  std::vector<std::string> out;
  for (const Function& f : functions_) out.push_back(f.output);
  return out;
}

const DaveMLModel::Function* DaveMLModel::find(const std::string& varID) const {
  for (const Function& f : functions_)
    if (f.output == varID) return &f;
  return nullptr;
}

double DaveMLModel::eval(const Function& f, const std::array<double, 3>& x) {
  const std::size_t n = f.dims.size();
  std::array<Bracket, 3> br{};
  std::array<std::size_t, 3> stride{};
  for (std::size_t d = 0; d < n; ++d) {
    const Dim& dim = f.dims[d];
    const double v = std::min(std::max(x[static_cast<std::size_t>(dim.input)], dim.lo), dim.hi);
    const bool linear = dim.interpolation == Interpolation::linear;
    br[d] = bracket(dim.bp, v, linear && dim.extrapolate_below, linear && dim.extrapolate_above);
    // The step interpolations of DAVE-ML: nearest (a midpoint rounds up), the breakpoint at or
    // below, the breakpoint at or above.
    if (dim.interpolation == Interpolation::discrete) br[d].w = br[d].w >= 0.5 ? 1.0 : 0.0;
    if (dim.interpolation == Interpolation::floor) br[d].w = br[d].w >= 1.0 ? 1.0 : 0.0;
    if (dim.interpolation == Interpolation::ceiling) br[d].w = br[d].w > 0.0 ? 1.0 : 0.0;
  }
  std::size_t s = 1;
  for (std::size_t d = n; d-- > 0;) {
    stride[d] = s;
    s *= f.dims[d].bp.size();
  }
  // Corners in the order of AeroTable::lookup (the first dimension slowest), weights multiplied
  // left to right as there, so a table on the same breakpoints gives the same sums.
  double value = 0.0;
  for (std::size_t c = 0; c < (std::size_t{1} << n); ++c) {
    double w = 1.0;
    std::size_t idx = 0;
    for (std::size_t d = 0; d < n; ++d) {
      const bool hi = (c >> (n - 1 - d)) & 1u;
      w = d == 0 ? (hi ? br[d].w : 1 - br[d].w) : w * (hi ? br[d].w : 1 - br[d].w);
      idx += (hi ? br[d].i1 : br[d].i0) * stride[d];
    }
    if (w == 0.0) continue;
    value += w * f.data[idx];
  }
  return value;
}

double DaveMLModel::evaluate(const std::string& varID, double mach, double alpha_deg, double beta_deg) const {
  const std::string file = "DAVE-ML file '" + path_.string() + "'";
  if (!std::isfinite(mach) || !std::isfinite(alpha_deg) || !std::isfinite(beta_deg))
    throw InputError(file + ": '" + varID + "' evaluated at a non-finite point (M " + number_text(mach) + ", alpha " +
                     number_text(alpha_deg) + " deg, beta " + number_text(beta_deg) + " deg)");
  if (const Function* f = find(varID)) return eval(*f, {mach, alpha_deg * kDeg, beta_deg * kDeg});
  if (const auto it = constants_.find(varID); it != constants_.end()) return it->second;
  std::string list;
  for (const Function& f : functions_) list += (list.empty() ? "" : ", ") + f.output;
  throw InputError(file + ": unknown output '" + varID + "' (outputs: " + (list.empty() ? "none" : list) + ")");
}

double DaveMLModel::max_check_error() const {
  double worst = 0.0;
  for (std::size_t s = 0; s < shots_.size(); ++s)
    for (const auto& [id, expected] : shots_[s].outputs) {
      const Function* f = find(id);
      const double got = f ? eval(*f, shot_inputs_[s]) : constants_.at(id);
      worst = std::max(worst, std::abs(got - expected));
    }
  return worst;
}

AeroTable DaveMLModel::to_aero_table() const {
  const std::string file = "DAVE-ML file '" + path_.string() + "'";
  std::array<std::array<const Function*, kNumCoefs>, kSlots> fns{};
  std::string missing;
  for (std::size_t j = 0; j < kNumCoefs; ++j)
    if (!(fns[0][j] = find(kCoefNames[j]))) missing += (missing.empty() ? "" : ", ") + std::string(kCoefNames[j]);
  if (!missing.empty())
    throw InputError(file + ": cannot make an aero table: no function for the total coefficient(s) " + missing);
  std::array<bool, kNumParts> parts{};
  for (int slot = 1; slot < kSlots; ++slot) {
    std::string absent;
    std::size_t found = 0;
    for (std::size_t j = 0; j < kNumCoefs; ++j) {
      fns[slot][j] = find(output_id(slot, j));
      if (fns[slot][j]) ++found;
      else absent += (absent.empty() ? "" : ", ") + output_id(slot, j);
    }
    if (found > 0 && found < kNumCoefs)
      throw InputError(file + ": the part '" + part_name(slot) + "' lacks " + absent + " (a part needs all nine)");
    parts[slot - 1] = found == kNumCoefs;
  }

  auto constant = [&](const char* id, bool area) {
    const auto it = constants_.find(id);
    if (it == constants_.end())
      throw InputError(file + ": cannot make an aero table: no constant " + id + " (a variableDef with an initialValue)");
    const std::string u = lower(constant_units_.at(id));
    if (area ? u == "m2" : u == "m") return it->second;
    if (area ? (u == "f2" || u == "ft2") : (u == "f" || u == "ft")) return it->second * (area ? kFoot_m * kFoot_m : kFoot_m);
    throw InputError(file + ": constant " + id + " in units '" + constant_units_.at(id) + "' (expected " +
                     (area ? "m2 or f2" : "m or f") + ")");
  };
  Reference ref;
  ref.area_m2 = constant("REF_AREA", true);
  ref.length_m = constant("REF_LENGTH", false);
  ref.point_B = {constant("MRC_X", false), constant("MRC_Y", false), constant("MRC_Z", false)};
  if (!(ref.area_m2 > 0.0) || !(ref.length_m > 0.0))
    throw InputError(file + ": REF_AREA and REF_LENGTH must be positive");

  std::array<std::vector<double>, 3> axes;
  for (int slot = 0; slot < kSlots; ++slot)
    for (const Function* f : fns[slot])
      if (f)
        for (const Dim& d : f->dims) axes[d.input].insert(axes[d.input].end(), d.bp.begin(), d.bp.end());
  for (auto& a : axes) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
    if (a.empty()) a.push_back(0.0);
  }
  AeroTable t(axes[0], axes[1], axes[2], ref, parts);
  t.description = description_;
  for (std::size_t im = 0; im < axes[0].size(); ++im)
    for (std::size_t ia = 0; ia < axes[1].size(); ++ia)
      for (std::size_t ib = 0; ib < axes[2].size(); ++ib)
        for (int slot = 0; slot < kSlots; ++slot)
          for (std::size_t j = 0; j < kNumCoefs; ++j)
            if (const Function* f = fns[slot][j])
              t.at(im, ia, ib, slot, static_cast<Coef>(j)) = eval(*f, {axes[0][im], axes[1][ia], axes[2][ib]});
  return t;
}

bool is_daveml_file(const fs::path& path) {
  if (lower(path.extension().string()) == ".dml") return true;
  std::string head;
  try {
    head = read_input_prefix(path, "DAVE-ML file", 512);
  } catch (const InputError&) {
    return false;  // not a readable file: the table reader it falls to names the problem
  }
  std::size_t p = head.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;
  while (p < head.size() && std::isspace(static_cast<unsigned char>(head[p]))) ++p;
  const std::string_view h = std::string_view(head).substr(p);
  return h.starts_with("<?xml") || h.starts_with("<!DOCTYPE DAVEfunc") || h.starts_with("<DAVEfunc");
}

// ---------------------------------------------------------------------------------------------
// JSBSim writer

void write_jsbsim_aerodynamics(const AeroTable& t, const fs::path& path, const JSBSimOptions& o) {
  const std::string where = "JSBSim file '" + path.string() + "'";
  check_writable(t, where);
  const Reference& ref = t.reference();
  const std::array<std::vector<double>, 3> axis = {
      t.mach(),
      [&] {
        std::vector<double> v;
        for (double a : t.alpha_rad()) v.push_back(a / kDeg);
        return v;
      }(),
      [&] {
        std::vector<double> v;
        for (double b : t.beta_rad()) v.push_back(b / kDeg);
        return v;
      }()};
  const std::array<const char*, 3> property = {"velocities/mach", "aero/alpha-deg", "aero/beta-deg"};
  std::vector<int> varying;  // row, column, table
  for (int k = 0; k < 3; ++k)
    if (axis[k].size() > 1) varying.push_back(k);

  pugi::xml_document doc;
  add_declaration(doc);
  std::ostringstream head;
  auto sn = [](double v) {  // shortest round-trip form, for people to read
    char buf[48];
    return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
  };
  const double ft = kFoot_m;
  head << "\n  " << (o.name.empty() ? "capsule aerodynamic table" : o.name) << ": JSBSim <aerodynamics>, written by capsule.\n";
  const std::string description = o.description.empty() ? t.description : o.description;
  if (!description.empty()) head << "  " << collapse_space(description) << "\n";
  head << "\n  Total static coefficients of a capsule (modified Newtonian panel method, NAL TR-651), tabulated over\n"
          "  Mach, alpha and beta and clamped at the table's ends (JSBSim tables hold their end values).\n"
          "  Range: M " << sn(axis[0].front()) << " .. " << sn(axis[0].back()) << ", alpha " << sn(axis[1].front()) << " .. "
       << sn(axis[1].back()) << " deg, beta " << sn(axis[2].front()) << " .. " << sn(axis[2].back()) << " deg.\n"
          "\n  Sign mapping, capsule (docs/notation.md) to JSBSim: none. JSBSim's body axes (X forward, Y right,\n"
          "  Z down), its alpha = atan2(w, u) and beta = asin(v/V), and its wind axes (Tb2w) are capsule's, with\n"
          "  capsule's body axes B taken as JSBSim's: x_B = X, y_B = Y, z_B = Z (z_B points toward the CG offset).\n"
          "  JSBSim's wind-axis force is (-DRAG, SIDE, -LIFT), so\n"
          "    DRAG  = qbar S C_D    (C_D = -F.x_W/(q S))\n"
          "    SIDE  = qbar S C_C    (C_C =  F.y_W/(q S), capsule's crosswind coefficient)\n"
          "    LIFT  = qbar S C_L    (C_L = -F.z_W/(q S))\n"
          "    ROLL  = qbar S b C_l, PITCH = qbar S cbar C_m, YAW = qbar S b C_n (body axes, about AERORP).\n"
          "  A Gemini-type capsule trimmed at alpha > 0 with its CG toward +z_B has C_L < 0: LIFT is negative,\n"
          "  toward +Z of the vehicle. Lift-up flight (capsule bank sigma = 0, +z_B away from the Earth) is JSBSim\n"
          "  roll phi = 180 deg. The lift is not sign-flipped: that would break its consistency with the moments.\n"
          "\n  Reference quantities of the coefficients: S = " << sn(ref.area_m2) << " m2 (" << sn(ref.area_m2 / (ft * ft))
       << " ft2), c = " << sn(ref.length_m) << " m (" << sn(ref.length_m / ft) << " ft), moment reference point (x_B, y_B, z_B) = ("
       << sn(ref.point_B.x()) << ", " << sn(ref.point_B.y()) << ", " << sn(ref.point_B.z()) << ") m from the heat-shield apex.\n"
          "  capsule uses one reference length c for all three moments, so set in <metrics>:\n"
          "    <wingarea unit=\"M2\"> " << sn(ref.area_m2) << " </wingarea>\n"
          "    <wingspan unit=\"M\"> " << sn(ref.length_m) << " </wingspan>\n"
          "    <chord unit=\"M\"> " << sn(ref.length_m) << " </chord>\n"
          "    <location name=\"AERORP\" unit=\"M\"> <x> " << sn(-ref.point_B.x()) << " </x> <y> " << sn(ref.point_B.y())
       << " </y> <z> " << sn(-ref.point_B.z()) << " </z> </location>\n"
          "  (JSBSim's structural frame: X aft, Y right, Z up, here from the nose: (X, Y, Z) = (-x_B, y_B, -z_B);\n"
          "  give the CG in the same frame). Units: the coefficients are non-dimensional, so qbar-psf x Sw-sqft\n"
          "  (x ft) is the force in lbf (the moment in lbf ft), as JSBSim expects.\n";
  pugi::xml_node root = doc.append_child("aerodynamics");
  comment(root, head.str());

  struct AxisDef {
    const char* axis;
    const char* function;
    Coef coef;
    const char* length;  // reference length property, or null for a force
    const char* text;
  };
  const std::array<AxisDef, 6> defs = {{
      {"DRAG", "aero/force/drag", Coef::CD, nullptr, "Drag: qbar S C_D(M, alpha, beta)"},
      {"SIDE", "aero/force/side", Coef::CC, nullptr, "Side force: qbar S C_C(M, alpha, beta), capsule's crosswind C_C"},
      {"LIFT", "aero/force/lift", Coef::CL, nullptr,
       "Lift: qbar S C_L(M, alpha, beta), capsule's C_L unchanged (negative at a capsule's trim alpha > 0)"},
      {"ROLL", "aero/moment/roll", Coef::Cl, "metrics/bw-ft", "Rolling moment: qbar S b C_l(M, alpha, beta), b = c"},
      {"PITCH", "aero/moment/pitch", Coef::Cm, "metrics/cbarw-ft", "Pitching moment: qbar S cbar C_m(M, alpha, beta), cbar = c"},
      {"YAW", "aero/moment/yaw", Coef::Cn, "metrics/bw-ft", "Yawing moment: qbar S b C_n(M, alpha, beta), b = c"},
  }};
  auto value_at = [&](const std::array<std::size_t, 3>& i, Coef c) { return t.at(i[0], i[1], i[2], 0, c); };
  for (const AxisDef& d : defs) {
    pugi::xml_node ax = add(root, "axis");
    attr(ax, "name", d.axis);
    pugi::xml_node fn = add(ax, "function");
    attr(fn, "name", d.function);
    add(fn, "description", d.text);
    pugi::xml_node prod = add(fn, "product");
    add(prod, "property", "aero/qbar-psf");
    add(prod, "property", "metrics/Sw-sqft");
    if (d.length) add(prod, "property", d.length);
    if (varying.empty()) {
      add(prod, "value", number_text(value_at({0, 0, 0}, d.coef)));
      continue;
    }
    pugi::xml_node table = add(prod, "table");
    const std::array<const char*, 3> lookup = {"row", "column", "table"};
    for (std::size_t v = 0; v < varying.size(); ++v) {
      pugi::xml_node iv = add(table, "independentVar", property[varying[v]]);
      attr(iv, "lookup", lookup[v]);
    }
    const std::string ind = "\n            ";
    // One 1-D or 2-D block at the indices `fixed` of the non-row/column axes.
    auto block = [&](std::array<std::size_t, 3> idx) {
      std::string s;
      const int r = varying[0];
      if (varying.size() >= 2) {
        const int c = varying[1];
        s += ind + "    ";
        for (double x : axis[c]) s += "  " + number_text(x);
        for (std::size_t i = 0; i < axis[r].size(); ++i) {
          idx[r] = i;
          s += ind + number_text(axis[r][i]);
          for (std::size_t jc = 0; jc < axis[c].size(); ++jc) {
            idx[c] = jc;
            s += "  " + number_text(value_at(idx, d.coef));
          }
        }
      } else {
        for (std::size_t i = 0; i < axis[r].size(); ++i) {
          idx[r] = i;
          s += ind + number_text(axis[r][i]) + "  " + number_text(value_at(idx, d.coef));
        }
      }
      return s + "\n          ";
    };
    if (varying.size() <= 2) {
      add(table, "tableData", block({0, 0, 0}));
    } else {
      const int tb = varying[2];
      for (std::size_t k = 0; k < axis[tb].size(); ++k) {
        std::array<std::size_t, 3> idx{0, 0, 0};
        idx[tb] = k;
        pugi::xml_node data = add(table, "tableData", block(idx));
        attr(data, "breakPoint", number_text(axis[tb][k]));
      }
    }
  }
  capsule::write_file_atomically(path, to_xml(doc));
}

}  // namespace capsule::aero
