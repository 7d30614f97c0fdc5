#include "meshfit/layout/edit_script.h"

#include <cmath>
#include <limits>

#include "meshfit/core/json_file.h"
#include "meshfit/core/text_file.h"
#include "meshfit/layout/edit_corner.h"
#include "meshfit/layout/edit_curve.h"
#include "meshfit/layout/edit_user_corners.h"
#include "meshfit/layout/merge_patches.h"
#include "meshfit/layout/quadrangulate.h"
#include "meshfit/layout/split_patch.h"

namespace meshfit {
namespace {

using nlohmann::json;

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;  // for compilers without C++20's aggregate deduction (clang 14)

// Reading one edit: every failure names the script, the edit's index and its op.
class EditReader {
 public:
  EditReader(const json& e, const std::string& source, std::size_t index) : e_(e), source_(source), index_(index) {}

  [[noreturn]] void fail(const std::string& what) const {
    const std::string op = json_quoted(op_);  // escaped, shown without its quotes
    throw InvalidInputError(source_ + ": edit " + std::to_string(index_) + (op_.empty() ? "" : " (" + op.substr(1, op.size() - 2) + ")") + ": " + what);
  }

  std::string op() {
    if (!e_.is_object()) fail(std::string("expected an object {\"op\": ...}, found ") + kind(e_));
    const auto it = e_.find("op");
    if (it == e_.end()) fail("missing \"op\" (the operation: move_corner, reroute_curve, ...)");
    if (!it->is_string()) fail(std::string("\"op\" must be a string, found ") + kind(*it));
    op_ = it->get<std::string>();
    return op_;
  }

  //! Fails for keys other than op, comment and `keys`.
  void only(std::initializer_list<const char*> keys) const {
    for (const auto& [key, value] : e_.items()) {
      if (key == "op") continue;
      if (key == "comment") {
        if (!value.is_string()) fail("\"comment\" must be a string");
        continue;
      }
      bool known = false;
      std::string list;
      for (const char* k : keys) {
        known = known || key == k;
        list += std::string(list.empty() ? "" : ", ") + k;
      }
      if (!known) fail("unknown key " + json_quoted(key) + " (" + op_ + " takes " + (list.empty() ? std::string("none") : list) + ")");
    }
  }

  const json& member(const char* key) const {
    const auto it = e_.find(key);
    if (it == e_.end()) fail(std::string("missing \"") + key + "\"");
    return *it;
  }

  template <class I>
  I id(const char* key, const char* kind_name) const { return id_value<I>(member(key), std::string("\"") + key + "\"", kind_name); }

  template <class I>
  I id_value(const json& j, const std::string& what, const char* kind_name) const {
    if (!j.is_number_integer()) fail(what + " must be a " + kind_name + " id (an integer), found " + kind(j));
    if (j.is_number_unsigned() ? j.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<std::int32_t>::max())
                               : (j.get<std::int64_t>() < 0 || j.get<std::int64_t>() > std::numeric_limits<std::int32_t>::max()))
      fail(what + " = " + j.dump() + " is not a " + kind_name + " id (ids are 0 or more)");
    return I(static_cast<typename I::value_type>(j.get<std::int64_t>()));
  }

  Vec3 point(const char* key) const { return point_value(member(key), std::string("\"") + key + "\""); }

  Vec3 point_value(const json& j, const std::string& what) const {
    if (!j.is_array() || j.size() != 3) fail(what + " must be a position [x, y, z], found " + kind(j));
    Vec3 p;
    for (int i = 0; i < 3; ++i) {
      if (!j[i].is_number()) fail(what + "[" + std::to_string(i) + "] must be a number, found " + kind(j[i]));
      p[i] = j[i].get<double>();
      if (!std::isfinite(p[i])) fail(what + "[" + std::to_string(i) + "] is not finite");
    }
    return p;
  }

  std::vector<Vec3> points(const char* key) const {
    const auto it = e_.find(key);
    if (it == e_.end()) return {};
    if (!it->is_array()) fail(std::string("\"") + key + "\" must be a list of positions [[x, y, z], ...], found " + kind(*it));
    std::vector<Vec3> out;
    for (std::size_t i = 0; i < it->size(); ++i)
      out.push_back(point_value((*it)[i], std::string("\"") + key + "\"[" + std::to_string(i) + "]"));
    return out;
  }

