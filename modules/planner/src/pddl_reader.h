// The S-expression reader under the PDDL parsers (pddl.cpp): nodes with their file positions,
// and the checks that turn a wrong node into "file:line:col: expected X, got Y".
// Internal to coco_planner.
#pragma once

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <string>
#include <vector>

#include "coco/planner/pddl.h"

namespace coco::planner::pddl_detail {

// S-expression node with the position of its first character.
struct Node {
  bool is_list = false;
  std::string text;  // lower-cased symbol (atoms)
  std::string raw;   // as written (for messages)
  std::vector<Node> kids;
  int line = 0, col = 0;
};

class Reader {
 public:
  Reader(const std::string& text, std::string source) : t_(text), source_(std::move(source)) {}

  Node ParseTop() {
    Skip();
    if (i_ >= t_.size()) Fail(line_, col_, "'('", "end of file");
    if (t_[i_] != '(') Fail(line_, col_, "'('", Quote(PeekSymbol()));
    Node n = ParseNode();
    Skip();
    if (i_ < t_.size()) Fail(line_, col_, "end of file", Quote(PeekSymbol()));
    return n;
  }

  [[noreturn]] void Fail(int line, int col, const std::string& expected,
                         const std::string& got) const {
    throw PddlError(source_ + ":" + std::to_string(line) + ":" + std::to_string(col) +
                    ": expected " + expected + ", got " + got);
  }
  const std::string& source() const { return source_; }

  static std::string Quote(const std::string& s) { return "'" + s + "'"; }

 private:
  void Advance() {
    if (t_[i_] == '\n') {
      ++line_;
      col_ = 1;
    } else {
      ++col_;
    }
    ++i_;
  }
  void Skip() {
    while (i_ < t_.size()) {
      if (std::isspace(static_cast<unsigned char>(t_[i_]))) {
        Advance();
      } else if (t_[i_] == ';') {
        while (i_ < t_.size() && t_[i_] != '\n') Advance();
      } else {
        break;
      }
    }
  }
  std::string PeekSymbol() const {
    if (i_ >= t_.size()) return "end of file";
    if (t_[i_] == '(' || t_[i_] == ')') return std::string(1, t_[i_]);
    size_t j = i_;
    while (j < t_.size() && !std::isspace(static_cast<unsigned char>(t_[j])) && t_[j] != '(' &&
           t_[j] != ')' && t_[j] != ';')
      ++j;
    return t_.substr(i_, j - i_);
  }
  Node ParseNode() {
    Node n;
    n.line = line_;
    n.col = col_;
    if (t_[i_] == '(') {
      n.is_list = true;
      Advance();
      for (;;) {
        Skip();
        if (i_ >= t_.size()) Fail(line_, col_, "')'", "end of file");
        if (t_[i_] == ')') {
          Advance();
          return n;
        }
        n.kids.push_back(ParseNode());
      }
    }
    if (t_[i_] == ')') Fail(line_, col_, "a symbol or '('", "')'");
    n.raw = PeekSymbol();
    for (size_t k = 0; k < n.raw.size(); ++k) Advance();
    n.text = n.raw;
    std::transform(n.text.begin(), n.text.end(), n.text.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return n;
  }

  const std::string& t_;
  std::string source_;
  size_t i_ = 0;
  int line_ = 1, col_ = 1;
};

inline std::string Describe(const Node& n) {
  if (!n.is_list) return Reader::Quote(n.raw);
  if (n.kids.empty()) return "'()'";
  if (!n.kids[0].is_list) return "'(" + n.kids[0].raw + " ...)'";
  return "a list";
}

class Interp {
 public:
  explicit Interp(Reader* r) : r_(r) {}

  [[noreturn]] void Fail(const Node& at, const std::string& expected) const {
    r_->Fail(at.line, at.col, expected, Describe(at));
  }
  [[noreturn]] void FailGot(const Node& at, const std::string& expected,
                            const std::string& got) const {
    r_->Fail(at.line, at.col, expected, got);
  }
  const std::string& Symbol(const Node& n, const std::string& what) const {
    if (n.is_list) Fail(n, what);
    return n.text;
  }
  const Node& List(const Node& n, const std::string& what) const {
    if (!n.is_list) Fail(n, what);
    return n;
  }
  // Child k of list n, or fail at the closing of n.
  const Node& Kid(const Node& n, size_t k, const std::string& what) const {
    if (k >= n.kids.size()) FailGot(n, what + " in " + Describe(n), "end of list");
    return n.kids[k];
  }
  void ExpectHead(const Node& n, const std::string& head) const {
    if (!n.is_list || n.kids.empty() || n.kids[0].is_list || n.kids[0].text != head)
      Fail(n.is_list && !n.kids.empty() ? n.kids[0] : n, "'" + head + "'");
  }

