#include "coco/planner/task_export.h"

#include <cctype>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

namespace coco::planner {
namespace {

std::string AtomText(const Atom& a) {
  std::string s = "(" + a.pred;
  for (const auto& x : a.args) s += " " + x;
  s += ")";
  return a.negated ? "(not " + s + ")" : s;
}

std::string Params(const std::vector<TypedName>& ps) {
  std::string s;
  for (size_t i = 0; i < ps.size(); ++i) {
    if (i) s += " ";
    s += ps[i].name;
    if (ps[i].type != "object") s += " - " + ps[i].type;
  }
  return s;
}

std::string Vars(int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += " ?a" + std::to_string(i);
  return s;
}

int ParamIndex(const ActionSchema& a, const std::string& name) {
  for (size_t i = 0; i < a.params.size(); ++i)
    if (a.params[i].name == name) return static_cast<int>(i);
  return -1;
}

std::string Lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

int64_t ExportCost(double cost) {
  if (!std::isfinite(cost) || cost < 0.0)
    throw std::invalid_argument("cannot export the cost " + std::to_string(cost) +
                                " (must be finite and >= 0)");
  return static_cast<int64_t>(std::llround(cost * kExportCostScale));
}

std::string WriteDomain(const Domain& d) {
  std::ostringstream o;
  o << "; Written by coco_planner (modules/planner/src/task_export.cpp) from " << d.source
    << ".\n; Costs are integers: round(" << kExportCostScale << " x cost).\n";
  o << "(define (domain " << d.name << ")\n  (:requirements :strips";
  if (!d.type_parent.empty()) o << " :typing";
  o << " :negative-preconditions :action-costs)\n";
  if (!d.type_parent.empty()) {
    o << "  (:types";
    for (const auto& [t, parent] : d.type_parent) o << " " << t << " - " << parent;
    o << ")\n";
  }
  if (!d.constants.empty()) o << "  (:constants " << Params(d.constants) << ")\n";
  o << "  (:predicates";
  for (const auto& [p, arity] : d.predicates) o << "\n    (" << p << Vars(arity) << ")";
  o << ")\n  (:functions (total-cost) - number";
  for (const auto& [f, arity] : d.functions)
    if (f != "total-cost") o << "\n    (" << f << Vars(arity) << ") - number";
  o << ")\n";
  for (const auto& a : d.actions) {
    o << "  (:action " << a.name << "\n    :parameters (" << Params(a.params) << ")\n";
    o << "    :precondition (and";
    for (const auto& p : a.pre) o << " " << AtomText(p);
    o << ")\n    :effect (and";
    for (const auto& e : a.add) o << " " << AtomText(e);
    for (auto e : a.del) {
      e.negated = false;
      o << " (not " << AtomText(e) << ")";
    }
    for (const auto& t : a.cost) {
      o << " (increase (total-cost) ";
      if (t.is_number) {
        o << ExportCost(t.value);
      } else {
        o << "(" << t.function;
        for (const auto& x : t.args) o << " " << x;
        o << ")";
      }
      o << ")";
    }
    o << "))\n";
  }
  o << ")\n";
  return o.str();
}

std::string WritePlan(const std::vector<std::string>& steps, int64_t cost) {
  std::string s;
  for (const auto& st : steps) s += st + "\n";
  return s + "; cost = " + std::to_string(cost) + " (general cost)\n";
}

TaskExport ExportTask(const Domain& domain, const ObjectTable& objects,
                      const std::vector<Fact>& facts, const std::vector<Fact>& goal,
                      const CostFunction& cost, const std::vector<PlanStep>& plan,
                      const std::string& problem_name, bool with_optimistic) {
  TaskExport out;
  out.domain = WriteDomain(domain);
  // The objects the facts, the goal and the plan name, renumbered (optimistic ones only with
  // `with_optimistic`, named "opt-..." since '#' is no PDDL name).
  std::vector<uint8_t> used(objects.size(), 0);
  auto mark = [&](const std::vector<int>& args) {
    for (int a : args)
      if (a >= 0 && a < objects.size()) used[a] = 1;
  };
  for (const auto& f : facts) mark(f.args);
  for (const auto& f : goal) mark(f.args);
  for (const auto& st : plan) mark(st.args);
  ObjectTable real;
  std::vector<int> to_real(objects.size(), -1), to_orig;
  for (int i = 0; i < objects.size(); ++i) {
    if (!used[i] || (objects.optimistic(i) && !with_optimistic)) continue;
    std::string name = objects.name(i);
    if (objects.optimistic(i)) name = "opt-" + name.substr(name[0] == '#' ? 1 : 0);
    to_real[i] = real.Add(name, objects.type(i));
    to_orig.push_back(i);
  }
  auto remap = [&](const Fact& f) {
    Fact r{f.pred, {}};
    for (int a : f.args) {
      if (a < 0 || a >= objects.size() || to_real[a] < 0)
        throw std::invalid_argument("fact '" + f.pred + "' names an optimistic or unknown object");
      r.args.push_back(to_real[a]);
    }
    return r;
  };
  std::vector<Fact> init, goals;
  std::set<std::string> seen;
  for (const auto& f : facts) {
    Fact r = remap(f);
    std::string key = r.pred;
    for (int a : r.args) key += " " + std::to_string(a);
    if (seen.insert(key).second) init.push_back(std::move(r));
  }
  for (const auto& f : goal) goals.push_back(remap(f));
  // Price every reachable ground action: the cost terms it charges, by value.
  const CostFunction real_cost = [&](const std::string& fn, const std::vector<int>& args) {
    std::vector<int> orig;
    for (int a : args) orig.push_back(to_orig.at(a));
    return cost(fn, orig);
  };
  const GroundTask task = Ground(domain, real, init, goals, real_cost);
  out.num_actions = static_cast<int>(task.actions.size());
  std::map<std::string, int64_t> values;  // "(f a b)" -> units
  for (const auto& ga : task.actions) {
    const ActionSchema& a = domain.actions[ga.schema];
    for (const auto& t : a.cost) {
      if (t.is_number) continue;
      std::vector<int> args;
      std::string term = "(" + t.function;
      for (const auto& n : t.args) {
        const int p = ParamIndex(a, n);
        if (p < 0) throw std::invalid_argument("cost term of '" + a.name + "' names '" + n + "'");
        args.push_back(ga.args[p]);
        term += " " + real.name(ga.args[p]);
      }
      term += ")";
      if (values.count(term)) continue;
      const double v = real_cost(t.function, args);
      if (std::isfinite(v)) values[term] = ExportCost(v);
    }
  }
  std::ostringstream o;
  o << (with_optimistic ? "; Written by coco_planner: the task its search ran on (real and "
                          "optimistic objects;\n"
                          "; optimistic costs are the solver's estimates);"
                        : "; Written by coco_planner: the task after the streams (real objects and "
                          "facts only);")
    << "\n; costs are integers, round(" << kExportCostScale << " x cost).\n";
  o << "(define (problem " << problem_name << ")\n  (:domain " << domain.name << ")\n";
  o << "  (:objects";
  for (int i = 0; i < real.size(); ++i) {
    o << (i % 12 == 0 ? "\n    " : " ") << real.name(i);
    if (real.type(i) != "object") o << " - " << real.type(i);
  }
  o << ")\n  (:init";
  auto fact_text = [&](const Fact& f) {
    std::string s = "(" + f.pred;
    for (int a : f.args) s += " " + real.name(a);
    return s + ")";
  };
  for (const auto& f : init) o << "\n    " << fact_text(f);
  o << "\n    (= (total-cost) 0)";
  for (const auto& [term, v] : values) o << "\n    (= " << term << " " << v << ")";
  o << ")\n  (:goal (and";
  for (const auto& g : goals) o << " " << fact_text(g);
  o << "))\n  (:metric minimize (total-cost)))\n";
  out.problem = o.str();
  out.num_objects = real.size();
  out.num_facts = static_cast<int>(init.size());
  out.num_cost_values = static_cast<int>(values.size());
  for (const auto& st : plan) {
    std::string s = "(" + domain.actions.at(st.schema).name;
    for (int a : st.args) {
      if (a < 0 || a >= objects.size() || to_real[a] < 0)
        throw std::invalid_argument("plan step over an optimistic or unknown object");
      s += " " + real.name(to_real[a]);
    }
    out.plan.push_back(s + ")");
    out.plan_cost += ExportCost(st.cost);
  }
  return out;
}

PlanCheck CheckPlan(const Domain& domain, const Problem& problem, const std::string& plan_text,
                    const std::string& source) {
  PlanCheck res;
  std::unordered_set<std::string> objects;
  for (const auto& c : domain.constants) objects.insert(c.name);
  std::unordered_map<std::string, std::string> type_of;
  for (const auto& o : problem.objects) {
    objects.insert(o.name);
    type_of[o.name] = o.type;
  }
  for (const auto& c : domain.constants) type_of[c.name] = c.type;
  auto key = [](const std::string& pred, const std::vector<std::string>& args) {
    std::string k = pred;
    for (const auto& a : args) k += " " + a;
    return k;
  };
  std::unordered_set<std::string> state;
  for (const auto& a : problem.init) state.insert(key(a.pred, a.args));
  std::unordered_map<std::string, double> values;
  for (const auto& f : problem.functions) values[key(f.function, f.args)] = f.value;

  std::istringstream in(plan_text);
  std::string line;
  int lineno = 0;
  auto fail = [&](const std::string& why) {
    res.valid = false;
    res.reason =
        "step " + std::to_string(res.steps) + " (line " + std::to_string(lineno) + "): " + why;
    return res;
  };
  while (std::getline(in, line)) {
    ++lineno;
    const size_t semi = line.find(';');
    if (semi != std::string::npos) line.resize(semi);
    const size_t b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos) continue;
    const size_t e = line.find_last_not_of(" \t\r");
    const std::string text = Lower(line.substr(b, e - b + 1));
    if (text.front() != '(' || text.back() != ')')
      throw PddlError(source + ":" + std::to_string(lineno) +
                      ": expected a step '(action arg ...)', got '" + text + "'");
    std::istringstream ts(text.substr(1, text.size() - 2));
    std::string name, tok;
    ts >> name;
    std::vector<std::string> args;
    while (ts >> tok) args.push_back(tok);
    if (name.empty())
      throw PddlError(source + ":" + std::to_string(lineno) +
                      ": expected an action name, got '()'");
    ++res.steps;
    const ActionSchema* a = nullptr;
    for (const auto& s : domain.actions)
      if (s.name == name) a = &s;
    if (!a) return fail("no action '" + name + "' in domain '" + domain.name + "'");
    if (args.size() != a->params.size())
      return fail("'" + name + "' takes " + std::to_string(a->params.size()) + " arguments, got " +
                  std::to_string(args.size()));
    std::unordered_map<std::string, std::string> bind;
    for (size_t i = 0; i < args.size(); ++i) {
      if (!objects.count(args[i])) return fail("no object '" + args[i] + "'");
      if (!domain.IsSubtype(type_of[args[i]], a->params[i].type))
        return fail("'" + args[i] + "' is not a " + a->params[i].type);
      bind[a->params[i].name] = args[i];
    }
    auto ground = [&](const Atom& at) {
      std::vector<std::string> g;
      for (const auto& x : at.args) g.push_back(bind.count(x) ? bind[x] : x);
      return key(at.pred, g);
    };
    for (const auto& p : a->pre) {
      const bool holds = state.count(ground(p)) != 0;
      if (holds == p.negated)
        return fail(std::string("precondition ") + (p.negated ? "(not (" : "(") + ground(p) +
                    (p.negated ? "))" : ")") + " does not hold");
    }
    for (const auto& t : a->cost) {
      if (t.is_number) {
        res.cost += t.value;
        continue;
      }
      std::vector<std::string> g;
      for (const auto& x : t.args) g.push_back(bind.count(x) ? bind[x] : x);
      auto it = values.find(key(t.function, g));
      if (it == values.end()) return fail("cost (" + key(t.function, g) + ") is undefined");
      res.cost += it->second;
    }
    for (const auto& d : a->del) state.erase(ground(d));
    for (const auto& ad : a->add) state.insert(ground(ad));
  }
  for (const auto& g : problem.goal)
    if (!state.count(key(g.pred, g.args))) {
      res.valid = false;
      res.reason = "goal (" + key(g.pred, g.args) + ") does not hold after the plan";
      return res;
    }
  res.valid = true;
  return res;
}

}  // namespace coco::planner
