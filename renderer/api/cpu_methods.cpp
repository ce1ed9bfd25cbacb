#include "renderer/api/cpu_methods.h"

#include <deque>
#include <mutex>

#include "renderer/core/error.h"

namespace tpps {

namespace {
struct Registry {
  std::mutex mutex;
  std::deque<CpuMethod> methods;  // push_back keeps references to earlier entries valid
};
Registry& registry() {
  static Registry r;
  return r;
}
}  // namespace

void register_cpu_method(CpuMethod method) {
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  for (CpuMethod& m : r.methods)
    if (m.method == method.method) {
      m = std::move(method);
      return;
    }
  r.methods.push_back(std::move(method));
}

const CpuMethod& cpu_method(Method method) {
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  for (const CpuMethod& m : r.methods)  // entries are never removed: the reference stays valid
    if (m.method == method) return m;
  throw InternalError("method " + to_string(method) + " runs on the CPU but this program links no implementation of it");
}

bool runs_on_cpu(Method method) { return method_info(method).runs_on == MethodInfo::Runs::Cpu; }

}  // namespace tpps
