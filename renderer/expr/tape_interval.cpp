// Interval evaluation of the tape (Tape::eval_box, tape.h).
#include "renderer/expr/tape.h"

namespace tpps::expr {

bool Tape::eval_box(const Interval (&box)[3], std::vector<Interval>& regs) const {
  regs.resize(code_.size());
  bool defined = true;
  for (std::size_t i = 0; i < code_.size(); ++i) {
    const Ins& c = code_[i];
    const Interval a = c.a >= 0 ? regs[static_cast<std::size_t>(c.a)] : Interval{};
    const Interval b = c.b >= 0 ? regs[static_cast<std::size_t>(c.b)] : Interval{};
    switch (c.op) {
      case Op::Number: regs[i] = Interval::point(c.value); break;
      case Op::Var: regs[i] = box[c.var]; break;
      case Op::Neg: regs[i] = negate(a); break;
      case Op::Call: regs[i] = apply_interval(c.func, a, b); break;
      default: regs[i] = apply_interval(c.op, a, b); break;
    }
    if (c.op != Op::Number && c.op != Op::Var && defined) defined = defined_everywhere(c.op, c.func, a, b, regs[i]);
  }
  return defined;
}

}  // namespace tpps::expr
