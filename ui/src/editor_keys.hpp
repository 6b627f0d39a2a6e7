// The editor's keys: what each code HighGUI's backends return means (see
// editor.cpp). Internal to formsim_ui.
#pragma once

namespace formsim::ui::editor_detail {

enum class Key {
  None,
  Other,
  Space,
  Step,
  Reset,
  Delete,
  Circle,
  Box,
  Bigger,
  Smaller,
  RotCw,
  RotCcw,
  ZoomIn,
  ZoomOut,
  Left,
  Right,
  Up,
  Down,
  Planner,
  Video,
  Save,
  Help,
  Quit,
  Slower,
  Faster,
  Fit
};

inline Key decode_key(int code) {
  if (code < 0) return Key::None;
  switch (code) {  // Qt key codes (if a backend passes them through) and Win32 VK << 16
    case 0x01000012:
    case 0x250000:
      return Key::Left;
    case 0x01000013:
    case 0x260000:
      return Key::Up;
    case 0x01000014:
    case 0x270000:
      return Key::Right;
    case 0x01000015:
    case 0x280000:
      return Key::Down;
    case 0x01000007:
    case 0x2e0000:
      return Key::Delete;
    case 0x01000000:
      return Key::Quit;  // Qt::Key_Escape
    default:
      break;
  }
  const int k = code < 0x01000000 ? (code & 0xffff) : code;  // drop GTK modifier bits
  switch (k) {
    case 0xff51:
      return Key::Left;
    case 0xff52:
      return Key::Up;
    case 0xff53:
      return Key::Right;
    case 0xff54:
      return Key::Down;
    case 0xffff:
    case 0xff9f:
    case 127:
      return Key::Delete;
    case 0xffab:
      return Key::Bigger;  // keypad +
    case 0xffad:
      return Key::Smaller;  // keypad -
    case 0xff1b:
    case 27:
      return Key::Quit;
    default:
      break;
  }
  if (k > 127) return Key::Other;
  switch (k >= 'A' && k <= 'Z' ? k - 'A' + 'a' : k) {
    case ' ':
      return Key::Space;
    case 'n':
      return Key::Step;
    case 'r':
      return Key::Reset;
    case 'c':
      return Key::Circle;
    case 'b':
      return Key::Box;
    case '+':
    case '=':
      return Key::Bigger;
    case '-':
    case '_':
      return Key::Smaller;
    case '[':
      return Key::RotCw;
    case ']':
      return Key::RotCcw;
    case 'z':
      return Key::ZoomIn;
    case 'x':
      return Key::ZoomOut;
    case 'p':
      return Key::Planner;
    case 'v':
      return Key::Video;
    case 's':
      return Key::Save;
    case 'h':
    case '?':
      return Key::Help;
    case 'q':
      return Key::Quit;
    case ',':
    case '<':
      return Key::Slower;
    case '.':
    case '>':
      return Key::Faster;
    case 'f':
      return Key::Fit;
    default:
      return Key::Other;
  }
}

}  // namespace formsim::ui::editor_detail
