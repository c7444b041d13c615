#include "core/planning/query.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <string>

#include "core/common/angles.h"
#include "core/common/check.h"
#include "core/common/error.h"
#include "core/planning/thread_pool.h"

namespace synergos::planning {

ConfigurationSet ConfigurationSet::Single(Eigen::VectorXd q) {
  ConfigurationSet s;
  s.configurations.push_back(std::move(q));
  return s;
}

ConfigurationSet ConfigurationSet::List(std::vector<Eigen::VectorXd> qs) {
  ConfigurationSet s;
  s.configurations = std::move(qs);
  return s;
}

ConfigurationSet ConfigurationSet::Sampled(std::function<Eigen::VectorXd(std::mt19937_64&)> fn) {
  ConfigurationSet s;
  s.sampler = std::move(fn);
  return s;
}

Eigen::VectorXd AlignToBox(const Eigen::VectorXd& q, const synergy::SynergyBox& box,
                           const std::vector<bool>& continuous) {
  Eigen::VectorXd out = q;
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    if (continuous[static_cast<std::size_t>(i)]) out[i] = box.mean()[i] + WrapToPi(q[i] - box.mean()[i]);
  }
  return out;
}

namespace {

// Fewest list entries worth a second thread (a checker is built per extra worker).
constexpr std::size_t kMinParallelEntries = 16;

struct Candidate {
  bool valid = false;
  Eigen::VectorXd q, q_box;
  double distance = 0.0;
};

class CandidateEvaluator {
 public:
  CandidateEvaluator(const synergy::SynergyBox* box, const QueryParams& params, GroupChecker& checker)
      : box_(box), params_(params), checker_(checker) {}

  static void Require(const Eigen::VectorXd& q, int size, const std::string& field) {
    RequireSize(q.size(), size, field);
    RequireFinite(q, field);
  }

  Candidate Evaluate(const Eigen::VectorXd& q, const std::string& field) {
    Require(q, checker_.size(), field);
    return EvaluateChecked(q);
  }

  /// Evaluate for a `q` already through Require.
  Candidate EvaluateChecked(const Eigen::VectorXd& q) {
    Candidate c;
    c.q = q;
    c.q_box = q;
    if (!checker_.IsValid(q)) return c;
    if (box_ != nullptr) {
      const Eigen::VectorXd aligned = AlignToBox(q, *box_, checker_.continuous());
      c.q_box = box_->Project(aligned);
      c.distance = (aligned - c.q_box).norm();
      if (c.distance > params_.max_box_distance) return c;
      // Condition (b): q' and the segment q -> q' collision-free. The segment is checked from q (a
      // valid state) towards q'; validity is symmetric, so it also serves q'_goal -> q_goal.
      if (c.distance > 1e-12 && !(checker_.IsValid(c.q_box) && checker_.CheckMotion(q, c.q_box))) {
        return c;
      }
    }
    c.valid = true;
    return c;
  }

 private:
  const synergy::SynergyBox* box_;
  const QueryParams& params_;
  GroupChecker& checker_;
};

// Reproducible across standard libraries (std::uniform_int_distribution is not).
std::size_t UniformIndex(std::mt19937_64& rng, std::size_t n) {
  return static_cast<std::size_t>(rng() % static_cast<std::uint64_t>(n));
}

// One side (start or goal) of the query procedure.
class Side {
 public:
  Side(const ConfigurationSet& set, std::string field, CandidateEvaluator& eval)
      : set_(set), field_(std::move(field)), eval_(eval) {}

  /// Evaluates every list entry (finite sets only).
  void EvaluateList(int& attempts) {
    for (const auto& q : set_.configurations) {
      ++attempts;
      Candidate c = eval_.Evaluate(q, field_);
      if (c.valid) valid_.push_back(std::move(c));
    }
  }
  /// As EvaluateList, with the list's candidates evaluated already (in list order).
  void AdoptList(std::vector<Candidate>::iterator begin, std::vector<Candidate>::iterator end,
                 int& attempts) {
    for (auto it = begin; it != end; ++it) {
      ++attempts;
      if (it->valid) valid_.push_back(std::move(*it));
    }
  }
  const std::vector<Candidate>& valid() const { return valid_; }

  /// A valid candidate: a random valid list entry, or sampler draws until one is valid. False when
  /// the attempts ran out or `stop` fired.
  bool Next(std::mt19937_64& rng, int max_attempts, int& attempts, const CancellationToken& stop,
            Candidate& out) {
    if (set_.finite()) {
      if (valid_.empty()) return false;
      out = valid_[UniformIndex(rng, valid_.size())];
      return true;
    }
    while (own_attempts_ < max_attempts) {
      if (stop.ShouldStop()) return false;
      ++own_attempts_;
      ++attempts;
      Candidate c = eval_.Evaluate(set_.sampler(rng), field_);
      if (c.valid) {
        out = std::move(c);
        ++num_valid_;
        return true;
      }
    }
    return false;
  }
  bool exhausted_without_valid() const { return set_.finite() ? valid_.empty() : num_valid_ == 0; }

 private:
  const ConfigurationSet& set_;
  std::string field_;
  CandidateEvaluator& eval_;
  std::vector<Candidate> valid_;
  int own_attempts_ = 0;
  int num_valid_ = 0;
};

}  // namespace

