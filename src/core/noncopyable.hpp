#pragma once
/// A base for the classes that own something a copy must not duplicate (GL objects, threads,
/// devices, sockets, encoders): copying is deleted, moving stays possible where the derived
/// class declares it (Jolt's NonCopyable, with moves).

namespace flowsculpt::core {

class NonCopyable {
 public:
  NonCopyable(const NonCopyable&) = delete;
  NonCopyable& operator=(const NonCopyable&) = delete;

 protected:
  NonCopyable() = default;
  ~NonCopyable() = default;
  NonCopyable(NonCopyable&&) = default;
  NonCopyable& operator=(NonCopyable&&) = default;
};

}  // namespace flowsculpt::core
