// Synergies service: the model registry (model_registry.h), the task likeness of
// core/synergy/likeness.h, learning (core/learning: mapped recordings or data-directory files ->
// a model written atomically into the registry) and the selection of synergies for a task
// (model_selection.h).

#include <chrono>
#include <cmath>

#include "core/common/error.h"
#include "core/common/hash.h"
#include "core/learning/learner.h"
#include "core/synergy/likeness.h"
#include "core/synergy/storage.h"
#include "server/convert.h"
#include "server/goals.h"
#include "server/model_selection.h"
#include "server/recordings.h"
#include "server/services.h"

namespace synergos::server {

void ModelSummaryToProto(const ModelEntry& e, v1::ModelSummary* out) {
  const synergy::SynergyModel& m = e.model;
  const synergy::ModelProvenance& p = m.provenance;
  out->set_name(e.name);
  out->set_task(m.task);
  out->set_robot(p.robot_name);
  out->set_group(p.group_name);
  for (const std::string& n : p.joint_names) out->add_joint_names(n);
  out->set_robot_description_sha256(p.robot_description_sha256);
  out->set_sha256(e.sha256);
  out->set_revision(e.revision);
  out->set_format_version(m.format_version);
  out->set_has_zero_order(m.zero_order.has_value());
  out->set_box_dimension(e.box ? e.box->dimension() : 0);
  out->set_alpha(p.alpha);
  out->set_beta(p.beta);
  out->set_has_first_order(m.first_order.has_value());
  out->set_has_synergy_tree(m.synergy_tree.has_value());
  out->set_synergy_tree_leaves(m.synergy_tree ? m.synergy_tree->num_leaves() : 0);
  out->set_has_sector_tree(m.sector_tree.has_value());
  out->set_num_phase_splits(static_cast<int>(m.phase_splits.size()));
  for (const synergy::RecordingRef& r : p.recordings) {
    v1::RecordingRef* pr = out->add_recordings();
    pr->set_name(r.name);
    pr->set_sha256(r.sha256);
  }
  out->set_source(e.source);
  out->set_file_bytes(e.bytes.size());
}

grpc::ServerUnaryReactor* SynergiesService::ListModels(grpc::CallbackServerContext* ctx,
                                                       const v1::ListModelsRequest* req,
                                                       v1::ListModelsResponse* resp) {
  return ServeUnary(state_.runtime, ctx, "Synergies.ListModels", req, resp,
                    [this](Call&, const v1::ListModelsRequest& r, v1::ListModelsResponse& out) {
    for (const ModelEntryPtr& e : state_.models->List()) {
      if (!r.group().empty() && e->model.provenance.group_name != r.group()) continue;
      if (!r.task().empty() && e->model.task != r.task()) continue;
      ModelSummaryToProto(*e, out.add_models());
    }
  });
}

grpc::ServerUnaryReactor* SynergiesService::GetModel(grpc::CallbackServerContext* ctx, const v1::GetModelRequest* req,
                                                     v1::GetModelResponse* resp) {
  return ServeUnary(state_.runtime, ctx, "Synergies.GetModel", req, resp,
                    [this](Call&, const v1::GetModelRequest& r, v1::GetModelResponse& out) {
    ModelRegistry::CheckName(r.name(), "name");
    const ModelEntryPtr e = state_.models->Find(r.name());
    ModelSummaryToProto(*e, out.mutable_summary());
    if (e->model.zero_order) {
      const synergy::SynergyBasis& b = e->model.zero_order->basis;
      for (Eigen::Index i = 0; i < b.mean.size(); ++i) out.add_mean(b.mean[i]);
      for (Eigen::Index i = 0; i < b.sigma.size(); ++i) out.add_sigma(b.sigma[i]);
      out.set_lambda(e->box ? e->box->lambda() : 0.0);
    }
    if (e->model.first_order) {
      const synergy::SynergyBasis& b = *e->model.first_order;
      for (Eigen::Index i = 0; i < b.sigma.size(); ++i) out.add_first_order_sigma(b.sigma[i]);
    }
    for (const auto& [k, v] : e->model.provenance.mapping_parameters) {
      v1::KeyValue* kv = out.add_mapping_parameters();
      kv->set_key(k);
      kv->set_value(v);
    }
    if (r.include_file()) out.set_file(e->bytes);
  });
}

grpc::ServerUnaryReactor* SynergiesService::PutModel(grpc::CallbackServerContext* ctx, const v1::PutModelRequest* req,
                                                     v1::PutModelResponse* resp) {
  return ServeUnary(state_.runtime, ctx, "Synergies.PutModel", req, resp,
                    [this](Call&, const v1::PutModelRequest& r, v1::PutModelResponse& out) {
    if (r.file().empty()) throw InvalidArgument("file", "expected the model file bytes, got none");
    const auto [entry, replaced] =
        state_.models->Put(r.name(), r.file(), r.replace(), r.has_persist() ? r.persist() : true);
    ModelSummaryToProto(*entry, out.mutable_summary());
    out.set_replaced(replaced);
  });
}

grpc::ServerUnaryReactor* SynergiesService::DeleteModel(grpc::CallbackServerContext* ctx,
                                                        const v1::DeleteModelRequest* req,
                                                        v1::DeleteModelResponse* resp) {
  return ServeUnary(state_.runtime, ctx, "Synergies.DeleteModel", req, resp,
                    [this](Call&, const v1::DeleteModelRequest& r, v1::DeleteModelResponse& out) {
    ModelRegistry::CheckName(r.name(), "name");
    out.set_file_deleted(state_.models->Delete(r.name(), r.has_delete_file() ? r.delete_file() : true));
  });
}

grpc::ServerUnaryReactor* SynergiesService::ReloadModels(grpc::CallbackServerContext* ctx,
                                                         const v1::ReloadModelsRequest* req,
                                                         v1::ReloadModelsResponse* resp) {
  return ServeUnary(state_.runtime, ctx, "Synergies.ReloadModels", req, resp,
                    [this](Call&, const v1::ReloadModelsRequest&, v1::ReloadModelsResponse& out) {
    const ModelRegistry::LoadReport report = state_.models->Reload();
    for (const std::string& s : report.added) out.add_added(s);
    for (const std::string& s : report.replaced) out.add_replaced(s);
    for (const std::string& s : report.removed) out.add_removed(s);
    for (const std::string& s : report.refused) out.add_refused(s);
  });
}

grpc::ServerUnaryReactor* SynergiesService::TaskLikeness(grpc::CallbackServerContext* ctx,
                                                         const v1::TaskLikenessRequest* req,
                                                         v1::TaskLikenessResponse* resp) {
  return ServeUnary(state_.runtime, ctx, "Synergies.TaskLikeness", req, resp,
                    [this](Call&, const v1::TaskLikenessRequest& r, v1::TaskLikenessResponse& out) {
    ModelRegistry::CheckName(r.model_a(), "model_a");
    ModelRegistry::CheckName(r.model_b(), "model_b");
    const ModelEntryPtr a = state_.models->Find(r.model_a(), "model_a");
    const ModelEntryPtr b = state_.models->Find(r.model_b(), "model_b");
    if (a->model.provenance.joint_names != b->model.provenance.joint_names) {
      throw InvalidArgument("model_b", "expected a model over the joints of '" + a->name + "' (group '" +
                                           a->model.provenance.group_name + "'), got group '" +
                                           b->model.provenance.group_name + "'");
    }
    const bool first = r.order() == v1::FIRST_ORDER;
    auto basis = [&](const ModelEntry& e, const char* field) -> const synergy::SynergyBasis& {
      if (first) {
        if (!e.model.first_order) throw FailedPrecondition(std::string(field) + ": model '" + e.name + "' has no first-order synergies");
        return *e.model.first_order;
      }
      if (!e.model.zero_order) throw FailedPrecondition(std::string(field) + ": model '" + e.name + "' has no zero-order synergies");
      return e.model.zero_order->basis;
    };
    synergy::LikenessParams params;
    if (r.has_regularisation()) {
      if (!(r.regularisation() >= 0.0) || !std::isfinite(r.regularisation())) {
        throw InvalidArgument("regularisation", "expected a finite value >= 0, got " + std::to_string(r.regularisation()));
      }
      params.regularisation = r.regularisation();
    }
    const synergy::SynergyBasis& ba = basis(*a, "model_a");
    const synergy::SynergyBasis& bb = basis(*b, "model_b");
    const double log_l = synergy::LogTaskLikeness(ba, bb, params);
    const double l = synergy::TaskLikeness(ba, bb, params);
    out.set_likeness(l);
    out.set_log_likeness(log_l);
    out.set_proximity(1.0 - l);
  });
}

namespace {

// A mapped recording of the request as the learner's input: every frame mapped and both arms
// tracked, the group's values over `home`.
learning::MappedRecording FromProto(const robot::RobotModel& robot, const robot::Group& group,
                                    const v1::MappedRecording& m, bool timed, const std::string& field) {
  const std::vector<std::string> names = GroupJointNames(robot, group);
  const v1::JointTrajectory& t = m.configurations();
  if (t.joint_names_size() > 0) {
    if (t.joint_names_size() != static_cast<int>(names.size())) {
      throw InvalidArgument(field + ".configurations.joint_names", "expected the " + std::to_string(names.size()) +
                                                                       " joints of group '" + group.name + "', got " +
                                                                       std::to_string(t.joint_names_size()));
    }
    for (int i = 0; i < t.joint_names_size(); ++i) {
      if (t.joint_names(i) != names[static_cast<std::size_t>(i)]) {
        throw InvalidArgument(field + ".configurations.joint_names[" + std::to_string(i) + "]",
                              "expected '" + names[static_cast<std::size_t>(i)] + "' (group order), got '" +
                                  t.joint_names(i) + "'");
      }
    }
  }
  if (t.points_size() == 0) throw InvalidArgument(field + ".configurations.points", "expected at least one point");
  learning::MappedRecording r;
  r.name = m.name().empty() ? field : m.name();
  if (!m.sha256().empty()) {
    const bool hex = m.sha256().size() == 64 && m.sha256().find_first_not_of("0123456789abcdef") == std::string::npos;
    if (!hex) throw InvalidArgument(field + ".sha256", "expected 64 lower-case hex digits");
    r.sha256 = m.sha256();
  } else {
    r.sha256 = Sha256Hex(t.SerializeAsString());
  }
  const std::size_t n = static_cast<std::size_t>(t.points_size());
  r.states.resize(static_cast<Eigen::Index>(n), robot.num_variables());
  const Eigen::VectorXd home = robot.HomeState();
  bool increasing = true;
  for (std::size_t k = 0; k < n; ++k) {
    const v1::TrajectoryPoint& p = t.points(static_cast<int>(k));
    const std::string pf = field + ".configurations.points[" + std::to_string(k) + "]";
    if (p.positions_size() != static_cast<int>(names.size())) {
      throw InvalidArgument(pf + ".positions", "expected " + std::to_string(names.size()) + " values, got " +
                                                   std::to_string(p.positions_size()));
    }
    Eigen::VectorXd q(static_cast<Eigen::Index>(names.size()));
    for (int j = 0; j < p.positions_size(); ++j) q[j] = p.positions(j);
    robot.CheckGroupValues(group, q, pf + ".positions");
    Eigen::VectorXd s = home;
    robot.SetGroupValues(group, q, s);
    r.states.row(static_cast<Eigen::Index>(k)) = s.transpose();
    if (!std::isfinite(p.time_from_start_s())) throw InvalidArgument(pf + ".time_from_start_s", "expected a finite time");
    if (k > 0 && !(p.time_from_start_s() > r.time.back())) increasing = false;
    r.time.push_back(p.time_from_start_s());
  }
  if (!increasing) {
    if (timed) {
      throw InvalidArgument(field + ".configurations.points", "first-order synergies need strictly increasing "
                                                              "time_from_start_s");
    }
    for (std::size_t k = 0; k < n; ++k) r.time[k] = static_cast<double>(k);
  }
  r.ok.assign(n, 1);
  r.jump.assign(n, 0);
  for (int side = 0; side < 2; ++side) {
    r.tracked[side].assign(n, 1);
    r.hand_mapped[side].assign(n, 1);
  }
  r.tracking_error.assign(n, 0.0);
  r.dissimilarity.assign(n, 0.0);
  r.position_error.assign(n, 0.0);
  r.orientation_error.assign(n, std::nan(""));
  r.notes.push_back("mapped by the client (Synergies.Learn)");
  return r;
}

}  // namespace

grpc::ServerUnaryReactor* SynergiesService::Learn(grpc::CallbackServerContext* ctx, const v1::LearnRequest* req,
                                                  v1::LearnResponse* resp) {
  return ServeUnary(state_.runtime, ctx, "Synergies.Learn", req, resp,
                    [this](Call& call, const v1::LearnRequest& r, v1::LearnResponse& out) {
    const auto t0 = std::chrono::steady_clock::now();
    const RobotEntry& entry = state_.Robot(r.robot());
    const robot::RobotModel& robot = *entry.model;
    ModelRegistry::CheckName(r.name(), "name");
    if (r.task().empty()) throw InvalidArgument("task", "required: the task the model is learned for");
    if (r.group().empty()) throw InvalidArgument("group", "required: the planning group");
    const robot::Group& group = FindGroup(robot, r.group(), "group");
    if (r.recordings_size() == 0 && r.files_size() == 0) {
      throw InvalidArgument("recordings", "expected at least one mapped recording or data-directory file");
    }
    learning::ModelSpec spec;
    spec.name = r.name();
    spec.task = r.task();
    spec.group = group.name;
    spec.origin = "recorded";
    if (!(std::isfinite(r.alpha()) && r.alpha() >= 0 && r.alpha() < 1)) throw InvalidArgument("alpha", "expected 0 (0.05) or a value in (0, 1)");
    if (!(std::isfinite(r.beta()) && r.beta() >= 0 && r.beta() < 1)) throw InvalidArgument("beta", "expected a value in [0, 1) (0: 0.05)");
    if (r.alpha() > 0) spec.alpha = r.alpha();
    if (r.beta() > 0) spec.beta = r.beta();
    if (r.finite_difference_order() != 0) {
      if (r.finite_difference_order() < 2 || r.finite_difference_order() % 2 != 0) {
        throw InvalidArgument("finite_difference_order", "expected an even order >= 2 (0: 2)");
      }
      spec.finite_difference_order = r.finite_difference_order();
    }
    spec.first_order = r.learn_first_order() || r.build_synergy_tree();
    spec.synergy_tree = r.build_synergy_tree();
    spec.sector_tree = r.build_sector_tree();
    if (r.detect_phases()) {
      throw InvalidArgument("detect_phases", "phase splits are learned for a pre-grasp or grasp part of grasp "
                                             "demonstrations (synergos-learn); the API learns from whole recordings");
    }
    if (r.tree_min_samples() != 0) {
      if (r.tree_min_samples() < 2) throw InvalidArgument("tree_min_samples", "expected >= 2 (0: 100)");
      spec.tree_params.min_samples = r.tree_min_samples();
    }
    if (r.tree_max_aspect_ratio() != 0) {
      if (!(std::isfinite(r.tree_max_aspect_ratio()) && r.tree_max_aspect_ratio() >= 1)) {
        throw InvalidArgument("tree_max_aspect_ratio", "expected >= 1 (0: 5)");
      }
      spec.tree_params.max_aspect_ratio = r.tree_max_aspect_ratio();
    }

    std::vector<learning::MappedRecording> mapped;
    for (int i = 0; i < r.recordings_size(); ++i) {
      mapped.push_back(FromProto(robot, group, r.recordings(i), spec.first_order, "recordings[" + std::to_string(i) + "]"));
    }
    if (r.files_size() > 0) {
      const MappingSetup setup = MappingFromProto(r.mapping_options(), "mapping_options");
      std::vector<learning::Source> sources;
      for (int i = 0; i < r.files_size(); ++i) {
        const std::string field = "files[" + std::to_string(i) + "]";
        const std::string rel = ResolveDataFile(state_.data_dir, r.files(i), field);
        learning::Source src;
        src.recording = PrepareRecording(ReadDataRecording(state_.data_dir, rel, v1::RECORDING_FORMAT_UNSPECIFIED, "", field), setup);
        src.name = rel;
        src.sha256 = src.recording.source_sha256;
        sources.push_back(std::move(src));
        call.CheckStop();
      }
      learning::MapSpec map_spec;
      map_spec.params = setup.params;
      map_spec.adapter.use_hands = setup.hands;
      spec.mapping_parameters = learning::MappingParametersText(map_spec);
      for (learning::MappedRecording& m : learning::MapSources(entry.scenes->Current()->World(), sources, map_spec)) {
        mapped.push_back(std::move(m));
      }
    }
    call.CheckStop();
    const learning::LearnedModel learned = learning::LearnModel(robot, mapped, spec);
    const bool persist = r.has_persist() ? r.persist() : true;
    const auto [model, replaced] =
        state_.models->Put(r.name(), synergy::SerializeModel(learned.model), r.replace(), persist);
    (void)replaced;
    ModelSummaryToProto(*model, out.mutable_summary());
    out.set_learning_time_s(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  });
}

grpc::ServerUnaryReactor* SynergiesService::SelectForTask(grpc::CallbackServerContext* ctx,
                                                          const v1::SelectForTaskRequest* req,
                                                          v1::SelectForTaskResponse* resp) {
  return ServeUnary(state_.runtime, ctx, "Synergies.SelectForTask", req, resp,
                    [this](Call&, const v1::SelectForTaskRequest& r, v1::SelectForTaskResponse& out) {
    const RobotEntry& entry = state_.Robot(r.robot());
    const robot::RobotModel& robot = *entry.model;
    if (r.group().empty()) throw InvalidArgument("group", "required: the planning group");
    const robot::Group& group = FindGroup(robot, r.group(), "group");
    const int sources = (r.samples_size() > 0 ? 1 : 0) + (r.reference_model().empty() ? 0 : 1) + (r.task().empty() ? 0 : 1);
    if (sources != 1) {
      throw InvalidArgument("samples", "expected exactly one of samples, reference_model and task, got " +
                                           std::to_string(sources));
    }
    if (r.max_results() < 0) throw InvalidArgument("max_results", "expected >= 0 (0: all)");
    if (r.num_task_samples() < 0 || r.num_task_samples() > 10000) {
      throw InvalidArgument("num_task_samples", "expected 0 (100) to 10000");
    }
    std::vector<Eigen::VectorXd> samples;
    synergy::SynergyBasis reference;
    if (!r.reference_model().empty()) {
      ModelRegistry::CheckName(r.reference_model(), "reference_model");
      const ModelEntryPtr ref = state_.models->Find(r.reference_model(), "reference_model");
      if (!ref->model.zero_order) throw InvalidArgument("reference_model", "the model has no zero-order synergies");
      if (ref->model.provenance.joint_names != GroupJointNames(robot, group)) {
        throw InvalidArgument("reference_model", "model '" + ref->name + "' is of group '" +
                                                     ref->model.provenance.group_name + "', not '" + group.name + "'");
      }
      reference = ref->model.zero_order->basis;
    } else {
      if (!r.task().empty()) {
        const tasks::Task t = LoadNamedTask(state_.robots_dir, robot.name(), r.task(), "task");
        const TaskSets sets = SampleTaskSets(entry.model, group, t, robot.HomeState(),
                                             r.num_task_samples() > 0 ? r.num_task_samples() : 100, 1);
        samples = sets.start;
        samples.insert(samples.end(), sets.goal.begin(), sets.goal.end());
        if (samples.size() < 2) {
          throw FailedPrecondition("task: task '" + r.task() + "' gave " + std::to_string(samples.size()) +
                                   " reachable configurations (" + sets.first_reason + ")");
        }
      } else {
        for (int i = 0; i < r.samples_size(); ++i) {
          const std::string f = "samples[" + std::to_string(i) + "]";
          samples.push_back(robot.GetGroupValues(group, GroupStateFromProto(robot, group, r.samples(i), f, robot.HomeState())));
        }
      }
      reference = SampleBasis(robot, group, samples, "samples");
    }
    std::vector<std::string> names(r.candidates().begin(), r.candidates().end());
    // A reference model is a candidate of itself; leave it out of the default candidates.
    std::vector<RankedModel> ranked = RankModels(*state_.models, robot, group, reference, samples, "", names, "candidates");
    int count = 0;
    for (const RankedModel& m : ranked) {
      if (names.empty() && m.entry->name == r.reference_model()) continue;
      if (r.max_results() > 0 && count >= r.max_results()) break;
      v1::ModelRanking* o = out.add_ranking();
      o->set_model(m.entry->name);
      o->set_likeness(m.likeness);
      o->set_fraction_in_box(m.fraction_in_box);
      ++count;
    }
  });
}

}  // namespace synergos::server
