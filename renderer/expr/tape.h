#pragma once
// Expressions compiled once into a flat instruction list for evaluation at many points (the
// plan-time sample grids). Structurally equal subtrees share one instruction and constant
// subtrees are folded, so a tree's cost is its number of distinct operations, not its size;
// every instruction is the double operation eval() performs, so values are bit-identical.
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "renderer/expr/expr.h"
#include "renderer/expr/interval.h"
#include "renderer/core/stop_token.h"

namespace tpps::expr {

/// Relative CPU cost of one operation, from timings of Tape::eval (about 0.3-0.4 ns per unit
/// and point): add, sub, mul, div, neg, abs 1; sqrt, min, max, sign 3; pow, exp, log and the
/// trigonometric functions 12. What the cost limits (solid_checks.h) count.
int operation_cost(Op op, Func func);

class Tape {
 public:
  /// Compiles `node` (and everything it shares with what was added before); returns the slot
  /// that holds its value. Throws std::invalid_argument for a malformed tree.
  int add(const NodePtr& node);

  /// Instructions, numbers and variables included.
  std::size_t size() const { return code_.size(); }
  /// Sum of operation_cost over the instructions (numbers and variables cost nothing).
  std::int64_t cost() const { return cost_; }
  /// Whether slot `slot` is a number (its expression depends on no variable, folded), and which.
  bool is_number(int slot) const { return code_.at(static_cast<std::size_t>(slot)).op == Op::Number; }
  double number(int slot) const { return code_.at(static_cast<std::size_t>(slot)).value; }

  /// Evaluates the slots `outputs` at the points (u[i], v[i], w[i]), i < count: output k at
  /// point i is result[k * count + i] (result is resized). Polls `stop` between chunks of
  /// points; throws gl::DrawCancelled when it says stop.
  void eval(const double* u, const double* v, const double* w, std::size_t count, const std::vector<int>& outputs,
            std::vector<double>& result, const gl::StopToken& stop = {}) const;

  /// Interval enclosures (interval.h) of every slot over the box u ∈ box[0], v ∈ box[1],
  /// w ∈ box[2]: slot s's enclosure is regs[s] (regs is resized to size()). Shared
  /// subexpressions are evaluated once; numbers (folded ones too) are taken as points.
  /// Returns whether every operation was defined everywhere on the box (defined_everywhere).
  /// Defined in tape_interval.cpp.
  bool eval_box(const Interval (&box)[3], std::vector<Interval>& regs) const;

 private:
  struct Ins {
    Op op = Op::Number;
    Func func = Func::Sin;
    int var = 0;
    int a = -1, b = -1;
    double value = 0.0;
    bool operator==(const Ins& o) const;
  };
  struct InsHash {
    std::size_t operator()(const Ins& i) const;
  };
  int compile(const Node& node);
  int emit(const Ins& ins);

  std::vector<Ins> code_;
  std::int64_t cost_ = 0;
  std::unordered_map<Ins, int, InsHash> shared_;      // structural sharing
  std::unordered_map<const Node*, int> compiled_;     // nodes already compiled (DAG inputs)
  std::vector<NodePtr> keep_;                          // keeps compiled_'s keys alive
};

}  // namespace tpps::expr
