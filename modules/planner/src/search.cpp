// The search half of the STRIPS core (strips.h): relaxed-plan heuristics (h_max, h_add,
// h_FF from h_add best supporters) and weighted A* / GBFS with deferred evaluation.
#include "coco/planner/strips.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <string>
#include <unordered_map>
#include <vector>

#include "coco/core/util.h"

namespace coco::planner {
namespace {

// Relaxed-plan heuristics over a fixed task (precomputed adjacency).
class RelaxedHeuristic {
 public:
  RelaxedHeuristic(const GroundTask& t, Heuristic h) : t_(t), h_(h) {
    pre_of_.resize(t.num_facts());
    for (size_t a = 0; a < t.actions.size(); ++a) {
      for (int f : t.actions[a].pre) pre_of_[f].push_back(static_cast<int>(a));
      if (t.actions[a].pre.empty()) no_pre_.push_back(static_cast<int>(a));
    }
    cost_.resize(t.num_facts());
    sup_.resize(t.num_facts());
    unsat_.resize(t.actions.size());
    acc_.resize(t.actions.size());
    marked_.resize(t.actions.size());
    is_goal_.assign(t.num_facts(), 0);
    for (int g : t.goal) is_goal_[g] = 1;
  }

  // `bits(f)` tells whether fact f holds in the state.
  template <class Holds>
  double Eval(const Holds& holds) {
    if (h_ == Heuristic::kBlind) {
      for (int g : t_.goal)
        if (!holds(g)) return MinActionCost();
      return 0.0;
    }
    const bool use_max = (h_ == Heuristic::kHMax);
    std::fill(cost_.begin(), cost_.end(), kInfCost);
    std::fill(sup_.begin(), sup_.end(), -1);
    for (size_t a = 0; a < t_.actions.size(); ++a) {
      unsat_[a] = static_cast<int>(t_.actions[a].pre.size());
      acc_[a] = 0.0;
    }
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
    for (int f = 0; f < t_.num_facts(); ++f)
      if (holds(f)) {
        cost_[f] = 0.0;
        q.push({0.0, f});
      }
    for (int a : no_pre_) Fire(a, &q);
    size_t goals_left = t_.goal.size();
    std::vector<uint8_t>& popped = popped_;
    popped.assign(t_.num_facts(), 0);
    while (!q.empty() && goals_left > 0) {
      auto [c, f] = q.top();
      q.pop();
      if (popped[f] || c > cost_[f]) continue;
      popped[f] = 1;
      if (is_goal_[f]) goals_left -= CountGoal(f);
      for (int a : pre_of_[f]) {
        acc_[a] = use_max ? std::max(acc_[a], c) : acc_[a] + c;
        if (--unsat_[a] == 0) Fire(a, &q);
      }
    }
    double h = 0.0;
    for (int g : t_.goal) {
      if (!std::isfinite(cost_[g])) return kInfCost;
      h = use_max ? std::max(h, cost_[g]) : h + cost_[g];
    }
    if (h_ != Heuristic::kHff) return h;
    // FF: cost of the relaxed plan made of best supporters.
    std::fill(marked_.begin(), marked_.end(), 0);
    std::vector<int> stack(t_.goal.begin(), t_.goal.end());
    std::vector<uint8_t> visited(t_.num_facts(), 0);
    double ff = 0.0;
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      if (visited[f]) continue;
      visited[f] = 1;
      const int a = sup_[f];
      if (a < 0 || marked_[a]) continue;  // holds in the state (or already supported)
      marked_[a] = 1;
      ff += t_.actions[a].cost;
      for (int p : t_.actions[a].pre) stack.push_back(p);
    }
    return ff;
  }

 private:
  size_t CountGoal(int f) const {
    size_t n = 0;
    for (int g : t_.goal) n += (g == f);
    return n;
  }
  double MinActionCost() const {
    double m = kInfCost;
    for (const auto& a : t_.actions) m = std::min(m, a.cost);
    return std::isfinite(m) ? m : 0.0;
  }
  template <class Q>
  void Fire(int a, Q* q) {
    const double c = acc_[a] + t_.actions[a].cost;
    for (int g : t_.actions[a].add) {
      if (c < cost_[g]) {
        cost_[g] = c;
        sup_[g] = a;
        q->push({c, g});
      }
    }
  }

  const GroundTask& t_;
  Heuristic h_;
  std::vector<std::vector<int>> pre_of_;
  std::vector<int> no_pre_;
  std::vector<double> cost_;
  std::vector<int> sup_;
  std::vector<int> unsat_;
  std::vector<double> acc_;
  std::vector<uint8_t> marked_;
  std::vector<uint8_t> is_goal_;
  std::vector<uint8_t> popped_;
};

using State = std::vector<uint64_t>;

inline bool Bit(const State& s, int f) { return (s[f >> 6] >> (f & 63)) & 1u; }
inline void SetBit(State* s, int f, bool v) {
  if (v)
    (*s)[f >> 6] |= (1ull << (f & 63));
  else
    (*s)[f >> 6] &= ~(1ull << (f & 63));
}

std::string StateKey(const State& s) {
  return std::string(reinterpret_cast<const char*>(s.data()), s.size() * sizeof(uint64_t));
}

}  // namespace

