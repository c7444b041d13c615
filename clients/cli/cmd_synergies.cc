// `synergos models ...`, `synergos likeness`, `synergos learn`: the Synergies service.
#include <fstream>
#include <cstdio>
#include <iostream>
#include <map>

#include "cli/commands.h"
#include "cli/output.h"
#include "cli/request_file.h"
#include "cli/values.h"

namespace synergos::cli {
namespace {

void PrintSummary(const v1::ModelSummary& m) {
  std::vector<std::string> joints(m.joint_names().begin(), m.joint_names().end());
  std::vector<std::string> parts;
  if (m.has_zero_order()) parts.push_back("zero-order (k " + std::to_string(m.box_dimension()) + ")");
  if (m.has_first_order()) parts.push_back("first-order");
  if (m.has_synergy_tree()) parts.push_back("synergy tree (" + std::to_string(m.synergy_tree_leaves()) + " leaves)");
  if (m.has_sector_tree()) parts.push_back("sector tree");
  if (m.num_phase_splits() > 0) parts.push_back(std::to_string(m.num_phase_splits()) + " phase splits");
  Line("model", m.name() + " (revision " + std::to_string(m.revision()) + ", from " + m.source() + ")");
  Line("task", m.task());
  Line("robot / group", m.robot() + " / " + m.group());
  Line("joints", Join(joints, ", "));
  Line("parts", Join(parts, ", "));
  Line("alpha / beta", Num(m.alpha()) + " / " + Num(m.beta()));
  Line("recordings", std::to_string(m.recordings_size()));
  Line("file", std::to_string(m.file_bytes()) + " bytes, format " + std::to_string(m.format_version()) + ", sha256 " + m.sha256());
}

struct ListArgs {
  std::string group, task;
};

int List(Session& s, const ListArgs& a) {
  v1::ListModelsRequest req;
  s.Header(&req);
  req.set_group(a.group);
  req.set_task(a.task);
  const auto r = s.Call<v1::ListModelsResponse>(
      "Synergies.ListModels", [&](grpc::ClientContext* c, v1::ListModelsResponse* o) { return s.synergies().ListModels(c, req, o); });
  if (s.json()) {
    PrintJson(r);
    return kExitOk;
  }
  if (r.models_size() == 0) {
    std::cout << "no models" << (a.group.empty() && a.task.empty() ? "" : " match") << "\n";
  } else {
    std::printf("%-24s %-24s %-14s %4s %-5s %-4s %-10s %s\n", "name", "task", "group", "k", "first", "tree", "source", "rev");
  }
  for (const auto& m : r.models()) {
    std::printf("%-24s %-24s %-14s %4d %-5s %-4s %-10s %llu\n", m.name().c_str(), m.task().c_str(), m.group().c_str(),
                m.box_dimension(), m.has_first_order() ? "yes" : "no", m.has_synergy_tree() ? "yes" : "no",
                m.source().c_str(), static_cast<unsigned long long>(m.revision()));
  }
  std::fflush(stdout);
  PrintHeader(s, r.header());
  return kExitOk;
}

struct GetArgs {
  std::string name;
  std::string output;
};

int Get(Session& s, const GetArgs& a) {
  v1::GetModelRequest req;
  s.Header(&req);
  req.set_name(a.name);
  req.set_include_file(!a.output.empty());
  auto r = s.Call<v1::GetModelResponse>(
      "Synergies.GetModel", [&](grpc::ClientContext* c, v1::GetModelResponse* o) { return s.synergies().GetModel(c, req, o); });
  if (!a.output.empty()) {
    std::ofstream out(a.output, std::ios::binary);
    out << r.file();
    if (!out) throw UsageError("--output: cannot write '" + a.output + "'");
    r.clear_file();  // written to the file; not repeated as base64 on stdout
  }
  if (s.json()) {
    PrintJson(r);
    return kExitOk;
  }
  PrintSummary(r.summary());
  if (r.mean_size() > 0) {
    Line("mean", FormatValues(r.mean(), 4));
    Line("sigma", FormatValues(r.sigma(), 4));
    Line("lambda", Num(r.lambda()));
  }
  if (r.first_order_sigma_size() > 0) Line("first-order sigma", FormatValues(r.first_order_sigma(), 4));
  if (!a.output.empty()) Line("written", a.output);
  PrintHeader(s, r.header());
  return kExitOk;
}

struct PutArgs {
  std::string name, file;
  bool replace = false;
  bool no_persist = false;
};

int Put(Session& s, const PutArgs& a) {
  v1::PutModelRequest req;
  s.Header(&req);
  req.set_name(a.name);
  req.set_file(ReadFile(a.file, "models put"));
  req.set_replace(a.replace);
  if (a.no_persist) req.set_persist(false);
  const auto r = s.Call<v1::PutModelResponse>(
      "Synergies.PutModel", [&](grpc::ClientContext* c, v1::PutModelResponse* o) { return s.synergies().PutModel(c, req, o); });
  if (s.json()) {
    PrintJson(r);
    return kExitOk;
  }
  std::cout << (r.replaced() ? "replaced " : "added ") << r.summary().name() << " (revision " << r.summary().revision()
            << ", sha256 " << r.summary().sha256().substr(0, 12) << ")\n";
  PrintHeader(s, r.header());
  return kExitOk;
}

struct DeleteArgs {
  std::string name;
  bool keep_file = false;
};

int Delete(Session& s, const DeleteArgs& a) {
  v1::DeleteModelRequest req;
  s.Header(&req);
  req.set_name(a.name);
  if (a.keep_file) req.set_delete_file(false);
  const auto r = s.Call<v1::DeleteModelResponse>(
      "Synergies.DeleteModel", [&](grpc::ClientContext* c, v1::DeleteModelResponse* o) { return s.synergies().DeleteModel(c, req, o); });
  if (s.json()) {
    PrintJson(r);
    return kExitOk;
  }
  std::cout << "deleted " << a.name << (r.file_deleted() ? " and its file" : " (file kept)") << "\n";
  PrintHeader(s, r.header());
  return kExitOk;
}

int Reload(Session& s) {
  v1::ReloadModelsRequest req;
  s.Header(&req);
  const auto r = s.Call<v1::ReloadModelsResponse>(
      "Synergies.ReloadModels", [&](grpc::ClientContext* c, v1::ReloadModelsResponse* o) { return s.synergies().ReloadModels(c, req, o); });
  if (s.json()) {
    PrintJson(r);
    return r.refused_size() ? kExitNegative : kExitOk;
  }
  auto list = [](const google::protobuf::RepeatedPtrField<std::string>& v) {
    return v.empty() ? std::string("-") : Join({v.begin(), v.end()}, ", ");
  };
  Line("added", list(r.added()));
  Line("replaced", list(r.replaced()));
  Line("removed", list(r.removed()));
  Line("refused", list(r.refused()));
  PrintHeader(s, r.header());
  return r.refused_size() ? kExitNegative : kExitOk;
}

struct LikenessArgs {
  std::string a, b;
  bool first_order = false;
  double regularisation = -1.0;
};

int Likeness(Session& s, const LikenessArgs& a) {
  v1::TaskLikenessRequest req;
  s.Header(&req);
  req.set_model_a(a.a);
  req.set_model_b(a.b);
  req.set_order(a.first_order ? v1::FIRST_ORDER : v1::ZERO_ORDER);
  if (a.regularisation >= 0) req.set_regularisation(a.regularisation);
  const auto r = s.Call<v1::TaskLikenessResponse>(
      "Synergies.TaskLikeness", [&](grpc::ClientContext* c, v1::TaskLikenessResponse* o) { return s.synergies().TaskLikeness(c, req, o); });
  if (s.json()) {
    PrintJson(r);
    return kExitOk;
  }
  Line("likeness L", Num(r.likeness(), 6));
  Line("log L", Num(r.log_likeness(), 6));
  Line("proximity D", Num(r.proximity(), 6));
  PrintHeader(s, r.header());
  return kExitOk;
}

struct SelectArgs {
  std::string group;
  std::vector<std::string> samples;
  std::vector<std::string> candidates;
  int max = 0;
};

int Select(Session& s, const SelectArgs& a) {
  v1::SelectForTaskRequest req;
  s.Header(&req);
  req.set_robot(s.options().robot);
  req.set_group(a.group);
  std::vector<std::string> joints;
  for (const auto& spec : a.samples) {
    if (!TryParseNumbers(spec) && spec.find('=') == std::string::npos && joints.empty()) joints = GroupJoints(s, a.group);
    *req.add_samples() = ResolveJointState(s, spec, "--sample", joints.empty() ? nullptr : &joints);
  }
  for (const auto& c : a.candidates) req.add_candidates(c);
  req.set_max_results(a.max);
  const auto r = s.Call<v1::SelectForTaskResponse>(
      "Synergies.SelectForTask",
      [&](grpc::ClientContext* c, v1::SelectForTaskResponse* o) { return s.synergies().SelectForTask(c, req, o); });
  if (s.json()) {
    PrintJson(r);
    return kExitOk;
  }
  std::printf("%-24s %10s %10s\n", "model", "likeness", "in B_k");
  for (const auto& m : r.ranking()) std::printf("%-24s %10.4g %9.1f%%\n", m.model().c_str(), m.likeness(), 100 * m.fraction_in_box());
  std::fflush(stdout);
  PrintHeader(s, r.header());
  return kExitOk;
}

struct LearnArgs {
  std::string request_file;
  std::string name, task, group;
  std::vector<std::string> mapped;
  double alpha = 0.0, beta = 0.0;
  int fd_order = 0;
  bool first_order = false, tree = false, sector_tree = false, phases = false;
  int tree_min_samples = 0;
  double tree_max_aspect = 0.0;
  bool replace = false, no_persist = false;
};

// A recording to learn from: a MappedRecording file, or a MapResponse (`synergos map --save`) whose
// mapped frames become the group's configurations (failed frames are skipped).
v1::MappedRecording LoadRecording(const std::string& path, const std::vector<std::string>& group_joints) {
  const nlohmann::json doc = LoadDocument(path, "--mapped");
  v1::MappedRecording out;
  if (doc.is_object() && doc.contains("configurations")) {
    JsonToMessage(doc, &out, "--mapped '" + path + "'");
    return out;
  }
  v1::MapResponse mapped;
  JsonToMessage(doc, &mapped, "--mapped '" + path + "'");
  out.set_name(mapped.recording());
  out.set_sha256(mapped.recording_sha256());
  auto* t = out.mutable_configurations();
  for (const auto& j : group_joints) t->add_joint_names(j);
  double t0 = -1.0;
  for (const auto& f : mapped.frames()) {
    if (f.failure() != v1::FRAME_FAILURE_NONE) continue;
    std::map<std::string, double> by_name;
    const auto& c = f.configuration();
    for (int k = 0; k < c.names_size() && k < c.positions_size(); ++k) by_name[c.names(k)] = c.positions(k);
    auto* p = t->add_points();
    for (const auto& j : group_joints) {
      const auto it = by_name.find(j);
      if (it == by_name.end()) {
        throw UsageError("--mapped '" + path + "': frame at " + Num(f.time_s()) + " s has no value for joint '" + j + "'");
      }
      p->add_positions(it->second);
    }
    if (t0 < 0) t0 = f.time_s();
    p->set_time_from_start_s(f.time_s() - t0);
  }
  if (t->points_size() == 0) throw UsageError("--mapped '" + path + "': no mapped frames");
  return out;
}

int Learn(Session& s, const LearnArgs& a) {
  v1::LearnRequest req;
  if (!a.request_file.empty()) LoadRequestFile(a.request_file, &req, "--request");
  s.Header(&req);
  if (!s.options().robot.empty()) req.set_robot(s.options().robot);
  if (!a.name.empty()) req.set_name(a.name);
  if (!a.task.empty()) req.set_task(a.task);
  if (!a.group.empty()) req.set_group(a.group);
  if (!a.mapped.empty()) {
    if (req.group().empty()) throw UsageError("learn: --group is required with --mapped");
    const auto joints = GroupJoints(s, req.group());
    for (const auto& path : a.mapped) *req.add_recordings() = LoadRecording(path, joints);
  }
  if (a.alpha > 0) req.set_alpha(a.alpha);
  if (a.beta > 0) req.set_beta(a.beta);
  if (a.fd_order > 0) req.set_finite_difference_order(a.fd_order);
  if (a.first_order) req.set_learn_first_order(true);
  if (a.tree) req.set_build_synergy_tree(true);
  if (a.sector_tree) req.set_build_sector_tree(true);
  if (a.phases) req.set_detect_phases(true);
  if (a.tree_min_samples > 0) req.set_tree_min_samples(a.tree_min_samples);
  if (a.tree_max_aspect > 0) req.set_tree_max_aspect_ratio(a.tree_max_aspect);
  if (a.replace) req.set_replace(true);
  if (a.no_persist) req.set_persist(false);
  const auto r = s.Call<v1::LearnResponse>(
      "Synergies.Learn", [&](grpc::ClientContext* c, v1::LearnResponse* o) { return s.synergies().Learn(c, req, o); });
  if (s.json()) {
    PrintJson(r);
    return kExitOk;
  }
  PrintSummary(r.summary());
  Line("learning time", Fixed(r.learning_time_s(), 3) + " s");
  PrintHeader(s, r.header());
  return kExitOk;
}

}  // namespace

void AddSynergiesCommands(CLI::App& app, Commands& cmds) {
  Session& s = *cmds.session;
  CLI::App* models = app.add_subcommand("models", "The synergy models the server holds (Synergies service)");
  models->require_subcommand(1);
  models->footer("Examples:\n  synergos models list\n  synergos models get assembly\n  synergos models put pouring pouring.synm --replace");

  auto list = std::make_shared<ListArgs>();
  CLI::App* ls = models->add_subcommand("list", "Models by name with task, group, box dimension k and parts");
  ls->add_option("--group", list->group, "only models of this group");
  ls->add_option("--task", list->task, "only models of this task");
  ls->footer("Example:\n  synergos models list --group left_arm");
  cmds.On(ls, [&s, list] { return List(s, *list); });

  auto get = std::make_shared<GetArgs>();
  CLI::App* g = models->add_subcommand("get", "One model's summary and zero-order numbers; --output saves its file");
  g->add_option("name", get->name, "model name")->required();
  g->add_option("--output", get->output, "write the model file (.synm) here");
  g->footer("Example:\n  synergos models get assembly --output assembly.synm");
  cmds.On(g, [&s, get] { return Get(s, *get); });

  auto put = std::make_shared<PutArgs>();
  CLI::App* p = models->add_subcommand("put", "Upload a model file; the server verifies it before anything changes");
  p->add_option("name", put->name, "model name ([A-Za-z0-9._-], the server file is NAME.synm)")->required();
  p->add_option("file", put->file, "the model file (docs/model-format.md)")->required();
  p->add_flag("--replace", put->replace, "replace a model of that name (otherwise FAILED_PRECONDITION)");
  p->add_flag("--no-persist", put->no_persist, "keep it in memory only (not written to the models directory)");
  p->footer("Example:\n  synergos models put pouring pouring.synm --replace");
  cmds.On(p, [&s, put] { return Put(s, *put); });

  auto del = std::make_shared<DeleteArgs>();
  CLI::App* d = models->add_subcommand("delete", "Remove a model (and its file in the models directory)");
  d->add_option("name", del->name, "model name")->required();
  d->add_flag("--keep-file", del->keep_file, "keep NAME.synm on the server's disk");
  d->footer("Example:\n  synergos models delete pouring");
  cmds.On(d, [&s, del] { return Delete(s, *del); });

  CLI::App* rl = models->add_subcommand("reload", "Re-read the models directory (exit 1 when a file was refused)");
  rl->footer("Example:\n  synergos models reload");
  cmds.On(rl, [&s] { return Reload(s); });

  auto sel = std::make_shared<SelectArgs>();
  CLI::App* se = models->add_subcommand("select", "Rank models for an unseen task from sample configurations (SelectForTask)");
  se->add_option("--group", sel->group, "planning group")->required();
  se->add_option("--sample", sel->samples, "a sample configuration: named state, JOINT=VALUE,... or the group's values (at least two)")
      ->required();
  se->add_option("--candidate", sel->candidates, "candidate model (repeatable; default every model of the group)");
  se->add_option("--max", sel->max, "results to return (default all)");
  se->footer("Example:\n  synergos models select --group arms --sample home --sample ready");
  cmds.On(se, [&s, sel] { return Select(s, *sel); });

  auto lk = std::make_shared<LikenessArgs>();
  CLI::App* l = app.add_subcommand("likeness", "Task likeness L of two models' bases (Eq 3.14-3.17) and proximity D = 1 - L");
  l->add_option("model_a", lk->a, "first model")->required();
  l->add_option("model_b", lk->b, "second model (same joints)")->required();
  l->add_flag("--first-order", lk->first_order, "compare the velocity synergies instead of the configuration ones");
  l->add_option("--regularisation", lk->regularisation, "regularisation epsilon, >= 0 (default 1e-6)");
  l->footer("Example:\n  synergos likeness assembly pouring");
  cmds.On(l, [&s, lk] { return Likeness(s, *lk); });

  auto le = std::make_shared<LearnArgs>();
  CLI::App* lc = app.add_subcommand("learn", "Learn a synergy model from mapped recordings (Synergies.Learn)");
  lc->add_option("--request", le->request_file, "LearnRequest file (JSON" + std::string(YamlSupported() ? " or YAML" : "") + ")");
  lc->add_option("--name", le->name, "name of the new model");
  lc->add_option("--task", le->task, "task it is learned for");
  lc->add_option("--group", le->group, "planning group of the recordings");
  lc->add_option("--mapped", le->mapped,
                 "a mapped recording: the JSON of `synergos map --save`, or a MappedRecording (repeatable)");
  lc->add_option("--alpha", le->alpha, "box mass parameter, (0, 1) (default 0.05)");
  lc->add_option("--beta", le->beta, "variance parameter for k, [0, 1) (default 0.05)");
  lc->add_option("--fd-order", le->fd_order, "finite-difference order of Eq 3.1, even >= 2 (default 2)");
  lc->add_flag("--first-order", le->first_order, "also learn velocity synergies (timed recordings)");
  lc->add_flag("--tree", le->tree, "build the synergy tree (Algorithm 8)");
  lc->add_flag("--sector-tree", le->sector_tree, "build the sector tree (Section 5.1.2)");
  lc->add_flag("--phases", le->phases, "detect phases (Section 5.2.2)");
  lc->add_option("--tree-min-samples", le->tree_min_samples, "synergy tree minimum samples per cell (default 100)");
  lc->add_option("--tree-max-aspect", le->tree_max_aspect, "synergy tree largest aspect ratio (default 5)");
  lc->add_flag("--replace", le->replace, "replace a model of that name");
  lc->add_flag("--no-persist", le->no_persist, "memory only");
  lc->footer(
      "Example:\n  synergos map --file assembly/s1.txt --save s1.json\n"
      "  synergos learn --name assembly2 --task assembly --group arms --mapped s1.json --first-order --tree");
  cmds.On(lc, [&s, le] { return Learn(s, *le); });
}

}  // namespace synergos::cli
