#include "cli/values.h"

#include <cctype>
#include <cstdlib>
#include <map>

#include "cli/output.h"

namespace synergos::cli {

std::optional<std::vector<double>> TryParseNumbers(const std::string& text) {
  std::vector<double> out;
  std::size_t i = 0;
  const auto is_sep = [](char c) { return c == ',' || c == ' ' || c == '\t' || c == ';'; };
  while (i < text.size()) {
    while (i < text.size() && is_sep(text[i])) ++i;
    if (i >= text.size()) break;
    std::size_t j = i;
    while (j < text.size() && !is_sep(text[j])) ++j;
    const std::string token = text.substr(i, j - i);
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0') return std::nullopt;
    out.push_back(v);
    i = j;
  }
  if (out.empty()) return std::nullopt;
  return out;
}

std::vector<double> ParseNumbers(const std::string& text, const std::string& flag) {
  auto values = TryParseNumbers(text);
  if (!values) throw UsageError(flag + ": expected numbers separated by commas, got '" + text + "'");
  return *values;
}

v1::Vector3 ParseVector3(const std::string& text, const std::string& flag) {
  const auto v = ParseNumbers(text, flag);
  if (v.size() != 3) {
    throw UsageError(flag + ": expected 3 numbers x,y,z, got " + std::to_string(v.size()) + " ('" + text + "')");
  }
  v1::Vector3 out;
  out.set_x(v[0]);
  out.set_y(v[1]);
  out.set_z(v[2]);
  return out;
}

v1::Pose ParsePose(const std::string& text, const std::string& flag) {
  const auto v = ParseNumbers(text, flag);
  if (v.size() != 3 && v.size() != 7) {
    throw UsageError(flag + ": expected x,y,z or x,y,z,qw,qx,qy,qz (3 or 7 numbers), got " +
                     std::to_string(v.size()) + " ('" + text + "')");
  }
  v1::Pose pose;
  pose.mutable_position()->set_x(v[0]);
  pose.mutable_position()->set_y(v[1]);
  pose.mutable_position()->set_z(v[2]);
  auto* q = pose.mutable_orientation();
  if (v.size() == 7) {
    q->set_w(v[3]);
    q->set_x(v[4]);
    q->set_y(v[5]);
    q->set_z(v[6]);
  } else {
    q->set_w(1.0);
  }
  return pose;
}

std::pair<std::string, std::string> ParseKeyValue(const std::string& text, const std::string& flag, char sep) {
  const std::size_t at = text.find(sep);
  if (at == std::string::npos || at == 0) {
    throw UsageError(flag + ": expected KEY" + std::string(1, sep) + "VALUE, got '" + text + "'");
  }
  return {text.substr(0, at), text.substr(at + 1)};
}

v1::AllowedCollision ParseAllowedCollision(const std::string& text, const std::string& flag) {
  auto [a, b] = ParseKeyValue(text, flag, ':');
  if (b.empty()) throw UsageError(flag + ": expected BODY:BODY (the second may be '*'), got '" + text + "'");
  v1::AllowedCollision out;
  out.set_a(a);
  out.set_b(b);
  return out;
}

std::vector<std::string> GroupJoints(Session& session, const std::string& group) {
  v1::GetGroupRequest req;
  session.Header(&req);
  req.set_robot(session.options().robot);
  req.set_group(group);
  const auto resp = session.Call<v1::GetGroupResponse>(
      "Robot.GetGroup", [&](grpc::ClientContext* c, v1::GetGroupResponse* r) { return session.robot().GetGroup(c, req, r); });
  return {resp.group().joint_names().begin(), resp.group().joint_names().end()};
}

v1::JointState ResolveJointState(Session& session, const std::string& spec, const std::string& flag,
                                 const std::vector<std::string>* group_joints) {
  v1::JointState out;
  if (spec.find('=') != std::string::npos) {
    std::string item;
    std::size_t i = 0;
    while (i <= spec.size()) {
      const std::size_t j = std::min(spec.find(',', i), spec.size());
      item = spec.substr(i, j - i);
      i = j + 1;
      if (item.empty()) continue;
      auto [name, value] = ParseKeyValue(item, flag);
      const auto v = ParseNumbers(value, flag + " (joint '" + name + "')");
      if (v.size() != 1) throw UsageError(flag + ": joint '" + name + "': expected one number, got '" + value + "'");
      out.add_names(name);
      out.add_positions(v[0]);
    }
    return out;
  }
  if (auto values = TryParseNumbers(spec)) {
    for (double v : *values) out.add_positions(v);
    return out;
  }
  for (char c : spec) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) {
      throw UsageError(flag + ": expected a named state (e.g. home), JOINT=VALUE,... or numbers, got '" + spec + "'");
    }
  }
  v1::GetNamedStateRequest req;
  session.Header(&req);
  req.set_robot(session.options().robot);
  req.set_name(spec);
  const auto resp = session.Call<v1::GetNamedStateResponse>(
      "Robot.GetNamedState",
      [&](grpc::ClientContext* c, v1::GetNamedStateResponse* r) { return session.robot().GetNamedState(c, req, r); });
  const v1::JointState& full = resp.full_state();
  if (group_joints == nullptr) return full;
  std::map<std::string, double> by_name;
  for (int k = 0; k < full.names_size() && k < full.positions_size(); ++k) by_name[full.names(k)] = full.positions(k);
  for (const std::string& joint : *group_joints) {
    const auto it = by_name.find(joint);
    if (it == by_name.end()) {
      throw UsageError(flag + ": named state '" + spec + "' from the server has no value for joint '" + joint + "'");
    }
    out.add_names(joint);
    out.add_positions(it->second);
  }
  return out;
}

}  // namespace synergos::cli
