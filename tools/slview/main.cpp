// slview: the interactive previewer. A GLFW window presents, through a Vulkan
// swapchain on the renderer's own device, what the renderer slrender uses makes of the
// RIB's last frame; the panel edits shader parameters and lights, the mouse moves the
// camera, and each change restarts the refinement (a preview first: one sample per
// pixel at four times the shading rate, then the RIB's own settings).
//
//   slview scene.rib | --demo [-s shaderdir] [--res WxH] [--set class:name:param=value]...
//          [--screenshot out.png] [--window-shot out.png] [--quit] [--bench] [--exact-edits]
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "core/memory.h"
#include "image/image_io.h"
#include "image/write_image.h"
#include "panel.h"
#include "presenter.h"
#include "render/renderer.h"
#include "ri/rib_reader.h"
#include "scene/demo_scene.h"
#include "shade/shader_library.h"
#include "view.h"

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

void usage() {
  std::cerr << "usage: slview scene.rib | --demo [-s shaderdir] [--res WxH]\n"
               "              [--set class:name:param=value]... [--screenshot out.png]\n"
               "              [--reload shader[:file.sl]]... [--window-shot out.png] [--quit]"
               " [--bench]\n"
               "              [--exact-edits]: edits hide and filter again (no recolouring)\n"
               "  mouse: left drag orbits, middle or shift-left drag pans, right drag or wheel "
               "dollies; F frames all, R resets the camera, Esc quits\n";
}

// Mouse input gathered by GLFW's callbacks between frames.
struct Mouse {
  double x = 0, y = 0;
  double dx = 0, dy = 0, wheel = 0;
  int button = -1;  // 0 orbit, 1 pan, 2 dolly while held
};
Mouse mouse;

struct Figure {
  std::vector<double> ms;
  std::string json() const {
    std::vector<double> v = ms;
    std::sort(v.begin(), v.end());
    double median = v.empty() ? 0 : v[v.size() / 2];
    double p95 = v.empty() ? 0 : v[std::min(v.size() - 1, static_cast<size_t>(0.95 * v.size()))];
    char buf[96];
    std::snprintf(buf, sizeof buf, "{\"median\": %.1f, \"p95\": %.1f}", median, p95);
    return buf;
  }
};

}  // namespace

