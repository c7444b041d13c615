#include "core/synergy/storage.h"

#include <fcntl.h>
#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <system_error>
#include <utility>

#include "core/common/error.h"
#include "core/common/hash.h"
#include "synergos/v1/model.pb.h"

namespace synergos::synergy {
namespace {

namespace pb = ::synergos::v1;

constexpr char kMagic[4] = {'S', 'Y', 'N', 'M'};
constexpr size_t kHeaderSize = 4 + 4 + 8;
constexpr size_t kChecksumSize = 32;  // raw SHA-256

// ---- little-endian fields ---------------------------------------------------------------------

void PutLe(std::string* out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

std::uint64_t GetLe(std::string_view in, size_t offset, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i)
    v |= static_cast<std::uint64_t>(static_cast<unsigned char>(in[offset + i])) << (8 * i);
  return v;
}

std::string Sha256Raw(std::string_view bytes) {
  const std::string hex = Sha256Hex(bytes);
  std::string raw(kChecksumSize, '\0');
  for (size_t i = 0; i < kChecksumSize; ++i)
    raw[i] = static_cast<char>(std::stoi(hex.substr(2 * i, 2), nullptr, 16));
  return raw;
}

std::string Hex(std::string_view raw) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (unsigned char c : raw) {
    s.push_back(digits[c >> 4]);
    s.push_back(digits[c & 0xf]);
  }
  return s;
}

// ---- model -> proto ----------------------------------------------------------------------------

void ToProto(const Eigen::MatrixXd& m, pb::Matrix* out) {
  out->set_rows(static_cast<std::uint32_t>(m.rows()));
  out->set_cols(static_cast<std::uint32_t>(m.cols()));
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) out->add_data(m(r, c));
  }
}

void ToProto(const Eigen::VectorXd& v, google::protobuf::RepeatedField<double>* out) {
  for (Eigen::Index i = 0; i < v.size(); ++i) out->Add(v(i));
}

// basis.h sign rule: the largest-magnitude component of each column is positive (ties: lowest).
Eigen::MatrixXd WithSignRule(Eigen::MatrixXd axes) {
  for (Eigen::Index j = 0; j < axes.cols(); ++j) {
    Eigen::Index largest = 0;
    for (Eigen::Index i = 1; i < axes.rows(); ++i) {
      if (std::abs(axes(i, j)) > std::abs(axes(largest, j))) largest = i;
    }
    if (axes.rows() > 0 && axes(largest, j) < 0) axes.col(j) = -axes.col(j);
  }
  return axes;
}

bool FollowsSignRule(const Eigen::MatrixXd& axes) {
  for (Eigen::Index j = 0; j < axes.cols(); ++j) {
    Eigen::Index largest = 0;
    for (Eigen::Index i = 1; i < axes.rows(); ++i) {
      if (std::abs(axes(i, j)) > std::abs(axes(largest, j))) largest = i;
    }
    if (axes.rows() > 0 && axes(largest, j) < 0) return false;
  }
  return true;
}

void ToProto(const SynergyBasis& b, pb::SynergyBasis* out) {
  ToProto(b.mean, out->mutable_mean());
  ToProto(b.covariance, out->mutable_covariance());
  ToProto(WithSignRule(b.axes), out->mutable_axes());
  ToProto(b.sigma, out->mutable_sigma());
  out->set_num_samples(static_cast<std::uint64_t>(b.num_samples));
  for (CoordinateKind k : b.kinds) {
    out->add_kinds(k == CoordinateKind::kAngular ? pb::COORDINATE_KIND_ANGULAR : pb::COORDINATE_KIND_LINEAR);
  }
}

void ToProto(const std::vector<TreeNode>& nodes, google::protobuf::RepeatedPtrField<pb::TreeNode>* out) {
  for (const TreeNode& n : nodes) {
    pb::TreeNode* node = out->Add();
    if (n.is_leaf()) {
      node->set_leaf(static_cast<std::uint32_t>(n.leaf));
    } else {
      pb::TreeSplit* s = node->mutable_split();
      s->set_axis(static_cast<std::uint32_t>(n.axis));
      s->set_value(n.value);
      s->set_left(static_cast<std::uint32_t>(n.left));
      s->set_right(static_cast<std::uint32_t>(n.right));
    }
  }
}

