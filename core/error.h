// Errors with context for boundaries (files, user parameters, devices), and check macros for
// invariants inside the code. Library code throws; only app/ decides how a process ends.
#pragma once

#include <fmt/format.h>

#include <stdexcept>
#include <string>

namespace fxt {

// An expected failure caused by input: a file, a field, a parameter value. The message names
// what was wrong and where ("scene.json: objects[2].size: expected 2 numbers, got a string").
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// A broken invariant: a bug in fxtruth, not in the input.
class InvariantError : public std::logic_error {
 public:
  explicit InvariantError(const std::string& message) : std::logic_error(message) {}
};

template <typename... Args>
[[nodiscard]] Error makeError(fmt::format_string<Args...> format, Args&&... args) {
  return Error(fmt::format(format, std::forward<Args>(args)...));
}

[[noreturn]] void failInvariant(const char* file, int line, const std::string& what);

}  // namespace fxt

#define FXT_CHECK(cond)                                                         \
  do {                                                                          \
    if (!(cond)) ::fxt::failInvariant(__FILE__, __LINE__, "check failed: " #cond); \
  } while (0)

#define FXT_CHECK_MSG(cond, ...)                                                     \
  do {                                                                               \
    if (!(cond))                                                                     \
      ::fxt::failInvariant(__FILE__, __LINE__,                                       \
                           std::string("check failed: " #cond ": ") + fmt::format(__VA_ARGS__)); \
  } while (0)

// Binary checks print both values, so a failure says what it saw.
#define FXT_CHECK_OP(a, op, b)                                                          \
  do {                                                                                  \
    const auto& fxt_a_ = (a);                                                           \
    const auto& fxt_b_ = (b);                                                           \
    if (!(fxt_a_ op fxt_b_))                                                            \
      ::fxt::failInvariant(__FILE__, __LINE__,                                          \
                           fmt::format("check failed: {} {} {} ({} vs {})", #a, #op, #b, \
                                       fxt_a_, fxt_b_));                                \
  } while (0)

#define FXT_CHECK_EQ(a, b) FXT_CHECK_OP(a, ==, b)
#define FXT_CHECK_LT(a, b) FXT_CHECK_OP(a, <, b)
#define FXT_CHECK_LE(a, b) FXT_CHECK_OP(a, <=, b)
#define FXT_CHECK_GE(a, b) FXT_CHECK_OP(a, >=, b)
