#pragma once
// A flat evaluation tape for expression trees (curvilinear reference internals): the trees
// (weights and their derivatives) compiled once into one instruction list with common
// subexpressions shared, evaluated with the same double operations as expr::eval
// (expr::detail::apply_binary / apply_func), without expr::eval's per-node validation.
#include <string>
#include <unordered_map>
#include <vector>

#include "renderer/expr/expr.h"

namespace tpps::reference::detail {

class Tape {
 public:
  /// Compiles `node` (validated by expr::eval once, which throws for a malformed tree);
  /// returns the output slot of its value.
  int add(const expr::NodePtr& node);
  /// Evaluates every instruction at (u, v, w) into `regs` (resized to size()).
  void run(double u, double v, double w, std::vector<double>& regs) const;
  std::size_t size() const { return code_.size(); }

 private:
  struct Ins {
    expr::Op op = expr::Op::Number;
    expr::Func func = expr::Func::Sin;
    int a = -1, b = -1, var = 0;
    double value = 0.0;
  };
  int compile(const expr::Node& node);
  std::vector<Ins> code_;
  std::unordered_map<std::string, int> cse_;  // canonical text -> slot
};

}  // namespace tpps::reference::detail