pb::SynergyModel ToProto(const SynergyModel& model) {
  pb::SynergyModel out;
  out.set_format_version(model.format_version);
  out.set_task(model.task);
  const ModelProvenance& p = model.provenance;
  pb::Provenance* po = out.mutable_provenance();
  po->set_robot_name(p.robot_name);
  po->set_group_name(p.group_name);
  for (const std::string& j : p.joint_names) po->add_joint_names(j);
  po->set_robot_description_sha256(p.robot_description_sha256);
  for (const RecordingRef& r : p.recordings) {
    pb::RecordingRef* ro = po->add_recordings();
    ro->set_name(r.name);
    ro->set_sha256(r.sha256);
  }
  po->set_alpha(p.alpha);
  po->set_beta(p.beta);
  po->set_finite_difference_order(static_cast<std::uint32_t>(p.finite_difference_order));
  for (const auto& [key, value] : p.mapping_parameters) {  // std::map: sorted by key
    pb::KeyValue* kv = po->add_mapping_parameters();
    kv->set_key(key);
    kv->set_value(value);
  }
  if (model.zero_order) {
    pb::ZeroOrderSynergies* z = out.mutable_zero_order();
    ToProto(model.zero_order->basis, z->mutable_basis());
    z->set_alpha(model.zero_order->box_params.alpha);
    z->set_beta(model.zero_order->box_params.beta);
    const SynergyBox box = model.zero_order->Box();
    z->set_lambda(box.lambda());
    z->set_k(static_cast<std::uint32_t>(box.dimension()));
  }
  if (model.first_order) ToProto(*model.first_order, out.mutable_first_order());
  if (model.synergy_tree) {
    const SynergyTreeParts& t = model.synergy_tree->parts();
    pb::SynergyTree* to = out.mutable_synergy_tree();
    ToProto(t.origin, to->mutable_origin());
    ToProto(t.axes, to->mutable_axes());  // zero-order axes as stored in the tree
    ToProto(t.half_sides, to->mutable_half_sides());
    ToProto(t.nodes, to->mutable_nodes());
    for (const SynergyBasis& b : t.leaves) ToProto(b, to->add_leaves());
    pb::SynergyTreeParams* pp = to->mutable_params();
    pp->set_min_samples(static_cast<std::uint32_t>(t.params.min_samples));
    pp->set_max_aspect_ratio(t.params.max_aspect_ratio);
    pp->set_candidates_per_axis(static_cast<std::uint32_t>(t.params.candidates_per_axis));
    pp->set_max_depth(static_cast<std::uint32_t>(t.params.max_depth));
    pp->set_velocity_variance(t.params.velocity_variance);
  }
  if (model.sector_tree) {
    const SectorTreeParts& t = model.sector_tree->parts();
    pb::SectorTree* so = out.mutable_sector_tree();
    so->set_rho_min(t.root.rho_min);
    so->set_rho_max(t.root.rho_max);
    so->set_phi_min(t.root.phi_min);
    so->set_phi_max(t.root.phi_max);
    ToProto(t.nodes, so->mutable_nodes());
    for (const SynergyBasis& b : t.leaves) ToProto(b, so->add_leaves());
    pb::SectorTreeParams* pp = so->mutable_params();
    pp->set_min_samples(static_cast<std::uint32_t>(t.params.min_samples));
    pp->set_max_aspect_ratio(t.params.max_aspect_ratio);
    pp->set_candidates_per_axis(static_cast<std::uint32_t>(t.params.candidates_per_axis));
    pp->set_max_depth(static_cast<std::uint32_t>(t.params.max_depth));
  }
  for (const PhaseSplit& s : model.phase_splits) {
    pb::PhaseSplit* so = out.add_phase_splits();
    so->set_recording(s.recording);
    so->set_split_index(static_cast<std::uint32_t>(s.split_index));
    so->set_transition_time(s.transition_time);
    so->set_likeness(s.likeness);
    so->set_num_samples(static_cast<std::uint32_t>(s.num_samples));
  }
  return out;
}

// ---- proto -> model (throws InvalidArgument(field, ...); ParseModel prefixes the origin) -------

int ToInt(std::uint64_t v, const std::string& field) {
  if (v > static_cast<std::uint64_t>(std::numeric_limits<int>::max())) {
    throw InvalidArgument(field, "value " + std::to_string(v) + " is too large");
  }
  return static_cast<int>(v);
}

Eigen::VectorXd FromProto(const google::protobuf::RepeatedField<double>& v) {
  Eigen::VectorXd out(v.size());
  for (int i = 0; i < v.size(); ++i) out(i) = v.Get(i);
  return out;
}