  static std::string kind(const json& j) {
    if (j.is_number_float()) return "a number with a fraction";
    if (j.is_number()) return "an integer";
    const std::string t = j.type_name();
    return (t == "array" || t == "object") ? "an " + t : "a " + t;
  }

 private:
  const json& e_;
  const std::string& source_;
  std::size_t index_;
  std::string op_;
};

LayoutEdit read_edit(const json& e, const std::string& source, std::size_t index) {
  EditReader r(e, source, index);
  const std::string op = r.op();
  if (op == "move_corner") {
    r.only({"corner", "to"});
    return MoveCornerEdit{r.id<CornerId>("corner", "corner"), r.point("to")};
  }
  if (op == "reroute_curve") {
    r.only({"curve", "through"});
    return RerouteCurveEdit{r.id<CurveId>("curve", "curve"), r.point("through")};
  }
  if (op == "replace_segment") {
    r.only({"curve", "from", "to", "via"});
    return ReplaceSegmentEdit{r.id<CurveId>("curve", "curve"), r.point("from"), r.point("to"), r.points("via")};
  }
  if (op == "add_corner") {
    r.only({"at"});
    return AddCornerEdit{r.point("at")};
  }
  if (op == "remove_corner") {
    r.only({"at"});
    return RemoveCornerEdit{r.point("at")};
  }
  if (op == "merge") {
    r.only({"patches"});
    const json& p = r.member("patches");
    if (!p.is_array() || p.size() != 2) r.fail("\"patches\" must be two patch ids [a, b], found " + EditReader::kind(p));
    return MergeEdit{r.id_value<PatchId>(p[0], "\"patches\"[0]", "patch"), r.id_value<PatchId>(p[1], "\"patches\"[1]", "patch")};
  }
  if (op == "split") {
    r.only({"patch", "from", "to"});
    return SplitEdit{r.id<PatchId>("patch", "patch"), r.point("from"), r.point("to")};
  }
  if (op == "quadrangulate") {
    r.only({"walk"});
    QuadrangulateEdit q;
    if (const auto it = e.find("walk"); it != e.end()) {
      if (!it->is_boolean()) r.fail("\"walk\" must be true or false, found " + EditReader::kind(*it));
      q.walk = it->get<bool>();
    }
    return q;
  }
  r.fail("unknown op " + json_quoted(op) +
         " (known: move_corner, reroute_curve, replace_segment, add_corner, remove_corner, merge, split, quadrangulate)");
}

json position_json(const Vec3& p) { return {p.x(), p.y(), p.z()}; }

// "move_corner: x" -> "x": the script's message names the op already.
std::string without_prefix(const std::string& message, const std::string& op) {
  const std::string prefix = op + ": ";
  return message.compare(0, prefix.size(), prefix) == 0 ? message.substr(prefix.size()) : message;
}

}  // namespace

const char* edit_name(const LayoutEdit& edit) {
  return std::visit(Overloaded{[](const MoveCornerEdit&) { return "move_corner"; }, [](const RerouteCurveEdit&) { return "reroute_curve"; },
                               [](const ReplaceSegmentEdit&) { return "replace_segment"; },
                               [](const AddCornerEdit&) { return "add_corner"; }, [](const RemoveCornerEdit&) { return "remove_corner"; },
                               [](const MergeEdit&) { return "merge"; }, [](const SplitEdit&) { return "split"; },
                               [](const QuadrangulateEdit&) { return "quadrangulate"; }},
                    edit);
}

EditScript parse_edit_script(const json& j, const std::string& source) {
  auto fail = [&](const std::string& what) { throw InvalidInputError(source + ": " + what); };
  if (!j.is_object()) fail(std::string("expected a JSON object (a meshfit edit script), found ") + EditReader::kind(j));
  const auto format = j.find("format");
  if (format == j.end()) fail(std::string("no \"format\" key: not a meshfit edit script (expected \"") + edit_script_format + "\")");
  if (!format->is_string() || format->get<std::string>() != edit_script_format)
    fail("format " + format->dump() + " is not a format this version reads (expected \"" + edit_script_format + "\")");
  for (const auto& [key, value] : j.items()) {
    if (key == "format" || key == "edits") continue;
    if (key == "comment" && value.is_string()) continue;
    fail("unknown key \"" + key + "\" (a script has \"format\", \"edits\" and an optional \"comment\")");
  }
  const auto edits = j.find("edits");
  if (edits == j.end()) fail("missing \"edits\" (the list of edits)");
  if (!edits->is_array()) fail(std::string("\"edits\" must be a list, found ") + EditReader::kind(*edits));
  EditScript script;
  script.source = source;
  for (std::size_t i = 0; i < edits->size(); ++i) script.edits.push_back(read_edit((*edits)[i], source, i));
  return script;
}

