#pragma once
/// Pen pressure from a graphics tablet (Wacom & co.) on X11. GLFW reports a pen only as a
/// pointer, so the studio opens its own connection to the X server and listens to the XInput 2
/// raw events of every device with an "Abs Pressure" valuator: the pressure of the latest
/// event, normalized by the valuator's range, is the brush's pen-pressure modulation source
/// ([seed001 §4.4]'s sources; "pressure" in presets). Without an X server with XInput 2.2, or
/// without a tablet, pressure() stays 0 and status() says why.
#include "core/noncopyable.hpp"
#include <memory>
#include <string>

namespace flowsculpt::studio {

class PenTablet : core::NonCopyable {
 public:
  /// Opens the connection (DISPLAY) and finds the pens; never fails hard.
  PenTablet();
  ~PenTablet();
  /// Reads the events that arrived (never blocks). Call once per UI frame.
  void poll();
  /// The pen's pressure in [0, 1]: the latest reading while the pen touches, 0 after it lifts.
  float pressure() const { return pressure_; }
  /// A pen device was found.
  bool present() const { return pens_ > 0; }
  /// "pen: Wacom Intuos S Pen stylus" or "pen: none (...)".
  const std::string& status() const { return status_; }

 private:
  struct X;
  std::unique_ptr<X> x_;
  int pens_ = 0;
  float pressure_ = 0.0f;
  std::string status_;
};

}  // namespace flowsculpt::studio
