// The flat evaluation tape (tape.h).
#include "renderer/expr/tape.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>

#include "renderer/expr/internal.h"

namespace tpps::expr {

int operation_cost(Op op, Func func) {
  switch (op) {
    case Op::Number:
    case Op::Var: return 0;
    case Op::Add:
    case Op::Sub:
    case Op::Mul:
    case Op::Div:
    case Op::Neg: return 1;
    case Op::Pow: return 12;
    case Op::Call: break;
  }
  switch (func) {
    case Func::Abs: return 1;
    case Func::Sqrt:
    case Func::Min:
    case Func::Max:
    case Func::Sign: return 3;
    default: return 12;
  }
}

bool Tape::Ins::operator==(const Ins& o) const {
  // Numbers compare by bit pattern: -0 and 0 (and NaN payloads) stay apart, as eval keeps them.
  return op == o.op && func == o.func && var == o.var && a == o.a && b == o.b &&
         std::memcmp(&value, &o.value, sizeof value) == 0;
}

std::size_t Tape::InsHash::operator()(const Ins& i) const {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &i.value, sizeof bits);
  std::uint64_t h = static_cast<std::uint64_t>(i.op) * 0x9E3779B97F4A7C15ull;
  for (std::uint64_t x : {static_cast<std::uint64_t>(i.func), static_cast<std::uint64_t>(i.var),
                          static_cast<std::uint64_t>(static_cast<std::uint32_t>(i.a)),
                          static_cast<std::uint64_t>(static_cast<std::uint32_t>(i.b)), bits})
    h = (h ^ x) * 0x100000001B3ull + (h >> 29);
  return static_cast<std::size_t>(h);
}

int Tape::add(const NodePtr& node) {
  if (!node) throw std::invalid_argument("expr: null expression");
  keep_.push_back(node);
  return compile(*node);
}

int Tape::emit(const Ins& ins) {
  if (auto it = shared_.find(ins); it != shared_.end()) return it->second;
  // Operations on numbers only are folded here, with the double operation eval() would do.
  const bool fold = ins.op != Op::Number && ins.op != Op::Var && code_[ins.a].op == Op::Number &&
                    (ins.b < 0 || code_[ins.b].op == Op::Number);
  if (fold) {
    const double a = code_[ins.a].value, b = ins.b < 0 ? 0.0 : code_[ins.b].value;
    Ins n;
    n.value = ins.op == Op::Neg    ? -a
              : ins.op == Op::Call ? detail::apply_func(ins.func, a, b)
                                   : detail::apply_binary(ins.op, a, b);
    const int slot = emit(n);
    shared_.emplace(ins, slot);
    return slot;
  }
  code_.push_back(ins);
  cost_ += operation_cost(ins.op, ins.func);
  const int slot = static_cast<int>(code_.size()) - 1;
  shared_.emplace(ins, slot);
  return slot;
}

int Tape::compile(const Node& node) {
  if (auto it = compiled_.find(&node); it != compiled_.end()) return it->second;
  detail::check_node(node);
  Ins ins;
  ins.op = node.op;
  switch (node.op) {
    case Op::Number: ins.value = node.value; break;
    case Op::Var: ins.var = node.var; break;
    case Op::Call: ins.func = node.func; [[fallthrough]];
    default:
      ins.a = compile(*node.args[0]);
      if (node.args.size() > 1) ins.b = compile(*node.args[1]);
      break;
  }
  const int slot = emit(ins);
  compiled_.emplace(&node, slot);
  return slot;
}

