#include "coco/planner/strips.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <stdexcept>
#include <unordered_set>

#include "coco/core/util.h"

namespace coco::planner {

int ObjectTable::Add(const std::string& name, const std::string& type, bool optimistic) {
  if (index_.count(name)) throw std::invalid_argument("duplicate object '" + name + "'");
  const int id = size();
  names_.push_back(name);
  types_.push_back(type);
  optimistic_.push_back(optimistic ? 1 : 0);
  index_[name] = id;
  return id;
}

int ObjectTable::Find(const std::string& name) const {
  auto it = index_.find(name);
  return it == index_.end() ? -1 : it->second;
}

const char* ToString(Heuristic h) {
  switch (h) {
    case Heuristic::kBlind:
      return "blind";
    case Heuristic::kHMax:
      return "hmax";
    case Heuristic::kHAdd:
      return "hadd";
    case Heuristic::kHff:
      return "hff";
  }
  return "?";
}

const char* ToString(SearchStatus s) {
  switch (s) {
    case SearchStatus::kSolved:
      return "solved";
    case SearchStatus::kNoPlan:
      return "no plan";
    case SearchStatus::kTimeout:
      return "timeout";
  }
  return "?";
}

std::string GroundTask::FactName(int f, const ObjectTable& objects) const {
  const auto& t = facts.at(f);
  std::string s = "(" + predicates.at(t[0]);
  for (size_t i = 1; i < t.size(); ++i) s += " " + objects.name(t[i]);
  return s + ")";
}

std::string GroundTask::ActionName(int a, const Domain& d, const ObjectTable& objects) const {
  const auto& ga = actions.at(a);
  std::string s = "(" + d.actions.at(ga.schema).name;
  for (int o : ga.args) s += " " + objects.name(o);
  return s + ")";
}

namespace {

struct VecHash {
  size_t operator()(const std::vector<int>& v) const {
    uint64_t h = 1469598103934665603ull;
    for (int x : v) {
      h ^= static_cast<uint64_t>(static_cast<uint32_t>(x));
      h *= 1099511628211ull;
    }
    return static_cast<size_t>(h);
  }
};

// Atom compiled against the predicate and object tables. ref >= 0: parameter index;
// ref < 0: constant object -(ref + 1).
struct CAtom {
  int pred = 0;
  std::vector<int> refs;
};

struct CSchema {
  std::vector<std::vector<uint8_t>> allowed;  // per parameter: object id -> type ok
  std::vector<CAtom> pos, neg, add, del;
  std::vector<CostTerm> cost;
  std::vector<std::vector<int>> cost_refs;
};

class Grounder {
 public:
  Grounder(const Domain& d, const ObjectTable& objects, const CostFunction& cost)
      : d_(d), objects_(objects), cost_(cost) {
    for (const auto& [name, arity] : d.predicates) {
      pred_index_[name] = static_cast<int>(pred_names_.size());
      pred_names_.push_back(name);
      arity_.push_back(arity);
    }
    fluent_.assign(pred_names_.size(), 0);
    for (const auto& a : d.actions) {
      for (const auto& e : a.add) fluent_[Pred(e.pred)] = 1;
      for (const auto& e : a.del) fluent_[Pred(e.pred)] = 1;
    }
    by_pred_.resize(pred_names_.size());
    by_arg_.resize(pred_names_.size());
    for (size_t p = 0; p < pred_names_.size(); ++p) {
      by_arg_[p].resize(arity_[p]);
      for (auto& v : by_arg_[p]) v.resize(objects.size());
    }
    for (const auto& a : d.actions) schemas_.push_back(Compile(a));
  }

  int Pred(const std::string& name) const {
    auto it = pred_index_.find(name);
    if (it == pred_index_.end())
      throw std::invalid_argument("fact with undeclared predicate '" + name + "'");
    return it->second;
  }

