#include "input_queue.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <iterator>

namespace atl::viewer {
namespace {

InputQueue *g_queue = nullptr; // GLFW callbacks carry no user data but the window's pointer

using Type = InputQueue::Event::Type;

void on_key(GLFWwindow *, int key, int, int action, int mods) {
    if (action != GLFW_REPEAT && key >= 0 && key < 512) g_queue->push({Type::key, key, action, mods});
}
void on_char(GLFWwindow *, unsigned c) { g_queue->push({Type::character, static_cast<int>(c)}); }
void on_button(GLFWwindow *, int button, int action, int mods) {
    if (button >= 0 && button < 5) g_queue->push({Type::button, button, action, mods});
}
void on_move(GLFWwindow *, double x, double y) { g_queue->push({Type::move, 0, 0, 0, x, y}); }
void on_scroll(GLFWwindow *, double x, double y) { g_queue->push({Type::scroll, 0, 0, 0, x, y}); }

bool is_modifier(int key) {
    return key == GLFW_KEY_LEFT_CONTROL || key == GLFW_KEY_RIGHT_CONTROL || key == GLFW_KEY_LEFT_ALT ||
           key == GLFW_KEY_RIGHT_ALT || key == GLFW_KEY_LEFT_SHIFT || key == GLFW_KEY_RIGHT_SHIFT ||
           key == GLFW_KEY_LEFT_SUPER || key == GLFW_KEY_RIGHT_SUPER;
}

} // namespace

bool FrameInput::ctrl() const { return key_down[GLFW_KEY_LEFT_CONTROL] || key_down[GLFW_KEY_RIGHT_CONTROL]; }
bool FrameInput::alt() const { return key_down[GLFW_KEY_LEFT_ALT] || key_down[GLFW_KEY_RIGHT_ALT]; }
bool FrameInput::shift() const { return key_down[GLFW_KEY_LEFT_SHIFT] || key_down[GLFW_KEY_RIGHT_SHIFT]; }
bool FrameInput::plain(int key) const { return key_down[key] && !chorded[key] && !ctrl() && !alt(); }

InputQueue::InputQueue(GLFWwindow *window) : window_(window) {
    g_queue = this;
    glfwSetKeyCallback(window, on_key);
    glfwSetCharCallback(window, on_char);
    glfwSetMouseButtonCallback(window, on_button);
    glfwSetCursorPosCallback(window, on_move);
    glfwSetScrollCallback(window, on_scroll);
}

InputQueue::~InputQueue() {
    glfwSetKeyCallback(window_, nullptr);
    glfwSetCharCallback(window_, nullptr);
    glfwSetMouseButtonCallback(window_, nullptr);
    glfwSetCursorPosCallback(window_, nullptr);
    glfwSetScrollCallback(window_, nullptr);
    g_queue = nullptr;
}

const FrameInput &InputQueue::next_frame(ImGuiIO &io) {
    FrameInput &s = state_;
    s.presses.clear();
    s.chars.clear();
    s.wheel = s.wheel_h = 0;
    bool key_changed[512] = {}, button_changed[5] = {};
    bool any_button = false, any_move = false, any_press = false;
    while (!events_.empty()) {
        const Event &e = events_.front();
        switch (e.type) {
        case Type::key:
            if (key_changed[e.code]) goto done;
            key_changed[e.code] = true;
            s.key_down[e.code] = e.action == GLFW_PRESS;
            if (e.action == GLFW_PRESS) {
                const bool chord = (e.mods & (GLFW_MOD_CONTROL | GLFW_MOD_ALT)) || s.ctrl() || s.alt();
                s.chorded[e.code] = chord && !is_modifier(e.code);
                s.presses.push_back({e.code, chord});
                any_press |= !is_modifier(e.code);
            } else {
                s.chorded[e.code] = false;
            }
            break;
        case Type::button:
            // After a move the button waits a frame, so a drag's motion is seen with it held.
            if (button_changed[e.code] || any_move) goto done;
            button_changed[e.code] = any_button = true;
            s.mouse_down[e.code] = e.action == GLFW_PRESS;
            break;
        case Type::move:
            if (any_button) goto done;
            any_move = true;
            s.mouse_x = e.x;
            s.mouse_y = e.y;
            break;
        case Type::scroll:
            s.wheel_h += static_cast<float>(e.x);
            s.wheel += static_cast<float>(e.y);
            break;
        case Type::character:
            // After a key press the text waits a frame, so the GUI sees Backspace then 'x' in order.
            if (any_press || any_button) goto done;
            s.chars.push_back(static_cast<unsigned>(e.code));
            break;
        }
        events_.pop_front();
    }
done:
    if (s.mouse_x > -1e29) io.MousePos = ImVec2(static_cast<float>(s.mouse_x), static_cast<float>(s.mouse_y));
    for (int b = 0; b < 5; ++b) io.MouseDown[b] = s.mouse_down[b];
    io.MouseWheel += s.wheel;
    io.MouseWheelH += s.wheel_h;
    std::copy(std::begin(s.key_down), std::end(s.key_down), std::begin(io.KeysDown));
    io.KeyCtrl = s.ctrl();
    io.KeyShift = s.shift();
    io.KeyAlt = s.alt();
    io.KeySuper = s.key_down[GLFW_KEY_LEFT_SUPER] || s.key_down[GLFW_KEY_RIGHT_SUPER];
    for (const unsigned c : s.chars) io.AddInputCharacter(c);
    return s;
}

} // namespace atl::viewer
