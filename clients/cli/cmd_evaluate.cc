// `synergos evaluate`: Evaluation.EvaluatePath (validity, length, clearance, H, U, share in B_k).
#include <iostream>

#include "cli/commands.h"
#include "cli/output.h"
#include "cli/request_file.h"
#include "cli/values.h"

namespace synergos::cli {
namespace {

struct EvaluateArgs {
  std::string request_file;
  std::string group;
  std::string path_file;
  std::vector<std::string> points;
  std::string base;
  std::string model;
  uint64_t scene_version = 0;
  std::string margin;
  std::vector<std::string> allow;
  bool no_clearance = false;
  double max_step = 0.0;
  double upstream_resolution = 0.0;
};

// A path file: a JointTrajectory, a PlanResult, or a PlanResponse (`synergos plan --save`/--json).
v1::JointTrajectory LoadPath(const std::string& path) {
  const nlohmann::json doc = LoadDocument(path, "--path");
  const std::string what = "--path '" + path + "'";
  v1::JointTrajectory out;
  if (doc.is_object() && doc.contains("result")) {
    v1::PlanResponse r;
    JsonToMessage(doc, &r, what);
    out = r.result().trajectory();
  } else if (doc.is_object() && doc.contains("trajectory")) {
    v1::PlanResult r;
    JsonToMessage(doc, &r, what);
    out = r.trajectory();
  } else {
    JsonToMessage(doc, &out, what);
  }
  if (out.points_size() == 0) throw UsageError(what + ": the path has no points");
  return out;
}

v1::CheckMargin ParseMargin(const std::string& text) {
  if (text.empty() || text == "validation") return text.empty() ? v1::CHECK_MARGIN_UNSPECIFIED : v1::CHECK_MARGIN_VALIDATION;
  if (text == "planning") return v1::CHECK_MARGIN_PLANNING;
  if (text == "none") return v1::CHECK_MARGIN_NONE;
  throw UsageError("--margin: expected validation, planning or none, got '" + text + "'");
}

int Evaluate(Session& s, const EvaluateArgs& a) {
  v1::EvaluatePathRequest req;
  if (!a.request_file.empty()) LoadRequestFile(a.request_file, &req, "--request");
  s.Header(&req);
  if (!s.options().robot.empty()) req.set_robot(s.options().robot);
  if (!a.group.empty()) req.set_group(a.group);
  if (req.group().empty()) throw UsageError("evaluate: --group is required (or \"group\" in the --request file)");
  if (!a.path_file.empty() && !a.points.empty()) throw UsageError("evaluate: give --path or --point, not both");
  if (!a.path_file.empty()) *req.mutable_path() = LoadPath(a.path_file);
  if (!a.points.empty()) {
    req.clear_path();
    std::vector<std::string> joints;
    for (const auto& spec : a.points) {
      if (spec.find('=') != std::string::npos) {
        throw UsageError("--point: expected a named state or the group's values in order, got '" + spec + "'");
      }
      if (!TryParseNumbers(spec) && joints.empty()) joints = GroupJoints(s, req.group());
      const v1::JointState state = ResolveJointState(s, spec, "--point", joints.empty() ? nullptr : &joints);
      *req.mutable_path()->add_points()->mutable_positions() = state.positions();
    }
  }
  if (req.path().points_size() == 0) throw UsageError("evaluate: a path is required: --path FILE or --point STATE (repeatable)");
  if (!a.base.empty()) *req.mutable_base_state() = ResolveJointState(s, a.base, "--base");
  if (!a.model.empty()) req.set_model(a.model);
  if (a.scene_version) req.set_scene_version(a.scene_version);
  if (!a.margin.empty()) req.set_margin(ParseMargin(a.margin));
  for (const auto& p : a.allow) *req.add_allowed_collisions() = ParseAllowedCollision(p, "--allow");
  if (a.no_clearance) req.set_compute_clearance(false);
  if (a.max_step > 0) req.set_max_step_rad(a.max_step);
  if (a.upstream_resolution > 0) req.set_upstream_resolution(a.upstream_resolution);

  const auto r = s.Call<v1::EvaluatePathResponse>(
      "Evaluation.EvaluatePath",
      [&](grpc::ClientContext* c, v1::EvaluatePathResponse* o) { return s.evaluation().EvaluatePath(c, req, o); });
  const int code = r.valid() ? kExitOk : kExitNegative;
  if (s.json()) {
    PrintJson(r);
    return code;
  }
  Line("valid", std::string(r.valid() ? "yes" : "no") + " (" + v1::Status_Code_Name(r.status().code()) +
                    (r.status().reason().empty() ? "" : ": " + r.status().reason()) + ")");
  if (!r.valid() && r.has_violation()) {
    const auto& v = r.violation();
    std::string where = v.point() >= 0 ? "point " + std::to_string(v.point())
                                       : "segment " + std::to_string(v.segment()) + " at " + Num(v.fraction(), 3);
    std::vector<std::string> contacts;
    for (const auto& c : v.contacts()) contacts.push_back(c.a() + " - " + c.b());
    Line("violation", v1::PathViolation::Kind_Name(v.kind()) + " at " + where +
                          (contacts.empty() ? "" : " (" + Join(contacts, ", ") + ")"));
  }
  Line("scene version", std::to_string(r.scene_version()));
  Line("states checked", std::to_string(r.states_checked()));
  Line("length", Num(r.length(), 5) + " rad");
  Line("clearance", r.clearance() < 0 ? std::string("n/a")
                                      : Num(r.clearance(), 4) + " m (" + r.clearance_robot_body() + " - " +
                                            r.clearance_scene_body() + ")");
  if (!r.model().empty()) {
    Line("model", r.model() + " (revision " + std::to_string(r.model_revision()) + ")");
    Line("H", r.human_likeness() < 0 ? "n/a" : Num(r.human_likeness(), 4));
    Line("U", r.upstream() < 0 ? "n/a" : Num(r.upstream(), 4));
    Line("in B_k", r.fraction_in_box() < 0 ? "n/a" : Fixed(100 * r.fraction_in_box(), 1) + " %");
  }
  PrintHeader(s, r.header());
  return code;
}

}  // namespace

void AddEvaluateCommand(CLI::App& app, Commands& cmds) {
  Session& s = *cmds.session;
  auto a = std::make_shared<EvaluateArgs>();
  CLI::App* e = app.add_subcommand("evaluate", "Check a path against a scene version and compute its metrics (Evaluation "
                                               "service); exit 1 when the path is invalid");
  e->add_option("--request", a->request_file, "EvaluatePathRequest file (JSON" + std::string(YamlSupported() ? " or YAML" : "") + ")");
  e->add_option("--group", a->group, "planning group of the path");
  e->add_option("--path", a->path_file, "path file: JointTrajectory, PlanResult or PlanResponse JSON (`plan --save`)");
  e->add_option("--point", a->points, "a waypoint: named state or the group's values in order (repeatable, in path order)");
  e->add_option("--base", a->base, "coordinates outside the group (default home)");
  e->add_option("--model", a->model, "synergy model for H, U and the share in B_k");
  e->add_option("--scene-version", a->scene_version, "held scene version to check against (default current)");
  e->add_option("--margin", a->margin, "collision margin: validation (default), planning or none");
  e->add_option("--allow", a->allow, "allowed contact BODY:BODY (repeatable)");
  e->add_flag("--no-clearance", a->no_clearance, "skip the clearance (the costliest metric)");
  e->add_option("--max-step", a->max_step, "largest joint step between checked states, rad (default 0.02)");
  e->add_option("--upstream-resolution", a->upstream_resolution, "quadrature step of U, rad (default 0.01)");
  e->footer(
      "Examples:\n  synergos evaluate --group arms --point home --point ready\n"
      "  synergos plan --request demo_plan.json --save plan.json && synergos evaluate --group arms --path plan.json --model assembly");
  cmds.On(e, [&s, a] { return Evaluate(s, *a); });
}

}  // namespace synergos::cli