  std::vector<int> Key(const Fact& f) const {
    std::vector<int> k{Pred(f.pred)};
    if (static_cast<int>(f.args.size()) != arity_[k[0]])
      throw std::invalid_argument("fact '" + f.pred + "' has " + std::to_string(f.args.size()) +
                                  " arguments, expected " + std::to_string(arity_[k[0]]));
    for (int a : f.args) {
      if (a < 0 || a >= objects_.size())
        throw std::invalid_argument("fact '" + f.pred + "' names an unknown object id");
      k.push_back(a);
    }
    return k;
  }

  int Intern(const std::vector<int>& key) {
    auto it = fact_id_.find(key);
    if (it != fact_id_.end()) return it->second;
    const int id = static_cast<int>(facts_.size());
    facts_.push_back(key);
    fact_id_.emplace(key, id);
    by_pred_[key[0]].push_back(id);
    for (size_t i = 1; i < key.size(); ++i) by_arg_[key[0]][i - 1][key[i]].push_back(id);
    return id;
  }
  int Lookup(const std::vector<int>& key) const {
    auto it = fact_id_.find(key);
    return it == fact_id_.end() ? -1 : it->second;
  }

  GroundTask Run(const std::vector<Fact>& init, const std::vector<Fact>& goal) {
    for (const auto& f : init) Intern(Key(f));
    const size_t num_init = facts_.size();
    for (;;) {
      pending_.clear();
      for (size_t s = 0; s < schemas_.size(); ++s) {
        const CSchema& cs = schemas_[s];
        std::vector<int> bind(cs.allowed.size(), -1);
        std::vector<uint8_t> done(cs.pos.size(), 0);
        Enumerate(static_cast<int>(s), &bind, &done, 0);
      }
      if (pending_.empty()) break;
      for (const auto& k : pending_) Intern(k);
    }

    GroundTask task;
    task.predicates = pred_names_;
    std::vector<int> fluent_id(facts_.size(), -1);
    for (size_t f = 0; f < facts_.size(); ++f) {
      if (!fluent_[facts_[f][0]]) continue;
      fluent_id[f] = static_cast<int>(task.facts.size());
      task.facts.push_back(facts_[f]);
    }
    for (size_t f = 0; f < num_init; ++f)
      if (fluent_id[f] >= 0) task.init.push_back(fluent_id[f]);
    std::sort(task.init.begin(), task.init.end());
    for (const auto& g : goal) {
      const std::vector<int> key = Key(g);
      const int id = Lookup(key);
      if (!fluent_[key[0]]) {
        if (id < 0 || static_cast<size_t>(id) >= num_init) task.goal_unreachable = true;
      } else if (id < 0) {
        task.goal_unreachable = true;
      } else {
        task.goal.push_back(fluent_id[id]);
      }
    }
    for (const auto& ra : raw_actions_) {
      const CSchema& cs = schemas_[ra.schema];
      GroundAction ga;
      ga.schema = ra.schema;
      ga.args = ra.args;
      ga.cost = ra.cost;
      for (const auto& a : cs.pos)
        if (fluent_[a.pred]) ga.pre.push_back(fluent_id[Lookup(Instantiate(a, ra.args))]);
      for (const auto& a : cs.neg) {
        if (!fluent_[a.pred]) continue;
        const int id = Lookup(Instantiate(a, ra.args));
        if (id >= 0) ga.neg.push_back(fluent_id[id]);  // never reachable: always satisfied
      }
      for (const auto& a : cs.add) ga.add.push_back(fluent_id[Lookup(Instantiate(a, ra.args))]);
      for (const auto& a : cs.del) {
        const int id = Lookup(Instantiate(a, ra.args));
        if (id >= 0) ga.del.push_back(fluent_id[id]);
      }
      task.actions.push_back(std::move(ga));
    }
    return task;
  }

 private:
  struct RawAction {
    int schema;
    std::vector<int> args;
    double cost;
  };

  std::vector<int> CompileRefs(const std::vector<std::string>& args,
                               const std::vector<TypedName>& params) const {
    std::vector<int> refs;
    for (const auto& a : args) {
      int ref = 0;
      bool found = false;
      for (size_t i = 0; i < params.size(); ++i)
        if (params[i].name == a) {
          ref = static_cast<int>(i);
          found = true;
        }
      if (!found) {
        const int o = objects_.Find(a);
        if (o < 0) throw std::invalid_argument("constant '" + a + "' is not an object");
        ref = -(o + 1);
      }
      refs.push_back(ref);
    }
    return refs;
  }

