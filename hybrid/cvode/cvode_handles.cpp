#include "hybrid/cvode/cvode_handles.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <memory>

#include "hybrid/hybrid_system.hpp"

namespace vibrocoat::hybrid::cvode {

void check(int flag, const char* call, double t) {
  if (flag >= 0) return;
  // CVodeGetReturnFlagName mallocs its result: the caller frees it.
  const std::unique_ptr<char, decltype(&std::free)> name(CVodeGetReturnFlagName(flag), &std::free);
  throw NumericalError(
      fmt::format("{} failed: {} ({}) at local time t = {:.17g} s", call,
                  name ? name.get() : "?", flag, t),
      t);
}

ContextHandle make_context() {
  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) != 0 || !ctx)
    throw NumericalError("SUNContext_Create failed", 0.0);
  return ContextHandle(ctx);
}

}  // namespace vibrocoat::hybrid::cvode