EditScript parse_edit_script_text(std::string_view text, const std::string& source) {
  return parse_edit_script(parse_json_text(text, source), source);
}

EditScript read_edit_script(const std::filesystem::path& path) {
  return parse_edit_script_text(read_text_file(path, "an edit script"), path.string());
}

json edit_script_to_json(const EditScript& script) {
  json edits = json::array();
  for (const LayoutEdit& edit : script.edits) {
    json e = {{"op", edit_name(edit)}};
    std::visit(Overloaded{[&](const MoveCornerEdit& x) { e["corner"] = x.corner.value(), e["to"] = position_json(x.to); },
                          [&](const RerouteCurveEdit& x) { e["curve"] = x.curve.value(), e["through"] = position_json(x.through); },
                          [&](const ReplaceSegmentEdit& x) {
                            e["curve"] = x.curve.value(), e["from"] = position_json(x.from), e["to"] = position_json(x.to);
                            if (!x.via.empty()) {
                              json& via = e["via"] = json::array();
                              for (const Vec3& p : x.via) via.push_back(position_json(p));
                            }
                          },
                          [&](const AddCornerEdit& x) { e["at"] = position_json(x.at); },
                          [&](const RemoveCornerEdit& x) { e["at"] = position_json(x.at); },
                          [&](const MergeEdit& x) { e["patches"] = {x.a.value(), x.b.value()}; },
                          [&](const SplitEdit& x) { e["patch"] = x.patch.value(), e["from"] = position_json(x.from), e["to"] = position_json(x.to); },
                          [&](const QuadrangulateEdit& x) {
                            if (!x.walk) e["walk"] = false;
                          }},
               edit);
    edits.push_back(std::move(e));
  }
  return {{"format", edit_script_format}, {"edits", std::move(edits)}};
}

UserCornerEdit apply_layout_edit(PatchLayout& layout, const LayoutEdit& edit, const EditScriptOptions& options) {
  UserCornerEdit result;
  std::visit(Overloaded{[&](const MoveCornerEdit& x) { move_corner(layout, x.corner, x.to); },
                        [&](const RerouteCurveEdit& x) { reroute_curve(layout, x.curve, x.through); },
                        [&](const ReplaceSegmentEdit& x) { replace_segment(layout, x.curve, x.from, x.to, x.via); },
                        [&](const AddCornerEdit& x) { result = add_user_corner(layout, x.at, options.segment); },
                        [&](const RemoveCornerEdit& x) { result = remove_user_corner(layout, x.at, options.segment); },
                        [&](const MergeEdit& x) { merge_triangles(layout, x.a, x.b); },
                        [&](const SplitEdit& x) { split_patch(layout, x.patch, x.from, x.to); },
                        [&](const QuadrangulateEdit& x) {
                          QuadrangulateOptions o;
                          o.walk_triangles = x.walk;
                          quadrangulate(layout, o);
                        }},
             edit);
  return result;
}

EditScriptReport apply_edit_script(PatchLayout& layout, const EditScript& script, const EditScriptOptions& options) {
  PatchLayout work = layout;
  EditScriptReport report;
  for (std::size_t i = 0; i < script.edits.size(); ++i) {
    const std::string op = edit_name(script.edits[i]);
    try {
      if (const UserCornerEdit r = apply_layout_edit(work, script.edits[i], options); r.whole)
        report.whole_segmentations.push_back({i, r.why_whole});
    } catch (const InvalidInputError& e) {
      throw EditScriptError(script.source + ": edit " + std::to_string(i) + " (" + op + "): " + without_prefix(e.what(), op), i, op);
    } catch (const TopologyError& e) {
      throw EditScriptError(script.source + ": edit " + std::to_string(i) + " (" + op + "): " + without_prefix(e.what(), op), i, op);
    }
    ++report.applied;
  }
  report.mesh_changed = work.base_ptr() != layout.base_ptr();
  layout = std::move(work);
  return report;
}

}  // namespace meshfit