  CSchema Compile(const ActionSchema& a) {
    CSchema cs;
    for (const auto& p : a.params) {
      std::vector<uint8_t> ok(objects_.size(), 0);
      for (int o = 0; o < objects_.size(); ++o) ok[o] = d_.IsSubtype(objects_.type(o), p.type);
      cs.allowed.push_back(std::move(ok));
    }
    auto compile = [&](const Atom& at) {
      return CAtom{Pred(at.pred), CompileRefs(at.args, a.params)};
    };
    for (const auto& at : a.pre) (at.negated ? cs.neg : cs.pos).push_back(compile(at));
    for (const auto& at : a.add) cs.add.push_back(compile(at));
    for (const auto& at : a.del) cs.del.push_back(compile(at));
    cs.cost = a.cost;
    for (const auto& c : a.cost) cs.cost_refs.push_back(CompileRefs(c.args, a.params));
    return cs;
  }

  static int Resolve(int ref, const std::vector<int>& bind) {
    return ref >= 0 ? bind[ref] : -(ref + 1);
  }

  std::vector<int> Instantiate(const CAtom& a, const std::vector<int>& bind) const {
    std::vector<int> k{a.pred};
    for (int r : a.refs) k.push_back(Resolve(r, bind));
    return k;
  }

  // Candidate facts for atom `a` under the current binding: the smallest index list.
  const std::vector<int>& Candidates(const CAtom& a, const std::vector<int>& bind) const {
    const std::vector<int>* best = &by_pred_[a.pred];
    for (size_t i = 0; i < a.refs.size(); ++i) {
      const int o = Resolve(a.refs[i], bind);
      if (o < 0) continue;
      const auto& l = by_arg_[a.pred][i][o];
      if (l.size() < best->size()) best = &l;
    }
    return *best;
  }

  void Enumerate(int s, std::vector<int>* bind, std::vector<uint8_t>* done, size_t depth) {
    const CSchema& cs = schemas_[s];
    if (depth == cs.pos.size()) {
      BindRest(s, bind, 0);
      return;
    }
    // Most constrained positive precondition next.
    int pick = -1;
    size_t best = 0;
    for (size_t i = 0; i < cs.pos.size(); ++i) {
      if ((*done)[i]) continue;
      const size_t n = Candidates(cs.pos[i], *bind).size();
      if (pick < 0 || n < best) {
        pick = static_cast<int>(i);
        best = n;
      }
    }
    if (best == 0) return;
    const CAtom& a = cs.pos[pick];
    (*done)[pick] = 1;
    const std::vector<int>& cands = Candidates(a, *bind);
    std::vector<int> newly;
    for (int f : cands) {
      const auto& key = facts_[f];
      newly.clear();
      bool ok = true;
      for (size_t i = 0; i < a.refs.size() && ok; ++i) {
        const int r = a.refs[i];
        const int o = key[i + 1];
        if (r < 0) {
          ok = (-(r + 1) == o);
        } else if ((*bind)[r] >= 0) {
          ok = ((*bind)[r] == o);
        } else if (!cs.allowed[r][o]) {
          ok = false;
        } else {
          (*bind)[r] = o;
          newly.push_back(r);
        }
      }
      if (ok) Enumerate(s, bind, done, depth + 1);
      for (int r : newly) (*bind)[r] = -1;
    }
    (*done)[pick] = 0;
  }

  void BindRest(int s, std::vector<int>* bind, size_t from) {
    const CSchema& cs = schemas_[s];
    for (size_t p = from; p < bind->size(); ++p) {
      if ((*bind)[p] >= 0) continue;
      for (int o = 0; o < objects_.size(); ++o) {
        if (!cs.allowed[p][o]) continue;
        (*bind)[p] = o;
        BindRest(s, bind, p + 1);
      }
      (*bind)[p] = -1;
      return;
    }
    Emit(s, *bind);
  }

