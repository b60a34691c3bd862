// Input for a viewer under test, sent the way a user's keyboard and mouse reach it: X events on
// its window (XSendEvent), which GLFW reads like any others. The display is the test's own
// (Xvfb under ctest), and the window is found by its title. Xlib stays in x_input.cpp: its
// macros (None, Bool, Status) break other headers.
#pragma once

#include <X11/keysym.h> // XK_ names only

#include <memory>
#include <string>

class XInput {
public:
    // The state bits of X's modifier and button masks (X.h), for events sent with them held.
    static constexpr unsigned k_control = 1u << 2, k_button1 = 1u << 8;

    XInput();
    ~XInput();
    XInput(const XInput &) = delete;
    XInput &operator=(const XInput &) = delete;

    // The first top-level window whose title contains `title`, waited for up to `timeout_ms`
    // (a loaded X server may show a window after the viewer reports it); false when none came.
    bool find(const std::string &title, int timeout_ms = 5000);
    void key(unsigned long keysym, bool press, unsigned state = 0);
    void tap(unsigned long keysym, unsigned state = 0) {
        key(keysym, true, state);
        key(keysym, false, state);
    }
    // Ctrl held around a tap of `keysym`, all sent at once.
    void ctrl_tap(unsigned long keysym) {
        key(XK_Control_L, true);
        tap(keysym, k_control);
        key(XK_Control_L, false, k_control);
    }
    void button(unsigned button, bool press, int x, int y); // 1 left, 2 middle, 3 right
    void move(int x, int y, unsigned state = 0);
    void close(); // what the window manager sends when the user closes the window
    // The CLIPBOARD selection as UTF-8, asked of its owner; "" when nobody owns it within 3 s.
    std::string clipboard();
    static void wait_ms(int ms);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};