namespace {
// One instruction over a chunk of points: the same double operations as detail::apply_binary
// and detail::apply_func (eval()), in loops the compiler can vectorise.
// Every chunk is kChunk points long (the last one padded), so the loops have a constant trip count.
constexpr std::size_t kChunk = 64;

template <class F>
void map1(double* __restrict r, const double* __restrict a, std::size_t, F f) {
  for (std::size_t j = 0; j < kChunk; ++j) r[j] = f(a[j]);
}
template <class F>
void map2(double* __restrict r, const double* a, const double* b, std::size_t, F f) {
  for (std::size_t j = 0; j < kChunk; ++j) r[j] = f(a[j], b[j]);
}

void call(Func func, double* r, const double* a, const double* b, std::size_t n) {
  switch (func) {
    case Func::Sin: return map1(r, a, n, [](double x) { return std::sin(x); });
    case Func::Cos: return map1(r, a, n, [](double x) { return std::cos(x); });
    case Func::Tan: return map1(r, a, n, [](double x) { return std::tan(x); });
    case Func::Asin: return map1(r, a, n, [](double x) { return std::asin(x); });
    case Func::Acos: return map1(r, a, n, [](double x) { return std::acos(x); });
    case Func::Atan: return map1(r, a, n, [](double x) { return std::atan(x); });
    case Func::Sqrt: return map1(r, a, n, [](double x) { return std::sqrt(x); });
    case Func::Exp: return map1(r, a, n, [](double x) { return std::exp(x); });
    case Func::Log: return map1(r, a, n, [](double x) { return std::log(x); });
    case Func::Abs: return map1(r, a, n, [](double x) { return std::fabs(x); });
    case Func::Sign: return map1(r, a, n, [](double x) { return detail::apply_func(Func::Sign, x, 0.0); });
    case Func::Min: return map2(r, a, b, n, [](double x, double y) { return std::fmin(x, y); });
    case Func::Max: return map2(r, a, b, n, [](double x, double y) { return std::fmax(x, y); });
    case Func::Pow: return map2(r, a, b, n, [](double x, double y) { return std::pow(x, y); });
  }
  throw std::invalid_argument("expr: unknown function value");
}
}  // namespace

void Tape::eval(const double* u, const double* v, const double* w, std::size_t count,
                const std::vector<int>& outputs, std::vector<double>& result, const gl::StopToken& stop) const {
  for (int s : outputs)
    if (s < 0 || static_cast<std::size_t>(s) >= code_.size()) throw std::invalid_argument("expr: no such tape slot");
  result.assign(outputs.size() * count, 0.0);
  // Points in chunks: each instruction runs over a chunk (one dispatch per chunk, a loop the
  // compiler can vectorise), and the working set stays size() x kChunk doubles.
  std::vector<double> regs(code_.size() * kChunk);
  for (std::size_t start = 0; start < count; start += kChunk) {
    gl::throw_if_stopped(stop);
    const std::size_t n = std::min(kChunk, count - start);
    for (std::size_t i = 0; i < code_.size(); ++i) {
      const Ins& c = code_[i];
      double* r = &regs[i * kChunk];
      const double* a = c.a >= 0 ? &regs[static_cast<std::size_t>(c.a) * kChunk] : nullptr;
      const double* b = c.b >= 0 ? &regs[static_cast<std::size_t>(c.b) * kChunk] : nullptr;
      switch (c.op) {
        case Op::Number: std::fill(r, r + kChunk, c.value); break;
        case Op::Var: {
          const double* x = (c.var == 0 ? u : c.var == 1 ? v : w) + start;
          std::copy_n(x, n, r);
          std::fill(r + n, r + kChunk, 0.5);  // padding, never read back
          break;
        }
        case Op::Neg: map1(r, a, n, [](double x) { return -x; }); break;
        case Op::Add: map2(r, a, b, n, [](double x, double y) { return x + y; }); break;
        case Op::Sub: map2(r, a, b, n, [](double x, double y) { return x - y; }); break;
        case Op::Mul: map2(r, a, b, n, [](double x, double y) { return x * y; }); break;
        case Op::Div: map2(r, a, b, n, [](double x, double y) { return x / y; }); break;
        case Op::Pow: map2(r, a, b, n, [](double x, double y) { return std::pow(x, y); }); break;
        case Op::Call: call(c.func, r, a, b, n); break;
      }
    }
    for (std::size_t k = 0; k < outputs.size(); ++k)
      std::copy_n(&regs[static_cast<std::size_t>(outputs[k]) * kChunk], n, &result[k * count + start]);
  }
}

}  // namespace tpps::expr
