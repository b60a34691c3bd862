#include "x_input.hpp"

#include <X11/Xlib.h>
#include <X11/Xutil.h>

#include <chrono>
#include <thread>

struct XInput::Impl {
    Display *display = XOpenDisplay(nullptr);
    Window window = 0;
    Time time = 1000;

    template <class E>
    void fill(E &e) {
        e.display = display;
        e.window = window;
        e.root = DefaultRootWindow(display);
        // Distinct, rising times: GLFW takes a release and a press with the same time for key repeat.
        e.time = time += 10;
        e.same_screen = True;
    }
    void send(XEvent &e, long mask) {
        XSendEvent(display, window, False, mask, &e);
        XFlush(display);
    }
    // One look at the top-level windows for the first whose title contains `title`.
    void look_for(const std::string &title) {
        Window root = DefaultRootWindow(display), parent, *children = nullptr;
        unsigned count = 0;
        if (!XQueryTree(display, root, &root, &parent, &children, &count)) return;
        for (unsigned k = 0; k < count && !window; ++k) {
            char *name = nullptr;
            if (XFetchName(display, children[k], &name) && name) {
                if (std::string(name).find(title) != std::string::npos) window = children[k];
                XFree(name);
            }
        }
        if (children) XFree(children);
    }
};

XInput::XInput() : impl_(std::make_unique<Impl>()) {}

XInput::~XInput() {
    if (impl_->display) XCloseDisplay(impl_->display);
}

bool XInput::find(const std::string &title, int timeout_ms) {
    if (!impl_->display) return false;
    for (int waited = 0;; waited += 20) {
        impl_->look_for(title);
        if (impl_->window || waited >= timeout_ms) return impl_->window != 0;
        wait_ms(20);
    }
}

void XInput::key(unsigned long keysym, bool press, unsigned state) {
    XEvent e{};
    e.xkey.type = press ? KeyPress : KeyRelease;
    impl_->fill(e.xkey);
    e.xkey.state = state;
    e.xkey.keycode = XKeysymToKeycode(impl_->display, keysym);
    impl_->send(e, press ? KeyPressMask : KeyReleaseMask);
}

void XInput::button(unsigned b, bool press, int x, int y) {
    XEvent e{};
    e.xbutton.type = press ? ButtonPress : ButtonRelease;
    impl_->fill(e.xbutton);
    e.xbutton.button = b;
    e.xbutton.x = e.xbutton.x_root = x;
    e.xbutton.y = e.xbutton.y_root = y;
    impl_->send(e, press ? ButtonPressMask : ButtonReleaseMask);
}

void XInput::move(int x, int y, unsigned state) {
    XEvent e{};
    e.xmotion.type = MotionNotify;
    impl_->fill(e.xmotion);
    e.xmotion.x = e.xmotion.x_root = x;
    e.xmotion.y = e.xmotion.y_root = y;
    e.xmotion.state = state;
    impl_->send(e, PointerMotionMask);
}

void XInput::close() {
    Display *d = impl_->display;
    XEvent e{};
    e.xclient.type = ClientMessage;
    e.xclient.window = impl_->window;
    e.xclient.message_type = XInternAtom(d, "WM_PROTOCOLS", False);
    e.xclient.format = 32;
    e.xclient.data.l[0] = static_cast<long>(XInternAtom(d, "WM_DELETE_WINDOW", False));
    e.xclient.data.l[1] = CurrentTime;
    impl_->send(e, NoEventMask);
}

std::string XInput::clipboard() {
    Display *d = impl_->display;
    const Atom selection = XInternAtom(d, "CLIPBOARD", False), utf8 = XInternAtom(d, "UTF8_STRING", False),
               property = XInternAtom(d, "ATOLL_TEST_CLIPBOARD", False);
    const Window w = XCreateSimpleWindow(d, DefaultRootWindow(d), 0, 0, 1, 1, 0, 0, 0);
    std::string text;
    for (int tries = 0; tries < 30 && text.empty(); ++tries) {
        if (XGetSelectionOwner(d, selection) == 0) {
            wait_ms(100);
            continue;
        }
        XConvertSelection(d, selection, utf8, property, w, CurrentTime);
        XFlush(d);
        XEvent e;
        bool answered = false;
        for (int waits = 0; waits < 100 && !answered; ++waits) {
            while (XCheckTypedWindowEvent(d, w, SelectionNotify, &e)) answered = true;
            if (!answered) wait_ms(10);
        }
        if (!answered || e.xselection.property == 0) continue;
        Atom type;
        int format;
        unsigned long count, after;
        unsigned char *data = nullptr;
        if (XGetWindowProperty(d, w, property, 0, 1 << 20, True, AnyPropertyType, &type, &format, &count, &after,
                               &data) == Success &&
            data) {
            text.assign(reinterpret_cast<const char *>(data), count);
            XFree(data);
        }
    }
    XDestroyWindow(d, w);
    return text;
}

void XInput::wait_ms(int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }
