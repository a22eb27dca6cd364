#include "coco/planner/pddl.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>

#include "pddl_reader.h"

namespace coco::planner {
namespace {

using pddl_detail::Describe;
using pddl_detail::Interp;
using pddl_detail::Node;
using pddl_detail::Reader;

std::set<std::string> Scope(const std::vector<TypedName>& a, const std::vector<TypedName>& b = {}) {
  std::set<std::string> s;
  for (const auto& p : a) s.insert(p.name);
  for (const auto& p : b) s.insert(p.name);
  return s;
}

std::set<std::string> ConstantNames(const Domain& d) {
  std::set<std::string> s;
  for (const auto& c : d.constants) s.insert(c.name);
  return s;
}

const Node& SectionKey(const Interp& in, const Node& sec, const std::string& expected) {
  in.List(sec, expected);
  if (sec.kids.empty()) in.FailGot(sec, expected, "'()'");
  if (sec.kids[0].is_list || sec.kids[0].text[0] != ':') in.Fail(sec.kids[0], expected);
  return sec.kids[0];
}

void ParseAction(const Interp& in, const Node& sec, Domain* d) {
  ActionSchema a;
  a.name = in.Symbol(in.Kid(sec, 1, "an action name"), "an action name");
  for (const auto& other : d->actions)
    if (other.name == a.name) in.Fail(sec.kids[1], "a new action name");
  const std::set<std::string> constants = ConstantNames(*d);
  std::set<std::string> scope;
  bool have_params = false;
  for (size_t k = 2; k < sec.kids.size(); k += 2) {
    const Node& key = sec.kids[k];
    const std::string kw = in.Symbol(key, "':parameters', ':precondition' or ':effect'");
    const Node& val = in.Kid(sec, k + 1, "a value for " + Reader::Quote(key.raw));
    if (kw == ":parameters" || kw == ":param") {
      in.List(val, "a parameter list '(?x ...)'");
      a.params = in.TypedList(val, 0, true, d);
      scope = Scope(a.params);
      have_params = true;
    } else if (kw == ":precondition" || kw == ":pre") {
      a.pre = in.Conjunction(val, d, &scope, true, &constants);
    } else if (kw == ":effect" || kw == ":eff") {
      in.List(val, "'(and ...)' or an atom");
      std::vector<const Node*> items;
      if (!val.kids.empty() && !val.kids[0].is_list && val.kids[0].text == "and") {
        for (size_t j = 1; j < val.kids.size(); ++j) items.push_back(&val.kids[j]);
      } else if (!val.kids.empty()) {
        items.push_back(&val);
      }
      for (const Node* e : items) {
        if (e->is_list && !e->kids.empty() && !e->kids[0].is_list &&
            e->kids[0].text == "increase") {
          if (e->kids.size() != 3)
            in.FailGot(*e, "'(increase (total-cost) <number or function term>)'",
                       std::to_string(e->kids.size() - 1) + " arguments");
          const Node& tc = e->kids[1];
          if (!tc.is_list || tc.kids.size() != 1 || tc.kids[0].is_list ||
              tc.kids[0].text != "total-cost")
            in.Fail(tc, "'(total-cost)'");
          const Node& v = e->kids[2];
          CostTerm c;
          if (v.is_list) {
            if (v.kids.empty()) in.FailGot(v, "a function term", "'()'");
            c.is_number = false;
            c.function = in.Symbol(v.kids[0], "a function name");
            auto it = d->functions.find(c.function);
            if (it == d->functions.end()) in.Fail(v.kids[0], "a declared function");
            if (static_cast<int>(v.kids.size()) - 1 != it->second)
              in.FailGot(v, std::to_string(it->second) + " argument(s) for '" + c.function + "'",
                         std::to_string(v.kids.size() - 1));
            for (size_t j = 1; j < v.kids.size(); ++j) {
              const std::string& s = in.Symbol(v.kids[j], "a variable or constant");
              if (s[0] == '?' ? !scope.count(s) : !constants.count(s))
                in.Fail(v.kids[j], s[0] == '?' ? "a declared parameter" : "a declared constant");
              c.args.push_back(s);
            }
          } else {
            c.value = in.Number(v);
            if (c.value < 0) in.Fail(v, "a non-negative cost");
          }
          a.cost.push_back(c);
          continue;
        }
        Atom at = in.ParseAtom(*e, d, &scope, true, &constants);
        (at.negated ? a.del : a.add).push_back(at);
      }
    } else {
      in.Fail(key, "':parameters', ':precondition' or ':effect'");
    }
  }
  if (!have_params) in.FailGot(sec, "':parameters' in action '" + a.name + "'", "none");
  d->actions.push_back(std::move(a));
}

}  // namespace

bool Domain::IsSubtype(const std::string& type, const std::string& super) const {
  if (super == "object") return true;
  std::string t = type;
  for (int guard = 0; guard < 64; ++guard) {
    if (t == super) return true;
    auto it = type_parent.find(t);
    if (it == type_parent.end()) return false;
    t = it->second;
  }
  return false;
}

const StreamDecl* StreamSet::Find(const std::string& n) const {
  for (const auto& s : streams)
    if (s.name == n) return &s;
  return nullptr;
}

Domain ParseDomain(const std::string& text, const std::string& source) {
  Reader r(text, source);
  Interp in(&r);
  const Node top = r.ParseTop();
  Domain d;
  d.source = source;
  d.name = in.Header(top, "domain");
  d.functions["total-cost"] = 0;
  for (size_t k = 2; k < top.kids.size(); ++k) {
    const Node& sec = top.kids[k];
    const std::string expected =
        "one of ':requirements', ':types', ':constants', ':predicates', ':functions', "
        "':action'";
    const std::string& kw = SectionKey(in, sec, expected).text;
    if (kw == ":requirements") {
      static const std::set<std::string> kSupported = {":strips", ":typing",
                                                       ":negative-preconditions", ":action-costs"};
      for (size_t j = 1; j < sec.kids.size(); ++j) {
        const std::string& req = in.Symbol(sec.kids[j], "a requirement");
        if (!kSupported.count(req))
          in.Fail(sec.kids[j],
                  "one of ':strips', ':typing', ':negative-preconditions', ':action-costs'");
        d.requirements.push_back(req);
      }
    } else if (kw == ":types") {
      // A supertype named only after '-' is declared implicitly (as a subtype of object).
      for (const auto& t : in.TypedList(sec, 1, false, nullptr)) d.type_parent[t.name] = t.type;
      std::vector<std::string> implicit;
      for (const auto& [t, parent] : d.type_parent)
        if (parent != "object" && !d.type_parent.count(parent)) implicit.push_back(parent);
      for (const auto& t : implicit) d.type_parent[t] = "object";
    } else if (kw == ":constants") {
      d.constants = in.TypedList(sec, 1, false, &d);
    } else if (kw == ":predicates") {
      for (size_t j = 1; j < sec.kids.size(); ++j) {
        const Node& p = in.List(sec.kids[j], "a predicate '(<name> ?x ...)'");
        const std::string& name = in.Symbol(in.Kid(p, 0, "a predicate name"), "a predicate name");
        if (d.predicates.count(name)) in.Fail(p.kids[0], "a new predicate name");
        d.predicates[name] = static_cast<int>(in.TypedList(p, 1, true, &d).size());
      }
    } else if (kw == ":functions") {
      for (size_t j = 1; j < sec.kids.size(); ++j) {
        const Node& f = sec.kids[j];
        if (!f.is_list && f.text == "-") {  // "- number" after a function
          in.Kid(sec, j + 1, "a function type");
          ++j;
          continue;
        }
        in.List(f, "a function '(<name> ?x ...)'");
        const std::string& name = in.Symbol(in.Kid(f, 0, "a function name"), "a function name");
        d.functions[name] = static_cast<int>(in.TypedList(f, 1, true, &d).size());
      }
    } else if (kw == ":action") {
      ParseAction(in, sec, &d);
    } else {
      in.Fail(sec.kids[0], expected);
    }
  }
  return d;
}

StreamSet ParseStreams(const std::string& text, const std::string& source, const Domain* domain) {
  Reader r(text, source);
  Interp in(&r);
  const Node top = r.ParseTop();
  StreamSet set;
  set.name = in.Header(top, "stream");
  for (size_t k = 2; k < top.kids.size(); ++k) {
    const Node& sec = top.kids[k];
    const std::string& kw = SectionKey(in, sec, "':stream'").text;
    if (kw != ":stream") in.Fail(sec.kids[0], "':stream'");
    StreamDecl s;
    s.name = in.Symbol(in.Kid(sec, 1, "a stream name"), "a stream name");
    if (set.Find(s.name)) in.Fail(sec.kids[1], "a new stream name");
    bool have_in = false, have_out = false, have_cert = false;
    for (size_t j = 2; j < sec.kids.size(); j += 2) {
      const Node& key = sec.kids[j];
      const std::string expected = "':inputs', ':domain', ':outputs' or ':certified'";
      const std::string kw2 = in.Symbol(key, expected);
      const Node& val = in.Kid(sec, j + 1, "a value for " + Reader::Quote(key.raw));
      if (kw2 == ":inputs" || kw2 == ":inp") {
        in.List(val, "a variable list '(?x ...)'");
        s.inputs = in.TypedList(val, 0, true, domain);
        have_in = true;
      } else if (kw2 == ":outputs" || kw2 == ":out") {
        in.List(val, "a variable list '(?x ...)'");
        s.outputs = in.TypedList(val, 0, true, domain);
        for (const auto& o : s.outputs)
          for (const auto& i : s.inputs)
            if (o.name == i.name)
              in.FailGot(val, "outputs distinct from inputs", "'" + o.name + "'");
        have_out = true;
      } else if (kw2 == ":domain" || kw2 == ":dom") {
        const auto scope = Scope(s.inputs);
        s.domain = in.Conjunction(val, domain, &scope, false);
      } else if (kw2 == ":certified" || kw2 == ":cert") {
        const auto scope = Scope(s.inputs, s.outputs);
        s.certified = in.Conjunction(val, domain, &scope, false);
        have_cert = true;
      } else {
        in.Fail(key, expected);
      }
    }
    if (!have_in) in.FailGot(sec, "':inputs' in stream '" + s.name + "'", "none");
    if (!have_out) in.FailGot(sec, "':outputs' in stream '" + s.name + "'", "none");
    if (!have_cert) in.FailGot(sec, "':certified' in stream '" + s.name + "'", "none");
    set.streams.push_back(std::move(s));
  }
  return set;
}

Problem ParseProblem(const std::string& text, const std::string& source, const Domain& d) {
  Reader r(text, source);
  Interp in(&r);
  const Node top = r.ParseTop();
  Problem p;
  p.name = in.Header(top, "problem");
  std::set<std::string> objects = ConstantNames(d);
  for (size_t k = 2; k < top.kids.size(); ++k) {
    const Node& sec = top.kids[k];
    const std::string expected = "one of ':domain', ':objects', ':init', ':goal', ':metric'";
    const std::string& kw = SectionKey(in, sec, expected).text;
    if (kw == ":domain") {
      const Node& n = in.Kid(sec, 1, "a domain name");
      p.domain_name = in.Symbol(n, "a domain name");
      if (p.domain_name != d.name) in.Fail(n, "domain '" + d.name + "'");
    } else if (kw == ":objects") {
      p.objects = in.TypedList(sec, 1, false, &d);
      for (const auto& o : p.objects) objects.insert(o.name);
    } else if (kw == ":init") {
      for (size_t j = 1; j < sec.kids.size(); ++j) {
        const Node& n = sec.kids[j];
        if (n.is_list && !n.kids.empty() && !n.kids[0].is_list && n.kids[0].text == "=") {
          if (n.kids.size() != 3)
            in.FailGot(n, "'(= (<function> ...) <number>)'",
                       std::to_string(n.kids.size() - 1) + " arguments");
          const Node& f = in.List(n.kids[1], "a function term '(<function> ...)'");
          FunctionValue fv;
          fv.function = in.Symbol(in.Kid(f, 0, "a function name"), "a function name");
          auto it = d.functions.find(fv.function);
          if (it == d.functions.end()) in.Fail(f.kids[0], "a declared function");
          if (static_cast<int>(f.kids.size()) - 1 != it->second)
            in.FailGot(f, std::to_string(it->second) + " argument(s) for '" + fv.function + "'",
                       std::to_string(f.kids.size() - 1));
          for (size_t a = 1; a < f.kids.size(); ++a) {
            const std::string& s = in.Symbol(f.kids[a], "an object name");
            if (!objects.count(s)) in.Fail(f.kids[a], "a declared object or constant");
            fv.args.push_back(s);
          }
          fv.value = in.Number(n.kids[2]);
          p.functions.push_back(fv);
          continue;
        }
        p.init.push_back(in.ParseAtom(n, &d, nullptr, false, &objects));
      }
    } else if (kw == ":goal") {
      p.goal = in.Conjunction(in.Kid(sec, 1, "a goal"), &d, nullptr, false, &objects);
    } else if (kw == ":metric") {
      const Node& m = in.Kid(sec, 1, "'minimize'");
      if (in.Symbol(m, "'minimize'") != "minimize") in.Fail(m, "'minimize'");
      const Node& f = in.Kid(sec, 2, "'(total-cost)'");
      if (!f.is_list || f.kids.size() != 1 || f.kids[0].is_list || f.kids[0].text != "total-cost")
        in.Fail(f, "'(total-cost)'");
      p.minimize_total_cost = true;
    } else {
      in.Fail(sec.kids[0], expected);
    }
  }
  return p;
}

namespace {
std::string ReadOrThrow(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw PddlError(path + ": cannot open file");
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
}  // namespace

Domain LoadDomain(const std::string& path) { return ParseDomain(ReadOrThrow(path), path); }
StreamSet LoadStreams(const std::string& path, const Domain* domain) {
  return ParseStreams(ReadOrThrow(path), path, domain);
}
Problem LoadProblem(const std::string& path, const Domain& domain) {
  return ParseProblem(ReadOrThrow(path), path, domain);
}

}  // namespace coco::planner
