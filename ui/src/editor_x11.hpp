// A few Xlib calls for the editor (editor.cpp, editor_controls.cpp), loaded
// at run time. Internal to formsim_ui.
#pragma once

#include <dlfcn.h>

namespace formsim::ui::editor_detail {

// A few Xlib calls, loaded at run time so that formsim links no X library
// (HighGUI's Qt backend pulls libX11 in anyway). Used to probe the display
// before Qt gets a chance to abort on a dead one, to check for GLX, and to
// read the pointer position in the OpenGL view, which reports no hover moves.
class XLib {
 public:
  XLib() {
    lib_ = ::dlopen("libX11.so.6", RTLD_LAZY | RTLD_LOCAL);
    if (!lib_) return;
    load(open_, "XOpenDisplay");
    load(close_, "XCloseDisplay");
    load(root_, "XDefaultRootWindow");
    load(query_tree_, "XQueryTree");
    load(fetch_name_, "XFetchName");
    load(free_, "XFree");
    load(query_pointer_, "XQueryPointer");
    load(query_extension_, "XQueryExtension");
    if (open_ && close_) display_ = open_(nullptr);
  }
  ~XLib() {
    if (display_) close_(display_);
    if (lib_) ::dlclose(lib_);
  }
  XLib(const XLib&) = delete;
  XLib& operator=(const XLib&) = delete;

  bool loaded() const { return lib_ && open_ && close_; }
  bool connected() const { return display_ != nullptr; }

  bool has_extension(const char* name) const {
    if (!display_ || !query_extension_) return false;
    int op = 0, ev = 0, err = 0;
    return query_extension_(display_, name, &op, &ev, &err) != 0;
  }

  // The top-level window whose WM_NAME is `title` (0 if none).
  unsigned long find_window(const std::string& title) const {
    if (!display_ || !root_ || !query_tree_ || !fetch_name_ || !free_) return 0;
    return find(root_(display_), title, 0);
  }

  // The pointer relative to `window`; false if it is on another screen.
  bool pointer(unsigned long window, int& x, int& y) const {
    if (!display_ || !query_pointer_ || !window) return false;
    unsigned long root = 0, child = 0;
    int rx = 0, ry = 0;
    unsigned int mask = 0;
    return query_pointer_(display_, window, &root, &child, &rx, &ry, &x, &y, &mask) != 0;
  }

 private:
  template <class F>
  void load(F& f, const char* name) {
    f = reinterpret_cast<F>(::dlsym(lib_, name));
  }

  unsigned long find(unsigned long w, const std::string& title, int depth) const {
    char* name = nullptr;
    if (fetch_name_(display_, w, &name) && name) {
      const bool match = title == name;
      free_(name);
      if (match) return w;
    }
    if (depth >= 3) return 0;
    unsigned long root = 0, parent = 0, *kids = nullptr;
    unsigned int n = 0;
    if (!query_tree_(display_, w, &root, &parent, &kids, &n)) return 0;
    unsigned long found = 0;
    for (unsigned int i = 0; i < n && !found; ++i) found = find(kids[i], title, depth + 1);
    if (kids) free_(kids);
    return found;
  }

  void* lib_ = nullptr;
  void* display_ = nullptr;
  void* (*open_)(const char*) = nullptr;
  int (*close_)(void*) = nullptr;
  unsigned long (*root_)(void*) = nullptr;
  int (*query_tree_)(void*, unsigned long, unsigned long*, unsigned long*, unsigned long**,
                     unsigned int*) = nullptr;
  int (*fetch_name_)(void*, unsigned long, char**) = nullptr;
  int (*free_)(void*) = nullptr;
  int (*query_pointer_)(void*, unsigned long, unsigned long*, unsigned long*, int*, int*, int*,
                        int*, unsigned int*) = nullptr;
  int (*query_extension_)(void*, const char*, int*, int*, int*) = nullptr;
};

}  // namespace formsim::ui::editor_detail