int main(int argc, char** argv) {
  slvk::restartWithHugePageHeap(argv);  // first: it may start this process again
  std::string rib, screenshot, windowShot;
  std::vector<std::string> shaderDirs, sets, reloads;
  bool demo = false, quit = false, bench = false, exactEdits = false;
  int resX = 0, resY = 0;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "slview: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--demo")
      demo = true;
    else if (a == "-s")
      shaderDirs.push_back(value());
    else if (a == "--set")
      sets.push_back(value());
    else if (a == "--reload")
      reloads.push_back(value());
    else if (a == "--screenshot")
      screenshot = value();
    else if (a == "--window-shot")
      windowShot = value();
    else if (a == "--quit")
      quit = true;
    else if (a == "--bench")
      bench = true;
    else if (a == "--exact-edits")
      exactEdits = true;
    else if (a == "--res") {
      std::string v = value();
      if (std::sscanf(v.c_str(), "%dx%d", &resX, &resY) != 2 || resX <= 0 || resY <= 0) {
        std::cerr << "slview: --res takes WxH, not " << v << "\n";
        return 2;
      }
    } else if (a == "-h" || a == "--help") {
      usage();
      return 0;
    } else if (!a.empty() && a[0] == '-') {
      std::cerr << "slview: unknown option " << a << "\n";
      usage();
      return 2;
    } else {
      rib = a;
    }
  }
  if (!demo && rib.empty()) {
    usage();
    return 2;
  }
  std::vector<slview::Edit> edits;
  for (const auto& s : sets) {
    slview::Edit e;
    std::string error;
    if (!slview::parseEdit(s, e, error)) {
      std::cerr << "slview: " << error << "\n";
      return 2;
    }
    edits.push_back(e);
  }
  try {
    // The scene first (parsing needs no device): the window takes its size.
    slvk::ShaderLibrary shaders(shaderDirs);
    slvk::image_io::preload();
    std::unique_ptr<slvk::Scene> kept;
    slvk::Scene scene(shaders, [](const std::string& m) { std::cerr << "slview: " << m << "\n"; });
    scene.setRenderer([&](const slvk::Scene& s) { kept = std::make_unique<slvk::Scene>(s); });
    if (demo)
      slvk::buildDemoScene(scene, "slview_demo.png");
    else
      slvk::readRib(scene, rib);
    if (!kept) {
      std::cerr << "slview: the scene has no WorldEnd: nothing to show\n";
      return 1;
    }
    if (resX) kept->options.xres = resX, kept->options.yres = resY;
    int width = kept->options.xres, height = kept->options.yres;

    glfwSetErrorCallback([](int, const char* d) { std::cerr << "slview: GLFW: " << d << "\n"; });
    if (!glfwInit()) {
      std::cerr << "slview: no window system (is DISPLAY set? try xvfb-run)\n";
      return 1;
    }
    if (!glfwVulkanSupported()) {
      std::cerr << "slview: GLFW finds no Vulkan loader\n";
      return 1;
    }
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    GLFWwindow* window = glfwCreateWindow(width, height, "slview", nullptr, nullptr);
    if (!window) {
      std::cerr << "slview: cannot open a window\n";
      return 1;
    }
    slvk::vk::ContextOptions co;
    uint32_t n = 0;
    const char** exts = glfwGetRequiredInstanceExtensions(&n);
    for (uint32_t k = 0; k < n; ++k) co.instanceExtensions.push_back(exts[k]);
    co.makeSurface = [window](VkInstance instance) {
      VkSurfaceKHR surface = VK_NULL_HANDLE;
      if (glfwCreateWindowSurface(instance, window, nullptr, &surface) != VK_SUCCESS)
        throw std::runtime_error("slview: cannot make a Vulkan surface for the window");
      return surface;
    };
    int status = 0;
    {
      slvk::vk::Context ctx(co);
      slvk::Renderer renderer(ctx, shaders);
      renderer.writeFiles = false;
      renderer.keepGrids = true;  // a parameter edit re-shades the grids of the last frame
      // and, after the first edit of a frame, sums them into pixels by its record of the
      // samples' winners (runtime/render/recolour_map.h), unless asked for exact edits.
      renderer.recolourEdits = !exactEdits;
      slview::View view(renderer, std::move(kept));
      slview::PanelState state;
      for (const auto& e : edits)
        if (std::string err = view.apply(e); !err.empty()) {
          std::cerr << "slview: " << err << "\n";
          status = 1;
        }
      // A shader's source compiled again: on success its instances take it; else the
      // diagnostics are shown and the last good shader stays.
      auto reload = [&](const std::string& spec) {
        size_t colon = spec.find(':');
        std::string name = spec.substr(0, colon);
        std::string file = colon == std::string::npos ? "" : spec.substr(colon + 1);
        std::string err;
        auto shader = shaders.reload(name, file, err);
        if (!shader) {
          state.messages.push_back(err);
          std::cerr << "slview: " << err << "\n";
          return false;
        }
        view.scene().replaceShader(name, shader);
        state.messages.push_back("reloaded " + name);
        return true;
      };
      for (const auto& r : reloads) reload(r);
      slview::Presenter presenter(ctx, window);

      glfwSetCursorPosCallback(window, [](GLFWwindow*, double x, double y) {
        if (mouse.button >= 0) mouse.dx += x - mouse.x, mouse.dy += y - mouse.y;
        mouse.x = x, mouse.y = y;
      });
      glfwSetMouseButtonCallback(window, [](GLFWwindow* w, int button, int action, int mods) {
        if (ImGui::GetIO().WantCaptureMouse) return;
        if (action == GLFW_RELEASE) {
          mouse.button = -1;
          return;
        }
        bool shift = (mods & GLFW_MOD_SHIFT) != 0;
        mouse.button = button == GLFW_MOUSE_BUTTON_LEFT     ? (shift ? 1 : 0)
                       : button == GLFW_MOUSE_BUTTON_MIDDLE ? 1
                                                            : 2;
        glfwGetCursorPos(w, &mouse.x, &mouse.y);
      });
      glfwSetScrollCallback(window, [](GLFWwindow*, double, double dy) {
        if (!ImGui::GetIO().WantCaptureMouse) mouse.wheel += dy;
      });

      auto show = [&](const slvk::RenderedImage& img) {
        presenter.setPicture(img.width, img.height,
                             slview::View::displayPixels(img, view.scene().options));
      };
      auto finished = [&](bool preview) {
        auto t0 = Clock::now();
        slvk::RenderedImage img = view.render(preview);
        state.frameSeconds = since(t0);
        state.preview = preview;
        state.stats = renderer.stats();
        for (auto& m : renderer.messages) state.messages.push_back(m);
        show(img);
        return img;
      };

      if (bench) {
        // Edit to finished image, per kind of edit, through the same path as the panel.
        const slvk::Instance *surf = nullptr, *disp = nullptr;
        for (const auto& p : view.scene().primitives()) {
          if (p.attrs->surface) surf = p.attrs->surface.get();
          if (p.attrs->displacement) disp = p.attrs->displacement.get();
        }
        auto firstFloat = [](const slvk::Instance* inst) {
          if (inst)
            for (const auto& info : inst->shader->params)
              if (info.type.base == slc::Base::Float && !info.type.isArray() && !info.output)
                return info.name;
          return std::string();
        };
        std::string sname = surf ? surf->shader->name : "", sparam = firstFloat(surf);
        std::string dname = disp ? disp->shader->name : "", dparam = firstFloat(disp);
        std::string light =
            view.scene().lights().empty() ? "" : std::to_string(view.scene().lights().back().id);
        finished(false);
        Figure surfaceEdit, displacementEdit, lightEdit, lightToggle, orbit;
        // A run of edits of each kind (a look developer drags one slider, then another).
        const int runs = 7;
        // The edits that built a recolour map (the first of a kept frame), and its time.
        Figure mapBuild;
        auto timed = [&](Figure& f, const std::function<void(int)>& edit, bool preview) {
          for (int r = 0; r < runs; ++r) {
            auto t0 = Clock::now();
            edit(r);
            finished(preview);
            f.ms.push_back(since(t0) * 1e3);
            if (renderer.stats().recolourMapSeconds > 0)
              mapBuild.ms.push_back(renderer.stats().recolourMapSeconds * 1e3);
            presenter.frame([&] { slview::drawPanel(view, state); });
          }
        };
        if (!sparam.empty())
          timed(
              surfaceEdit,
              [&](int r) {
                view.apply({"surface", sname, sparam, r % 2 ? "0.3" : "0.6"});
              },
              false);
        // (The map the surface edits summed by: the orbit's frames have none yet.)
        double recolourMb = static_cast<double>(renderer.recolourBytes()) / 1048576.0;
        // (A scene with displacement: its first float parameter, small amounts.)
        if (!dparam.empty())
          timed(
              displacementEdit,
              [&](int r) {
                view.apply({"displacement", dname, dparam, r % 2 ? "0.02" : "0.05"});
              },
              false);
        if (!light.empty()) {
          timed(
              lightEdit,
              [&](int r) {
                view.apply({"light", light, "intensity", r % 2 ? "0.8" : "1.2"});
              },
              false);
          timed(
              lightToggle,
              [&](int r) {
                view.apply({"light", light, "on", r % 2 ? "1" : "0"});
              },
              false);
        }
        timed(
            orbit, [&](int) { view.orbit(0.05f, 0.f); }, true);
        std::vector<double> o = orbit.ms;
        std::sort(o.begin(), o.end());
        double device =
            static_cast<double>(renderer.stats().hiderBytes + renderer.stats().maps.bytes);
        std::printf(
            "{\"device\": \"%s\", \"width\": %d, \"height\": %d, \"surface_edit_ms\": %s, "
            "\"displacement_edit_ms\": %s, \"light_edit_ms\": %s, \"light_toggle_ms\": %s, "
            "\"orbit_ms\": %s, \"orbit_fps\": %.1f, \"device_mb\": %.1f, \"kept_mb\": %.1f, "
            "\"recolour_mb\": %.1f, \"map_build_ms\": %s}\n",
            ctx.deviceName().c_str(), width, height, surfaceEdit.json().c_str(),
            displacementEdit.json().c_str(), lightEdit.json().c_str(), lightToggle.json().c_str(),
            orbit.json().c_str(), o.empty() ? 0.0 : 1e3 / o[o.size() / 2], device / 1048576.0,
            static_cast<double>(renderer.keptBytes()) / 1048576.0, recolourMb,
            mapBuild.json().c_str());
        quit = true;
      }

      // 0: nothing shown for the current state, 1: its preview, 2: its final image.
      int shown = 0;
      bool saved = screenshot.empty();
      slvk::RenderedImage last;
      while (!glfwWindowShouldClose(window) && !(quit && saved && windowShot.empty())) {
        if (shown == 2)
          glfwWaitEventsTimeout(0.1);
        else
          glfwPollEvents();
        bool changed = false;
        float scale = view.sceneSize();
        if (mouse.dx != 0 || mouse.dy != 0) {
          if (mouse.button == 0)
            view.orbit(-0.01f * static_cast<float>(mouse.dx),
                       -0.01f * static_cast<float>(mouse.dy));
          if (mouse.button == 1)
            view.pan(0.002f * scale * static_cast<float>(mouse.dx),
                     -0.002f * scale * static_cast<float>(mouse.dy));
          if (mouse.button == 2) view.dolly(0.005f * scale * static_cast<float>(mouse.dy));
          mouse.dx = mouse.dy = 0;
          changed = true;
        }
        if (mouse.wheel != 0) {
          view.dolly(-0.1f * scale * static_cast<float>(mouse.wheel));
          mouse.wheel = 0;
          changed = true;
        }
        if (!ImGui::GetIO().WantCaptureKeyboard) {
          if (glfwGetKey(window, GLFW_KEY_ESCAPE) == GLFW_PRESS) break;
          if (glfwGetKey(window, GLFW_KEY_F) == GLFW_PRESS) view.frameAll(), changed = true;
          if (glfwGetKey(window, GLFW_KEY_R) == GLFW_PRESS) view.resetCamera(), changed = true;
        }
        if (changed) shown = 0;
        // A scripted run goes straight to the final image.
        if (shown < 2) {
          bool preview = shown == 0 && !quit;
          last = finished(preview);
          shown = preview ? 1 : 2;
        }
        // The finished image, as the RIB's main Display would write it.
        auto writePicture = [&](const std::string& path) {
          return slvk::writeImage(last, view.scene().options, view.scene().options.displays.front(),
                                  path);
        };
        if (shown == 2 && !saved) {
          std::string e = writePicture(screenshot);
          if (!e.empty()) {
            std::cerr << "slview: " << e << "\n";
            status = 1;
          }
          saved = true;
        }
        std::vector<uint8_t> window8;
        int ww = 0, wh = 0;
        bool shoot = shown == 2 && !windowShot.empty();
        presenter.frame(
            [&] {
              if (slview::drawPanel(view, state)) shown = 0;
            },
            shoot ? &window8 : nullptr, &ww, &wh);
        if (shoot && !window8.empty()) {
          // The window as shown, panel and all (for documentation).
          std::vector<float> f(window8.begin(), window8.end());
          for (float& v : f) v /= 255.f;
          const char* names[] = {"R", "G", "B", "A"};
          slvk::ImageFile file{};
          file.path = windowShot.c_str();
          file.width = ww, file.height = wh, file.channels = 4;
          file.fullWidth = ww, file.fullHeight = wh;
          file.format = slvk::PixelFormat::Uint8;
          file.channelNames = names;
          file.alphaChannel = 3, file.zChannel = -1;
          file.values = f.data();
          if (std::string e = slvk::image_io::write(file); !e.empty())
            std::cerr << "slview: " << e << "\n";
          windowShot.clear();
        }
        if (!state.reload.empty()) {
          if (reload(state.reload)) shown = 0;
          state.reload.clear();
        }
        if (state.saveImage) {
          state.saveImage = false;
          std::string e = writePicture(state.saveImagePath);
          state.messages.push_back(e.empty() ? "wrote " + state.saveImagePath : e);
        }
      }
      if (ctx.validationErrors() > 0) {
        std::cerr << "slview: " << ctx.validationErrors() << " Vulkan validation error(s)\n";
        status = 3;
      }
    }
    glfwDestroyWindow(window);
    glfwTerminate();
    return status;
  } catch (const std::exception& e) {
    std::cerr << "slview: error: " << e.what() << "\n";
    return 1;
  }
}
