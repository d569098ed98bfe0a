// Built into every program of the `tsan` preset only (CMakeLists.txt). Debian's libtbb is not
// built with ThreadSanitizer, so TSan cannot see a parallel loop hand its captures to a worker
// and reports every loop as racing with its caller. Under TSan, TBB runs one thread: what TSan
// checks is the concurrency fxtruth makes itself (std::async, std::thread, other processes).
#include <tbb/global_control.h>

namespace {
const tbb::global_control kOneTbbThread(tbb::global_control::max_allowed_parallelism, 1);
}  // namespace
