#include "core/error.h"

namespace fxt {

void failInvariant(const char* file, int line, const std::string& what) {
  throw InvariantError(fmt::format("{}:{}: {}", file, line, what));
}

}  // namespace fxt
