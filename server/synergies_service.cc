// Synergies service: the model registry (model_registry.h) and the task likeness of
// core/synergy/likeness.h. Learn and SelectForTask wait for the learning pipeline of core/ and are
// answered UNIMPLEMENTED by the generated base class.

#include "core/common/error.h"
#include "core/synergy/likeness.h"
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

}  // namespace synergos::server
