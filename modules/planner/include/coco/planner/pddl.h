// The PDDL subset the planner reads: domains (typing, negative preconditions, action costs),
// problems, and PDDLStream-style stream declarations. See docs/planner.md for the grammar.
//
// Identifiers and keywords are case-insensitive (stored lower-case, as PDDL specifies).
// Every syntax or reference error throws PddlError with "file:line:col: expected X, got Y".
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace coco::planner {

/// Bad PDDL text. what() is "file:line:col: expected ..., got ...".
class PddlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A (possibly negated) atom; args are variables ("?x") or object/constant names.
struct Atom {
  std::string pred;
  std::vector<std::string> args;
  bool negated = false;
  int line = 0, col = 0;
};

/// One (increase (total-cost) X) term: X is a number or a function term.
struct CostTerm {
  bool is_number = true;
  double value = 0.0;
  std::string function;
  std::vector<std::string> args;
};

struct TypedName {
  std::string name;  ///< "?x" for variables
  std::string type = "object";
};

struct ActionSchema {
  std::string name;
  std::vector<TypedName> params;
  std::vector<Atom> pre;  ///< conjunction; negated atoms are negative preconditions
  std::vector<Atom> add, del;
  std::vector<CostTerm> cost;  ///< summed; empty = cost 0
};

struct Domain {
  std::string name;
  std::string source;  ///< file name used in messages
  std::vector<std::string> requirements;
  std::map<std::string, std::string> type_parent;  ///< type -> supertype ("object" is the root)
  std::map<std::string, int> predicates;           ///< name -> arity
  std::map<std::string, int> functions;            ///< name -> arity (total-cost has arity 0)
  std::vector<TypedName> constants;
  std::vector<ActionSchema> actions;
  /// Whether `type` equals `super` or descends from it.
  bool IsSubtype(const std::string& type, const std::string& super) const;
};

/// A PDDLStream stream: given :inputs satisfying :domain, produces :outputs certifying
/// :certified. Keywords :inputs/:domain/:outputs/:certified or the paper's :inp/:dom/:out/:cert.
struct StreamDecl {
  std::string name;
  std::vector<TypedName> inputs;
  std::vector<Atom> domain;
  std::vector<TypedName> outputs;
  std::vector<Atom> certified;
};

struct StreamSet {
  std::string name;
  std::vector<StreamDecl> streams;
  const StreamDecl* Find(const std::string& name) const;
};

struct FunctionValue {
  std::string function;
  std::vector<std::string> args;
  double value = 0.0;
};

struct Problem {
  std::string name;
  std::string domain_name;
  std::vector<TypedName> objects;
  std::vector<Atom> init;                ///< positive ground atoms
  std::vector<FunctionValue> functions;  ///< (= (f a b) 3)
  std::vector<Atom> goal;                ///< positive ground atoms (conjunction)
  bool minimize_total_cost = false;
};

/// Parsers: `text` is the file contents, `source` the name used in messages.
Domain ParseDomain(const std::string& text, const std::string& source);
/// Checks predicates against `domain` (arity, declared) when given.
StreamSet ParseStreams(const std::string& text, const std::string& source,
                       const Domain* domain = nullptr);
Problem ParseProblem(const std::string& text, const std::string& source, const Domain& domain);

/// Reads a file and parses it; throws PddlError naming the file if it cannot be read.
Domain LoadDomain(const std::string& path);
StreamSet LoadStreams(const std::string& path, const Domain* domain = nullptr);
Problem LoadProblem(const std::string& path, const Domain& domain);

}  // namespace coco::planner
