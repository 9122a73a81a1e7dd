#include "pen_tablet.hpp"

#include <X11/Xlib.h>
#include <X11/extensions/XInput2.h>

#include <vector>

#include "input/pen.hpp"

namespace flowsculpt::studio {

struct PenTablet::X {
  Display* display = nullptr;
  int opcode = 0;
  struct Pen {
    int device = 0;
    int valuator = 0;  ///< index of "Abs Pressure" among the device's valuators
    double lo = 0, hi = 1;
  };
  std::vector<Pen> pens;
  ~X() {
    if (display) XCloseDisplay(display);
  }
};

PenTablet::PenTablet() : x_(std::make_unique<X>()) {
  x_->display = XOpenDisplay(nullptr);
  if (!x_->display) {
    status_ = "pen: none (no X display)";
    return;
  }
  int event = 0, error = 0, major = 2, minor = 2;
  if (!XQueryExtension(x_->display, "XInputExtension", &x_->opcode, &event, &error) ||
      XIQueryVersion(x_->display, &major, &minor) != Success) {
    status_ = "pen: none (the X server has no XInput 2.2)";
    return;
  }
  const Atom pressure = XInternAtom(x_->display, "Abs Pressure", True);
  int count = 0;
  XIDeviceInfo* devices = XIQueryDevice(x_->display, XIAllDevices, &count);
  std::string names;
  for (int d = 0; d < count && pressure != None; ++d) {
    const XIDeviceInfo& info = devices[d];
    if (info.use != XISlavePointer && info.use != XIFloatingSlave) continue;
    for (int c = 0; c < info.num_classes; ++c) {
      if (info.classes[c]->type != XIValuatorClass) continue;
      const auto* v = reinterpret_cast<const XIValuatorClassInfo*>(info.classes[c]);
      if (v->label != pressure) continue;
      x_->pens.push_back({info.deviceid, v->number, v->min, v->max});
      if (!names.empty()) names += ", ";
      names += info.name;
    }
  }
  if (devices) XIFreeDeviceInfo(devices);
  pens_ = int(x_->pens.size());
  if (pens_ == 0) {
    status_ = "pen: none (no tablet)";
    return;
  }
  // Raw events come from the root window for any client, whatever window has the focus; the
  // studio only reads the pressure while its own pointer events draw.
  unsigned char mask[XIMaskLen(XI_LASTEVENT)] = {};
  XISetMask(mask, XI_RawMotion);
  XISetMask(mask, XI_RawButtonPress);
  XISetMask(mask, XI_RawButtonRelease);
  XIEventMask em{XIAllDevices, int(sizeof mask), mask};
  XISelectEvents(x_->display, DefaultRootWindow(x_->display), &em, 1);
  XFlush(x_->display);
  status_ = "pen: " + names;
}

PenTablet::~PenTablet() = default;

void PenTablet::poll() {
  if (!x_->display || pens_ == 0) return;
  while (XPending(x_->display) > 0) {
    XEvent ev;
    XNextEvent(x_->display, &ev);
    XGenericEventCookie* cookie = &ev.xcookie;
    if (cookie->type != GenericEvent || cookie->extension != x_->opcode || !XGetEventData(x_->display, cookie)) continue;
    const auto* raw = static_cast<const XIRawEvent*>(cookie->data);
    for (const X::Pen& pen : x_->pens) {
      if (raw->deviceid != pen.device) continue;
      if (cookie->evtype == XI_RawButtonRelease && raw->detail == 1) {
        pressure_ = 0.0f;  // the tip lifted
      } else if (cookie->evtype == XI_RawMotion || cookie->evtype == XI_RawButtonPress) {
        // The values array holds only the valuators whose mask bit is set, in order.
        const double* value = raw->raw_values;
        for (int i = 0; i < raw->valuators.mask_len * 8; ++i) {
          if (!XIMaskIsSet(raw->valuators.mask, i)) continue;
          if (i == pen.valuator) pressure_ = input::normalize_pressure(*value, pen.lo, pen.hi);
          ++value;
        }
      }
    }
    XFreeEventData(x_->display, cookie);
  }
}

}  // namespace flowsculpt::studio
