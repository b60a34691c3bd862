// Window input as a queue of GLFW events, applied in order across frames, so a press and its
// release inside one slow frame are two states the GUI and the camera both see.
#pragma once

#include <cstdint>
#include <deque>
#include <vector>

struct GLFWwindow;
struct ImGuiIO;

namespace atl::viewer {

// The state the events applied so far leave, and what changed in the current frame.
struct FrameInput {
    struct Press {
        int key = 0;
        bool chord = false; // Ctrl or Alt held: a shortcut, never a camera move
    };
    std::vector<Press> presses; // in the order they happened
    bool key_down[512] = {};
    bool chorded[512] = {}; // pressed as part of a chord; stays so until released
    bool mouse_down[5] = {};
    double mouse_x = -1e30, mouse_y = -1e30; // -1e30: no position yet
    float wheel = 0, wheel_h = 0;
    std::vector<unsigned> chars;

    bool ctrl() const;
    bool alt() const;
    bool shift() const;
    // A key held for a camera move: down, not part of a chord, and no Ctrl/Alt held now.
    bool plain(int key) const;
};

class InputQueue {
public:
    // Takes over the window's key, char, mouse and scroll callbacks (one queue per process).
    explicit InputQueue(GLFWwindow *window);
    ~InputQueue();
    InputQueue(const InputQueue &) = delete;
    InputQueue &operator=(const InputQueue &) = delete;

    // Applies queued events in order up to the first one that would undo or hide a change this
    // frame made (the same key or button again; a move after a click, so the click lands where
    // it happened); the rest wait for the next frame. Call after the GUI backend's NewFrame:
    // it overrides the mouse and keys the backend polled.
    const FrameInput &next_frame(ImGuiIO &io);

    struct Event {
        enum class Type : uint8_t { key, button, move, scroll, character } type;
        int code = 0, action = 0, mods = 0;
        double x = 0, y = 0;
    };
    void push(const Event &e) { events_.push_back(e); }

private:
    GLFWwindow *window_;
    std::deque<Event> events_;
    FrameInput state_;
};

} // namespace atl::viewer
