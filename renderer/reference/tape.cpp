// The flat evaluation tape (tape.h).
#include "renderer/reference/tape.h"

#include "renderer/expr/internal.h"

namespace tpps::reference::detail {

int Tape::add(const expr::NodePtr& node) {
  (void)expr::eval(*node, 0.5, 0.5, 0.5);  // validates the whole tree (throws if malformed)
  return compile(*node);
}

int Tape::compile(const expr::Node& node) {
  std::string key = expr::to_string(node);
  if (auto it = cse_.find(key); it != cse_.end()) return it->second;
  Ins ins;
  ins.op = node.op;
  switch (node.op) {
    case expr::Op::Number: ins.value = node.value; break;
    case expr::Op::Var: ins.var = node.var; break;
    case expr::Op::Neg: ins.a = compile(*node.args[0]); break;
    case expr::Op::Call:
      ins.func = node.func;
      ins.a = compile(*node.args[0]);
      ins.b = node.args.size() > 1 ? compile(*node.args[1]) : -1;
      break;
    default:
      ins.a = compile(*node.args[0]);
      ins.b = compile(*node.args[1]);
      break;
  }
  code_.push_back(ins);
  const int slot = static_cast<int>(code_.size()) - 1;
  cse_.emplace(std::move(key), slot);
  return slot;
}

void Tape::run(double u, double v, double w, std::vector<double>& regs) const {
  regs.resize(code_.size());
  double* r = regs.data();
  for (std::size_t i = 0; i < code_.size(); ++i) {
    const Ins& c = code_[i];
    switch (c.op) {
      case expr::Op::Number: r[i] = c.value; break;
      case expr::Op::Var: r[i] = c.var == 0 ? u : (c.var == 1 ? v : w); break;
      case expr::Op::Neg: r[i] = -r[c.a]; break;
      case expr::Op::Add: r[i] = r[c.a] + r[c.b]; break;
      case expr::Op::Sub: r[i] = r[c.a] - r[c.b]; break;
      case expr::Op::Mul: r[i] = r[c.a] * r[c.b]; break;
      case expr::Op::Div:
      case expr::Op::Pow: r[i] = expr::detail::apply_binary(c.op, r[c.a], r[c.b]); break;
      case expr::Op::Call: r[i] = expr::detail::apply_func(c.func, r[c.a], c.b >= 0 ? r[c.b] : 0.0); break;
    }
  }
}

}  // namespace tpps::reference::detail