double EvaluateHeuristic(const GroundTask& task, Heuristic h, const std::vector<int>& state) {
  RelaxedHeuristic rh(task, h);
  std::vector<uint8_t> in(task.num_facts(), 0);
  for (int f : state) in.at(f) = 1;
  return rh.Eval([&](int f) { return in[f] != 0; });
}

SearchResult Search(const GroundTask& task, const SearchOptions& options) {
  SearchResult res;
  if (task.goal_unreachable) return res;
  const size_t words = (task.num_facts() + 63) / 64 + 1;
  RelaxedHeuristic rh(task, options.heuristic);
  auto is_goal = [&](const State& s) {
    for (int g : task.goal)
      if (!Bit(s, g)) return false;
    return true;
  };
  struct Node {
    State state;
    int parent;
    int action;
    double g;
    double h;  // heuristic value, or the deferred estimate while !evaluated
    bool evaluated;
  };
  std::vector<Node> nodes;
  std::unordered_map<std::string, int> best;  // state -> node with the lowest g
  struct Entry {
    double f, h, g;
    int node;
    bool operator>(const Entry& o) const {
      if (f != o.f) return f > o.f;
      if (h != o.h) return h > o.h;
      return node > o.node;
    }
  };
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const bool greedy = options.weight < 0.0;
  auto priority = [&](double g, double h) { return greedy ? h : g + options.weight * h; };

  State s0(words, 0);
  for (int f : task.init) SetBit(&s0, f, true);
  const double h0 = rh.Eval([&](int f) { return Bit(s0, f); });
  if (!std::isfinite(h0)) return res;
  nodes.push_back({s0, -1, -1, 0.0, h0, true});
  best[StateKey(s0)] = 0;
  open.push({priority(0.0, h0), h0, 0.0, 0});
  while (!open.empty()) {
    const Entry e = open.top();
    open.pop();
    if (e.g > nodes[e.node].g) continue;  // stale entry
    if (!nodes[e.node].evaluated) {
      // Deferred evaluation: computed when the node first reaches the front; if its true h
      // raises its priority it goes back (so expansion order is that of eager search).
      const State& st = nodes[e.node].state;
      const double h = rh.Eval([&](int f) { return Bit(st, f); });
      ++res.generated;
      nodes[e.node].h = h;
      nodes[e.node].evaluated = true;
      if (!std::isfinite(h)) continue;
      const double f = priority(e.g, h);
      if (f > e.f + 1e-12) {
        open.push({f, h, e.g, e.node});
        continue;
      }
    }
    const Node cur = nodes[e.node];
    if (is_goal(cur.state)) {
      res.status = SearchStatus::kSolved;
      res.cost = cur.g;
      for (int n = e.node; nodes[n].parent >= 0; n = nodes[n].parent)
        res.plan.push_back(nodes[n].action);
      std::reverse(res.plan.begin(), res.plan.end());
      return res;
    }
    if (++res.expanded > options.max_expansions ||
        ((res.expanded & 15) == 0 && core::MonotonicSeconds() > options.deadline_s)) {
      res.status = SearchStatus::kTimeout;
      return res;
    }
    for (size_t a = 0; a < task.actions.size(); ++a) {
      const GroundAction& ga = task.actions[a];
      bool ok = true;
      for (int f : ga.pre)
        if (!Bit(cur.state, f)) {
          ok = false;
          break;
        }
      if (!ok) continue;
      for (int f : ga.neg)
        if (Bit(cur.state, f)) {
          ok = false;
          break;
        }
      if (!ok) continue;
      State next = cur.state;
      for (int f : ga.del) SetBit(&next, f, false);
      for (int f : ga.add) SetBit(&next, f, true);
      const double g = cur.g + ga.cost;
      std::string key = StateKey(next);
      auto it = best.find(key);
      if (it != best.end() && nodes[it->second].g <= g) continue;
      double h = 0.0;
      bool evaluated = !options.lazy;
      if (evaluated) {
        h = rh.Eval([&](int f) { return Bit(next, f); });
        ++res.generated;
        if (!std::isfinite(h)) continue;
      } else {
        h = std::max(0.0, cur.h - ga.cost);  // exact if h is consistent along this edge
      }
      const int id = static_cast<int>(nodes.size());
      nodes.push_back({std::move(next), e.node, static_cast<int>(a), g, h, evaluated});
      best[std::move(key)] = id;
      open.push({priority(g, h), h, g, id});
    }
  }
  return res;
}

}  // namespace coco::planner