Eigen::MatrixXd FromProto(const pb::Matrix& m, const std::string& field) {
  const std::uint64_t expected = static_cast<std::uint64_t>(m.rows()) * m.cols();
  if (expected != static_cast<std::uint64_t>(m.data_size())) {
    throw InvalidArgument(field, "expected rows x cols = " + std::to_string(m.rows()) + " x " +
                                     std::to_string(m.cols()) + " values, got " +
                                     std::to_string(m.data_size()));
  }
  Eigen::MatrixXd out(m.rows(), m.cols());
  for (Eigen::Index r = 0; r < out.rows(); ++r) {
    for (Eigen::Index c = 0; c < out.cols(); ++c) out(r, c) = m.data(static_cast<int>(r * out.cols() + c));
  }
  return out;
}

SynergyBasis FromProto(const pb::SynergyBasis& b, const std::string& field) {
  SynergyBasis out;
  out.mean = FromProto(b.mean());
  out.covariance = FromProto(b.covariance(), field + ".covariance");
  out.axes = FromProto(b.axes(), field + ".axes");
  out.sigma = FromProto(b.sigma());
  out.num_samples = ToInt(b.num_samples(), field + ".num_samples");
  for (int i = 0; i < b.kinds_size(); ++i) {
    switch (b.kinds(i)) {
      case pb::COORDINATE_KIND_LINEAR:
        out.kinds.push_back(CoordinateKind::kLinear);
        break;
      case pb::COORDINATE_KIND_ANGULAR:
        out.kinds.push_back(CoordinateKind::kAngular);
        break;
      default:
        throw InvalidArgument(field + ".kinds[" + std::to_string(i) + "]",
                              "expected LINEAR or ANGULAR, got enum value " + std::to_string(b.kinds(i)));
    }
  }
  const Eigen::Index n = out.mean.size();
  if (out.axes.rows() != n || out.axes.cols() != n || out.covariance.rows() != n ||
      out.covariance.cols() != n || out.sigma.size() != n ||
      static_cast<Eigen::Index>(out.kinds.size()) != n) {
    throw InvalidArgument(field, "expected mean, sigma, kinds of " + std::to_string(n) + " values and " +
                                     std::to_string(n) + "x" + std::to_string(n) + " covariance and axes");
  }
  if (!FollowsSignRule(out.axes)) {
    throw InvalidArgument(field + ".axes",
                          "expected each column's largest-magnitude component to be positive");
  }
  return out;
}

std::vector<TreeNode> FromProto(const google::protobuf::RepeatedPtrField<pb::TreeNode>& nodes,
                                const std::string& field) {
  std::vector<TreeNode> out;
  for (int i = 0; i < nodes.size(); ++i) {
    const pb::TreeNode& n = nodes.Get(i);
    const std::string w = field + ".nodes[" + std::to_string(i) + "]";
    TreeNode t;
    switch (n.kind_case()) {
      case pb::TreeNode::kLeaf:
        t.leaf = ToInt(n.leaf(), w + ".leaf");
        break;
      case pb::TreeNode::kSplit:
        t.axis = ToInt(n.split().axis(), w + ".axis");
        t.value = n.split().value();
        t.left = ToInt(n.split().left(), w + ".left");
        t.right = ToInt(n.split().right(), w + ".right");
        break;
      default:
        throw InvalidArgument(w, "expected a split or a leaf, got neither");
    }
    out.push_back(t);
  }
  return out;
}