  // (define (<kind> name) ...): returns name, leaves sections at index 2..
  std::string Header(const Node& top, const std::string& kind) const {
    List(top, "'(define ...)'");
    if (top.kids.empty()) FailGot(top, "'define'", "'()'");
    if (top.kids[0].is_list || top.kids[0].text != "define") Fail(top.kids[0], "'define'");
    const Node& h = List(Kid(top, 1, "'(" + kind + " <name>)'"), "'(" + kind + " <name>)'");
    if (h.kids.empty() || h.kids[0].is_list || h.kids[0].text != kind)
      Fail(h.kids.empty() ? h : h.kids[0], "'" + kind + "'");
    return Symbol(Kid(h, 1, "a " + kind + " name"), "a " + kind + " name");
  }

  // Typed list: a b - t c ?x - u ... `vars`: names must start with '?'.
  std::vector<TypedName> TypedList(const Node& n, size_t from, bool vars, const Domain* d) const {
    std::vector<TypedName> out;
    size_t pending = 0;
    for (size_t k = from; k < n.kids.size(); ++k) {
      const Node& c = n.kids[k];
      const std::string what = vars ? "a variable '?name'" : "a name";
      if (c.is_list) Fail(c, what);
      if (c.text == "-") {
        if (pending == 0) Fail(c, what);
        const Node& t = Kid(n, k + 1, "a type name");
        const std::string& type = Symbol(t, "a type name");
        if (d && type != "object" && !d->type_parent.count(type)) Fail(t, "a declared type");
        for (size_t j = out.size() - pending; j < out.size(); ++j) out[j].type = type;
        pending = 0;
        ++k;
        continue;
      }
      if (vars && c.text[0] != '?') Fail(c, what);
      if (!vars && c.text[0] == '?') Fail(c, what);
      out.push_back({c.text, "object"});
      ++pending;
    }
    return out;
  }

  // An atom "(p a b)" or "(not (p a b))" checked against the declared predicates and the
  // variables in scope.
  Atom ParseAtom(const Node& n, const Domain* d, const std::set<std::string>* scope, bool allow_neg,
                 const std::set<std::string>* objects = nullptr) const {
    List(n, "an atom '(<predicate> ...)'");
    if (n.kids.empty()) FailGot(n, "an atom '(<predicate> ...)'", "'()'");
    if (!n.kids[0].is_list && n.kids[0].text == "not") {
      if (!allow_neg) Fail(n.kids[0], "a positive atom");
      if (n.kids.size() != 2)
        FailGot(n, "one atom in '(not ...)'", std::to_string(n.kids.size() - 1) + " arguments");
      Atom a = ParseAtom(n.kids[1], d, scope, false, objects);
      a.negated = true;
      return a;
    }
    Atom a;
    a.line = n.line;
    a.col = n.col;
    a.pred = Symbol(n.kids[0], "a predicate name");
    if (d) {
      auto it = d->predicates.find(a.pred);
      if (it == d->predicates.end()) Fail(n.kids[0], "a declared predicate");
      if (static_cast<int>(n.kids.size()) - 1 != it->second)
        FailGot(n, std::to_string(it->second) + " argument(s) for '" + a.pred + "'",
                std::to_string(n.kids.size() - 1));
    }
    for (size_t k = 1; k < n.kids.size(); ++k) {
      const std::string& s = Symbol(n.kids[k], "a variable or object name");
      if (s[0] == '?') {
        if (scope && !scope->count(s)) Fail(n.kids[k], "a declared parameter");
        if (!scope) Fail(n.kids[k], "an object name");
      } else if (objects && !objects->count(s)) {
        Fail(n.kids[k], "a declared object or constant");
      }
      a.args.push_back(s);
    }
    return a;
  }

  // A conjunction "(and a b ...)", a single atom, or "()".
  std::vector<Atom> Conjunction(const Node& n, const Domain* d, const std::set<std::string>* scope,
                                bool allow_neg,
                                const std::set<std::string>* objects = nullptr) const {
    List(n, "'(and ...)' or an atom");
    std::vector<Atom> out;
    if (n.kids.empty()) return out;
    if (!n.kids[0].is_list && n.kids[0].text == "and") {
      for (size_t k = 1; k < n.kids.size(); ++k)
        out.push_back(ParseAtom(n.kids[k], d, scope, allow_neg, objects));
      return out;
    }
    out.push_back(ParseAtom(n, d, scope, allow_neg, objects));
    return out;
  }

  double Number(const Node& n) const {
    if (n.is_list) Fail(n, "a number");
    char* end = nullptr;
    const double v = std::strtod(n.text.c_str(), &end);
    if (end == n.text.c_str() || *end != '\0') Fail(n, "a number");
    return v;
  }

 private:
  Reader* r_;
};
}  // namespace coco::planner::pddl_detail