  void Emit(int s, const std::vector<int>& bind) {
    const CSchema& cs = schemas_[s];
    std::vector<int> key{s};
    key.insert(key.end(), bind.begin(), bind.end());
    if (!seen_actions_.insert(key).second) return;
    for (const auto& a : cs.neg)
      if (!fluent_[a.pred] && Lookup(Instantiate(a, bind)) >= 0) return;
    double cost = 0.0;
    for (size_t i = 0; i < cs.cost.size(); ++i) {
      const CostTerm& c = cs.cost[i];
      if (c.is_number) {
        cost += c.value;
        continue;
      }
      std::vector<int> args;
      for (int r : cs.cost_refs[i]) args.push_back(Resolve(r, bind));
      const double v = cost_ ? cost_(c.function, args) : kInfCost;
      if (!(v >= 0.0))
        throw std::invalid_argument("cost of '" + c.function + "' is negative or NaN");
      cost += v;
    }
    if (!std::isfinite(cost)) return;
    raw_actions_.push_back({s, bind, cost});
    for (const auto& a : cs.add) {
      std::vector<int> k = Instantiate(a, bind);
      if (Lookup(k) < 0) pending_.push_back(std::move(k));
    }
  }

  const Domain& d_;
  const ObjectTable& objects_;
  const CostFunction& cost_;
  std::unordered_map<std::string, int> pred_index_;
  std::vector<std::string> pred_names_;
  std::vector<int> arity_;
  std::vector<uint8_t> fluent_;
  std::vector<CSchema> schemas_;
  std::vector<std::vector<int>> facts_;
  std::unordered_map<std::vector<int>, int, VecHash> fact_id_;
  std::vector<std::vector<int>> by_pred_;
  std::vector<std::vector<std::vector<std::vector<int>>>> by_arg_;  // pred, pos, obj -> facts
  std::unordered_set<std::vector<int>, VecHash> seen_actions_;
  std::vector<RawAction> raw_actions_;
  std::vector<std::vector<int>> pending_;
};

}  // namespace

GroundTask Ground(const Domain& domain, const ObjectTable& objects, const std::vector<Fact>& init,
                  const std::vector<Fact>& goal, const CostFunction& cost) {
  Grounder g(domain, objects, cost);
  return g.Run(init, goal);
}

ClassicalResult GroundClassical(const Domain& domain, const Problem& problem) {
  ClassicalResult r;
  for (const auto& c : domain.constants) r.objects.Add(c.name, c.type);
  for (const auto& o : problem.objects) r.objects.Add(o.name, o.type);
  auto to_fact = [&](const Atom& a) {
    Fact f{a.pred, {}};
    for (const auto& s : a.args) f.args.push_back(r.objects.Find(s));
    return f;
  };
  std::vector<Fact> init, goal;
  for (const auto& a : problem.init) init.push_back(to_fact(a));
  for (const auto& a : problem.goal) goal.push_back(to_fact(a));
  std::unordered_map<std::string, double> values;
  auto fkey = [&](const std::string& fn, const std::vector<int>& args) {
    std::string k = fn;
    for (int a : args) k += " " + r.objects.name(a);
    return k;
  };
  for (const auto& fv : problem.functions) {
    std::vector<int> args;
    for (const auto& s : fv.args) args.push_back(r.objects.Find(s));
    values[fkey(fv.function, args)] = fv.value;
  }
  // Undefined function values make the action inapplicable (PDDL semantics).
  CostFunction cost = [&](const std::string& fn, const std::vector<int>& args) {
    auto it = values.find(fkey(fn, args));
    return it == values.end() ? kInfCost : it->second;
  };
  r.task = Ground(domain, r.objects, init, goal, cost);
  return r;
}

ClassicalResult SolveClassical(const Domain& domain, const Problem& problem,
                               const SearchOptions& options) {
  ClassicalResult r = GroundClassical(domain, problem);
  r.search = Search(r.task, options);
  for (int a : r.search.plan) r.plan.push_back(r.task.ActionName(a, domain, r.objects));
  return r;
}

}  // namespace coco::planner