SynergyModel FromProto(const pb::SynergyModel& in) {
  SynergyModel model;
  model.format_version = in.format_version();
  model.task = in.task();
  const pb::Provenance& po = in.provenance();
  ModelProvenance& p = model.provenance;
  p.robot_name = po.robot_name();
  p.group_name = po.group_name();
  p.joint_names.assign(po.joint_names().begin(), po.joint_names().end());
  p.robot_description_sha256 = po.robot_description_sha256();
  for (const pb::RecordingRef& r : po.recordings())
    p.recordings.push_back(RecordingRef{r.name(), r.sha256()});
  p.alpha = po.alpha();
  p.beta = po.beta();
  p.finite_difference_order = ToInt(po.finite_difference_order(), "provenance.finite_difference_order");
  for (const pb::KeyValue& kv : po.mapping_parameters()) {
    if (!p.mapping_parameters.emplace(kv.key(), kv.value()).second) {
      throw InvalidArgument("provenance.mapping_parameters", "key '" + kv.key() + "' appears twice");
    }
  }
  if (in.has_zero_order()) {
    const pb::ZeroOrderSynergies& z = in.zero_order();
    ZeroOrderSynergies zo{FromProto(z.basis(), "zero_order.basis"), SynergyBoxParams{z.alpha(), z.beta()}};
    const SynergyBox box = zo.Box();
    if (box.lambda() != z.lambda() || static_cast<std::uint32_t>(box.dimension()) != z.k()) {
      throw InvalidArgument(
          "zero_order", "stored lambda " + std::to_string(z.lambda()) + " and k " + std::to_string(z.k()) +
                            " disagree with those of the basis and alpha, "
                            "beta (" +
                            std::to_string(box.lambda()) + ", " + std::to_string(box.dimension()) + ")");
    }
    model.zero_order = std::move(zo);
  }
  if (in.has_first_order()) model.first_order = FromProto(in.first_order(), "first_order");
  if (in.has_synergy_tree()) {
    const pb::SynergyTree& t = in.synergy_tree();
    SynergyTreeParts parts;
    parts.origin = FromProto(t.origin());
    parts.axes = FromProto(t.axes(), "synergy_tree.axes");
    parts.half_sides = FromProto(t.half_sides());
    parts.nodes = FromProto(t.nodes(), "synergy_tree");
    for (int i = 0; i < t.leaves_size(); ++i) {
      parts.leaves.push_back(FromProto(t.leaves(i), "synergy_tree.leaves[" + std::to_string(i) + "]"));
    }
    parts.params.min_samples = ToInt(t.params().min_samples(), "synergy_tree.params.min_samples");
    parts.params.max_aspect_ratio = t.params().max_aspect_ratio();
    parts.params.candidates_per_axis =
        ToInt(t.params().candidates_per_axis(), "synergy_tree.params.candidates_per_axis");
    parts.params.max_depth = ToInt(t.params().max_depth(), "synergy_tree.params.max_depth");
    parts.params.velocity_variance = t.params().velocity_variance();
    model.synergy_tree.emplace(std::move(parts));
  }
  if (in.has_sector_tree()) {
    const pb::SectorTree& t = in.sector_tree();
    SectorTreeParts parts;
    parts.root = Sector{t.rho_min(), t.rho_max(), t.phi_min(), t.phi_max()};
    parts.nodes = FromProto(t.nodes(), "sector_tree");
    for (int i = 0; i < t.leaves_size(); ++i) {
      parts.leaves.push_back(FromProto(t.leaves(i), "sector_tree.leaves[" + std::to_string(i) + "]"));
    }
    parts.params.min_samples = ToInt(t.params().min_samples(), "sector_tree.params.min_samples");
    parts.params.max_aspect_ratio = t.params().max_aspect_ratio();
    parts.params.candidates_per_axis =
        ToInt(t.params().candidates_per_axis(), "sector_tree.params.candidates_per_axis");
    parts.params.max_depth = ToInt(t.params().max_depth(), "sector_tree.params.max_depth");
    model.sector_tree.emplace(std::move(parts));
  }
  for (int i = 0; i < in.phase_splits_size(); ++i) {
    const pb::PhaseSplit& s = in.phase_splits(i);
    const std::string w = "phase_splits[" + std::to_string(i) + "]";
    model.phase_splits.push_back(PhaseSplit{s.recording(), ToInt(s.split_index(), w + ".split_index"),
                                            s.transition_time(), s.likeness(),
                                            ToInt(s.num_samples(), w + ".num_samples")});
  }
  ValidateModel(model, "model");
  return model;
}

// ---- files -------------------------------------------------------------------------------------

[[noreturn]] void ThrowIo(const std::string& what, const std::string& path) {
  throw std::system_error(errno, std::generic_category(), what + " '" + path + "'");
}

void WriteAll(int fd, const std::string& bytes, const std::string& path) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      ThrowIo("cannot write", path);
    }
    done += static_cast<size_t>(w);
  }
}

}  // namespace

std::string SerializeModel(const SynergyModel& model) {
  ValidateModel(model, "model");
  const pb::SynergyModel message = ToProto(model);
  std::string payload;
  {
    google::protobuf::io::StringOutputStream stream(&payload);
    google::protobuf::io::CodedOutputStream coded(&stream);
    coded.SetSerializationDeterministic(true);  // same model, same bytes
    if (!message.SerializeToCodedStream(&coded) || coded.HadError()) {
      throw InvalidArgument("model", "protobuf serialisation failed");
    }
  }
  std::string file(kMagic, sizeof(kMagic));
  PutLe(&file, model.format_version, 4);
  PutLe(&file, payload.size(), 8);
  file += payload;
  file += Sha256Raw(file);  // checksum of header and payload
  return file;
}