QuerySelection SelectQueries(const ConfigurationSet& start_set, const ConfigurationSet& goal_set,
                             const synergy::SynergyBox* box, const QueryParams& params, int n_c,
                             GroupChecker& checker, std::mt19937_64& rng, const CancellationToken& stop,
                             const QueryWorkers* workers) {
  if (params.num_sampled_queries < 1) {
    throw InvalidArgument("num_sampled_queries",
                          "expected N_c >= 1, got " + std::to_string(params.num_sampled_queries));
  }
  if (!(params.max_box_distance > 0)) {
    throw InvalidArgument("max_box_distance", "expected a positive distance in rad, got " +
                                                  std::to_string(params.max_box_distance));
  }
  if (params.max_attempts < 0) {
    throw InvalidArgument("max_attempts", "expected >= 0, got " + std::to_string(params.max_attempts));
  }
  if (n_c < 1) throw InvalidArgument("instances", "expected n_c >= 1, got " + std::to_string(n_c));
  if (start_set.empty()) throw InvalidArgument("start_set", "expected at least one candidate");
  if (goal_set.empty()) throw InvalidArgument("goal", "expected at least one candidate");

  const int big_n = params.num_sampled_queries;
  const int max_attempts = params.max_attempts > 0 ? params.max_attempts : 100 * big_n;
  CandidateEvaluator eval(box, params, checker);
  Side starts(start_set, "start_set", eval);
  Side goals(goal_set, "goal", eval);
  QuerySelection sel;
  std::vector<Query> collected;
  auto add = [&](const Candidate& s, const Candidate& g) {
    Query q;
    q.start = s.q;
    q.goal = g.q;
    q.start_in_box = s.q_box;
    q.goal_in_box = g.q_box;
    q.box_distance = s.distance + g.distance;
    q.order = static_cast<int>(collected.size());
    collected.push_back(std::move(q));
  };

  // The explicit lists: every entry evaluated, on the workers' threads when there are enough.
  std::size_t list_entries = 0;
  if (start_set.finite()) list_entries += start_set.configurations.size();
  if (goal_set.finite()) list_entries += goal_set.configurations.size();
  const std::size_t threads = workers == nullptr || workers->pool == nullptr || !workers->make_checker ||
                                      workers->pool->IsWorkerThread() || list_entries < kMinParallelEntries
                                  ? 1
                                  : std::min(workers->pool->size(), list_entries / (kMinParallelEntries / 2));
  if (threads < 2) {
    if (start_set.finite()) starts.EvaluateList(sel.num_attempts);
    if (goal_set.finite()) goals.EvaluateList(sel.num_attempts);
  } else {
    // Validated first, in list order, so that a bad entry is reported as on one thread.
    std::vector<const Eigen::VectorXd*> entries;
    entries.reserve(list_entries);
    for (const auto* set : {&start_set, &goal_set}) {
      if (!set->finite()) continue;
      for (const Eigen::VectorXd& q : set->configurations) {
        CandidateEvaluator::Require(q, checker.size(), set == &start_set ? "start_set" : "goal");
        entries.push_back(&q);
      }
    }
    std::vector<std::unique_ptr<GroupChecker>> extra;
    for (std::size_t t = 1; t < threads; ++t) extra.push_back(workers->make_checker());
    std::vector<Candidate> evaluated(entries.size());
    std::atomic<std::size_t> next{0};
    workers->pool->RunJob(threads, [&](std::size_t t) {
      CandidateEvaluator e(box, params, t == 0 ? checker : *extra[t - 1]);
      for (std::size_t k = next.fetch_add(1); k < entries.size(); k = next.fetch_add(1)) {
        evaluated[k] = e.EvaluateChecked(*entries[k]);
      }
    });
    for (const auto& c : extra) sel.worker_collision_checks += c->collision_checks();
    auto it = evaluated.begin();
    if (start_set.finite()) {
      const auto end = it + static_cast<std::ptrdiff_t>(start_set.configurations.size());
      starts.AdoptList(it, end, sel.num_attempts);
      it = end;
    }
    if (goal_set.finite()) goals.AdoptList(it, evaluated.end(), sel.num_attempts);
  }
  if (start_set.finite() && goal_set.finite()) {
    // Both finite: every valid pair, or N_c of them drawn without replacement.
    std::vector<std::pair<std::size_t, std::size_t>> pairs;
    for (std::size_t i = 0; i < starts.valid().size(); ++i) {
      for (std::size_t j = 0; j < goals.valid().size(); ++j) pairs.emplace_back(i, j);
    }
    if (pairs.size() > static_cast<std::size_t>(big_n)) {
      for (std::size_t i = 0; i < static_cast<std::size_t>(big_n); ++i) {
        std::swap(pairs[i], pairs[i + UniformIndex(rng, pairs.size() - i)]);
      }
      pairs.resize(static_cast<std::size_t>(big_n));
    }
    for (const auto& [i, j] : pairs) add(starts.valid()[i], goals.valid()[j]);
  }
  if (!(start_set.finite() && goal_set.finite())) {
    Candidate s, g;
    while (static_cast<int>(collected.size()) < big_n) {
      if (!starts.Next(rng, max_attempts, sel.num_attempts, stop, s)) break;
      if (!goals.Next(rng, max_attempts, sel.num_attempts, stop, g)) break;
      add(s, g);
    }
    sel.stopped = static_cast<int>(collected.size()) < big_n && stop.ShouldStop();
  }
  sel.start_set_empty = starts.exhausted_without_valid();
  sel.goal_set_empty = goals.exhausted_without_valid();
  sel.num_valid = static_cast<int>(collected.size());
  std::stable_sort(collected.begin(), collected.end(),
                   [](const Query& a, const Query& b) { return a.box_distance < b.box_distance; });
  if (collected.size() > static_cast<std::size_t>(n_c)) collected.resize(static_cast<std::size_t>(n_c));
  sel.queries = std::move(collected);
  return sel;
}

}  // namespace synergos::planning
