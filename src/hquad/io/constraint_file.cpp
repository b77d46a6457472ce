#include "hquad/io/constraint_file.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hquad/errors.h"

namespace hquad {

namespace {

using nlohmann::json;

struct Context {
  const std::string& file;
  [[noreturn]] void fail(const std::string& item, const std::string& what) const {
    throw ConstraintError(file + ": " + item + ": " + what);
  }
};

ConstraintValue parse_value(const json& j, const std::string& item, const Context& ctx) {
  if (!j.contains("value")) ctx.fail(item, "missing \"value\" (a number, \"min\" or \"max\")");
  const json& v = j.at("value");
  ConstraintValue out;
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    if (s == "min") out.kind = ConstraintValue::Kind::Min;
    else if (s == "max") out.kind = ConstraintValue::Kind::Max;
    else ctx.fail(item, "\"value\" is \"" + s + "\"; use a number, \"min\" or \"max\"");
  } else if (v.is_number()) {
    out.number = v.get<double>();
    if (!std::isfinite(out.number)) ctx.fail(item, "\"value\" must be finite");
  } else {
    ctx.fail(item, "\"value\" must be a number, \"min\" or \"max\"");
  }
  return out;
}

std::size_t parse_index(const json& v, const std::string& item, const Context& ctx) {
  if (!v.is_number_integer() || (v.is_number_integer() && !v.is_number_unsigned() && v.get<long long>() < 0))
    ctx.fail(item, "a vertex index must be a non-negative integer (0-based), got " + v.dump());
  return v.get<std::size_t>();
}

Vec3 parse_position(const json& v, const std::string& item, const Context& ctx) {
  if (!v.is_array() || v.size() != 3) ctx.fail(item, "a position must be an array of 3 numbers, got " + v.dump());
  Vec3 p;
  for (int i = 0; i < 3; ++i) {
    if (!v[i].is_number()) ctx.fail(item, "a position must be an array of 3 numbers, got " + v.dump());
    p[i] = v[i].get<double>();
    if (!std::isfinite(p[i])) ctx.fail(item, "position coordinates must be finite");
  }
  return p;
}

void check_keys(const json& j, std::initializer_list<const char*> allowed, const std::string& item,
                const Context& ctx) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool ok = false;
    for (const char* k : allowed) ok = ok || it.key() == k;
    if (!ok) ctx.fail(item, "unknown key \"" + it.key() + "\"");
  }
}

CurveConstraint parse_curve(const json& j, const std::string& item, const Context& ctx, bool loop) {
  if (!j.is_object()) ctx.fail(item, "must be an object with \"vertices\" or \"positions\" and \"value\"");
  check_keys(j, {"vertices", "positions", "value"}, item, ctx);
  CurveConstraint c;
  const bool has_v = j.contains("vertices"), has_p = j.contains("positions");
  if (has_v == has_p) ctx.fail(item, "give exactly one of \"vertices\" or \"positions\"");
  const json& list = has_v ? j.at("vertices") : j.at("positions");
  if (!list.is_array()) ctx.fail(item, std::string("\"") + (has_v ? "vertices" : "positions") + "\" must be an array");
  const std::size_t min_size = loop ? 3 : 2;
  if (list.size() < min_size)
    ctx.fail(item, std::string(loop ? "a loop" : "a curve") + " needs at least " + std::to_string(min_size) +
                       " vertices or positions, got " + std::to_string(list.size()));
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string sub = item + (has_v ? ".vertices[" : ".positions[") + std::to_string(i) + "]";
    if (has_v) c.vertices.push_back(parse_index(list[i], sub, ctx));
    else c.positions.push_back(parse_position(list[i], sub, ctx));
  }
  c.value = parse_value(j, item, ctx);
  return c;
}

json value_to_json(const ConstraintValue& v) {
  if (v.kind == ConstraintValue::Kind::Min) return "min";
  if (v.kind == ConstraintValue::Kind::Max) return "max";
  return v.number;
}

json curve_to_json(const CurveConstraint& c) {
  json j;
  if (!c.vertices.empty()) j["vertices"] = c.vertices;
  else {
    j["positions"] = json::array();
    for (const Vec3& p : c.positions) j["positions"].push_back({p.x(), p.y(), p.z()});
  }
  j["value"] = value_to_json(c.value);
  return j;
}

}  // namespace

ConstraintSpec parse_constraints(std::string_view text, const std::string& name) {
  Context ctx{name};
  json root;
  try {
    root = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    // nlohmann's message starts with its own error id; keep only the part a user can act on.
    std::string what = e.what();
    const auto pos = what.find("parse error");
    throw ConstraintError(name + ": not valid JSON (byte " + std::to_string(e.byte) + "): " +
                          (pos == std::string::npos ? what : what.substr(pos)));
  } catch (const json::exception& e) {
    // For instance a number too large for a double (out_of_range), found by fuzzing.
    std::string what = e.what();
    const auto pos = what.find("] ");
    throw ConstraintError(name + ": not usable JSON: " + (pos == std::string::npos ? what : what.substr(pos + 2)));
  }
  if (!root.is_object()) ctx.fail("top level", "must be an object with \"points\", \"curves\" and/or \"loops\"");
  check_keys(root, {"points", "curves", "loops"}, "top level", ctx);
  ConstraintSpec spec;
  if (root.contains("points")) {
    const json& pts = root.at("points");
    if (!pts.is_array()) ctx.fail("points", "must be an array");
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const std::string item = "points[" + std::to_string(i) + "]";
      const json& j = pts[i];
      if (!j.is_object()) ctx.fail(item, "must be an object with \"vertex\" or \"position\" and \"value\"");
      check_keys(j, {"vertex", "position", "value"}, item, ctx);
      PointConstraint p;
      const bool has_v = j.contains("vertex"), has_p = j.contains("position");
      if (has_v == has_p) ctx.fail(item, "give exactly one of \"vertex\" or \"position\"");
      if (has_v) p.vertex = parse_index(j.at("vertex"), item + ".vertex", ctx);
      else p.position = parse_position(j.at("position"), item + ".position", ctx);
      p.value = parse_value(j, item, ctx);
      spec.points.push_back(p);
    }
  }
  for (const char* key : {"curves", "loops"}) {
    if (!root.contains(key)) continue;
    const json& arr = root.at(key);
    if (!arr.is_array()) ctx.fail(key, "must be an array");
    const bool loop = std::string(key) == "loops";
    for (std::size_t i = 0; i < arr.size(); ++i) {
      CurveConstraint c = parse_curve(arr[i], std::string(key) + "[" + std::to_string(i) + "]", ctx, loop);
      (loop ? spec.loops : spec.curves).push_back(std::move(c));
    }
  }
  return spec;
}

ConstraintSpec read_constraints(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot open the constraint file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw IoError(path + ": cannot read the constraint file");
  return parse_constraints(ss.str(), path);
}

std::string constraints_to_json(const ConstraintSpec& spec) {
  json root = json::object();
  if (!spec.points.empty()) {
    root["points"] = json::array();
    for (const PointConstraint& p : spec.points) {
      json j;
      if (p.vertex) j["vertex"] = *p.vertex;
      else if (p.position) j["position"] = {p.position->x(), p.position->y(), p.position->z()};
      j["value"] = value_to_json(p.value);
      root["points"].push_back(j);
    }
  }
  if (!spec.curves.empty())
    for (const auto& c : spec.curves) root["curves"].push_back(curve_to_json(c));
  if (!spec.loops.empty())
    for (const auto& c : spec.loops) root["loops"].push_back(curve_to_json(c));
  return root.dump(2) + "\n";
}

}  // namespace hquad