SynergyModel ParseModel(std::string_view bytes, const std::string& origin,
                        const ModelExpectations& expected) {
  const auto refuse = [&origin](const std::string& problem) { return InvalidArgument(origin, problem); };
  if (bytes.size() < kHeaderSize + kChecksumSize) {
    throw refuse("truncated or not a synergy model file: " + std::to_string(bytes.size()) +
                 " bytes, shorter than the smallest model file (" +
                 std::to_string(kHeaderSize + kChecksumSize) + ")");
  }
  if (bytes.substr(0, 4) != std::string_view(kMagic, 4)) {
    throw refuse("not a synergy model file: expected magic bytes 'SYNM', found '" + Hex(bytes.substr(0, 4)) +
                 "' (hex)");
  }
  const std::uint64_t version = GetLe(bytes, 4, 4);
  if (version != kModelFormatVersion) {
    throw refuse("unsupported model format version " + std::to_string(version) +
                 "; this build reads version " + std::to_string(kModelFormatVersion) +
                 " (a newer file, or a corrupt header)");
  }
  const std::uint64_t length = GetLe(bytes, 8, 8);
  const std::uint64_t available = bytes.size() - kHeaderSize - kChecksumSize;
  if (length > available) {
    throw refuse("truncated: the header announces a " + std::to_string(length) +
                 "-byte payload, the file holds " + std::to_string(available) +
                 " payload bytes before the checksum");
  }
  if (length > static_cast<std::uint64_t>(std::numeric_limits<int>::max())) {
    throw refuse("unsupported: a " + std::to_string(length) +
                 "-byte payload exceeds the 2 GiB protobuf limit");
  }
  if (length < available) {
    throw refuse("corrupt: " + std::to_string(available - length) + " unexpected bytes after the " +
                 std::to_string(length) + "-byte payload and its checksum");
  }
  const std::string_view covered = bytes.substr(0, kHeaderSize + length);
  const std::string_view stored = bytes.substr(kHeaderSize + length, kChecksumSize);
  const std::string computed = Sha256Raw(covered);
  if (stored != computed) {
    throw refuse("corrupt: checksum mismatch (stored SHA-256 " + Hex(stored) + ", computed " + Hex(computed) +
                 ")");
  }
  pb::SynergyModel message;
  if (!message.ParseFromArray(bytes.data() + kHeaderSize, static_cast<int>(length))) {
    throw refuse("corrupt: the payload does not parse as synergos.v1.SynergyModel");
  }
  if (message.format_version() != version) {
    throw refuse("corrupt: the payload's format version " + std::to_string(message.format_version()) +
                 " differs from the header's " + std::to_string(version));
  }
  SynergyModel model;
  try {
    model = FromProto(message);
  } catch (const InvalidArgument& e) {
    throw refuse(std::string("inconsistent model contents: ") + e.what());
  }
  const ModelProvenance& p = model.provenance;
  if (expected.robot_description_sha256 && *expected.robot_description_sha256 != p.robot_description_sha256) {
    throw FailedPrecondition(origin + ": model learned on another robot description (SHA-256 '" +
                             p.robot_description_sha256 + "'), expected '" +
                             *expected.robot_description_sha256 + "'");
  }
  if (expected.joint_names && *expected.joint_names != p.joint_names) {
    const auto join = [](const std::vector<std::string>& v) {
      std::string s;
      for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
      return "[" + s + "]";
    };
    throw refuse("joint names " + join(p.joint_names) + " differ from the expected " +
                 join(*expected.joint_names));
  }
  return model;
}

void SaveModel(const SynergyModel& model, const std::string& path, const ModelWriteOptions& options) {
  const std::string bytes = SerializeModel(model);
  const size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  static std::atomic<unsigned> counter{0};
  const std::string temp = (dir == "/" ? "" : dir) + "/." + base + ".tmp-" + std::to_string(::getpid()) +
                           "-" + std::to_string(counter.fetch_add(1));

  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) ThrowIo("cannot create temporary file", temp);
  try {
    try {
      WriteAll(fd, bytes, temp);
      if (::fsync(fd) != 0) ThrowIo("cannot fsync", temp);
    } catch (...) {
      ::close(fd);
      throw;
    }
    if (::close(fd) != 0) ThrowIo("cannot close", temp);
    if (options.before_rename) options.before_rename(temp);
    if (::rename(temp.c_str(), path.c_str()) != 0) ThrowIo("cannot rename temporary file onto", path);
  } catch (...) {
    ::unlink(temp.c_str());
    throw;
  }
  // The rename is durable once the folder entry is on disk.
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) ThrowIo("cannot open folder to fsync", dir);
  const int rc = ::fsync(dfd);
  ::close(dfd);
  if (rc != 0) ThrowIo("cannot fsync folder", dir);
}

SynergyModel LoadModel(const std::string& path, const ModelExpectations& expected) {
  const std::string bytes = ReadFile(path);
  return ParseModel(bytes, path, expected);
}

}  // namespace synergos::synergy
