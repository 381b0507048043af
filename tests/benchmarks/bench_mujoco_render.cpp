// The baseline of the video benchmark (docs/benchmarks.md#video-rendering):
// a MuJoCo 2.2 program that does what `cotransport run` does for a video,
// the plain way MuJoCo's sample/record.cc does it, on one thread:
//
//   bench_mujoco_render OUT.mp4 [FRAMES] [WIDTH HEIGHT]   (default 600, 1280 720)
//
// The scene is the render tests' box team (tests/render/box_team_trajectory.h):
// a 1.2 × 0.8 × 0.4 m box with four 0.32 m robot cubes, two of them with
// arms, on a grid floor, moving from (2, 1.5, 1) to (0.05, 0, 0) while
// turning 60° about z. Per frame: set the pose, mjv_updateScene, mjr_render
// offscreen with 4× multisampling (EGL, no window), mjr_readPixels
// (glReadPixels), flip and RGB → BGR, and OpenCV's VideoWriter with fourcc
// avc1 (FFmpeg's libx264 with OpenCV's settings). Prints frames/s; time it
// as a whole process too (hyperfine) for the ratio the benchmark reports.

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <mujoco/mujoco.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

namespace {

const char* const kModel = R"(
<mujoco model="box team">
  <option gravity="0 0 0"/>
  <visual>
    <global offwidth="%d" offheight="%d"/>
    <quality offsamples="4"/>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.5 0.5 0.5"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.96 0.97 0.98" rgb2="0.90 0.91 0.93"
             width="512" height="512" mark="edge" markrgb="0.8 0.82 0.86"/>
    <material name="grid" texture="grid" texrepeat="6 6" reflectance="0"/>
  </asset>
  <worldbody>
    <light directional="true" castshadow="false" pos="0 0 5" dir="-0.3 0.2 -1"/>
    <geom type="plane" size="4 4 0.1" pos="0.5 0.5 -0.6" material="grid"/>
    <body name="payload">
      <freejoint/>
      <geom type="box" size="0.6 0.4 0.2" rgba="0.56 0.78 0.96 1"/>
      <geom type="box" size="0.16 0.16 0.16" pos="0.96 0 0" rgba="0.6 0.6 0.62 1"/>
      <geom type="box" size="0.16 0.16 0.16" pos="-0.96 0 0" rgba="0.6 0.6 0.62 1"/>
      <geom type="box" size="0.16 0.16 0.16" pos="0 0.66 0" rgba="0.6 0.6 0.62 1"/>
      <geom type="box" size="0.16 0.16 0.16" pos="0 -0.66 0" rgba="0.6 0.6 0.62 1"/>
      <geom type="capsule" fromto="0.96 0 0 0.6 0 0" size="0.022" rgba="0.07 0.07 0.07 1"/>
      <geom type="capsule" fromto="-0.96 0 0 -0.6 0 0" size="0.022" rgba="0.07 0.07 0.07 1"/>
    </body>
  </worldbody>
</mujoco>
)";

// A context with no surface on Mesa's surfaceless platform, else the default display.
bool open_egl() {
  EGLDisplay display = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY || eglInitialize(display, nullptr, nullptr) != EGL_TRUE) {
    display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    if (eglInitialize(display, nullptr, nullptr) != EGL_TRUE) return false;
  }
  const EGLint attributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (eglChooseConfig(display, attributes, &config, 1, &count) != EGL_TRUE || count < 1) return false;
  eglBindAPI(EGL_OPENGL_API);
  // MuJoCo 2.2 draws with the compatibility profile, which is EGL's default.
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
  return context != EGL_NO_CONTEXT && eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) == EGL_TRUE;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_mujoco_render OUT.mp4 [FRAMES] [WIDTH HEIGHT]\n");
    return 2;
  }
  const std::string out = argv[1];
  const int frames = argc > 2 ? std::atoi(argv[2]) : 600;
  const int width = argc > 4 ? std::atoi(argv[3]) : 1280;
  const int height = argc > 4 ? std::atoi(argv[4]) : 720;
  if (frames < 2 || width <= 0 || height <= 0) {
    std::fprintf(stderr, "bench_mujoco_render: FRAMES >= 2 and a positive size, please\n");
    return 2;
  }
  if (!open_egl()) {
    std::fprintf(stderr, "bench_mujoco_render: no EGL context\n");
    return 1;
  }
  std::vector<char> xml(4096);
  std::snprintf(xml.data(), xml.size(), kModel, width, height);
  char error[1000] = "";
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  mj_makeEmptyFileVFS(&vfs, "team.xml", static_cast<int>(std::string(xml.data()).size()));
  const int file = mj_findFileVFS(&vfs, "team.xml");
  std::memcpy(vfs.filedata[file], xml.data(), std::string(xml.data()).size());
  mjModel* model = mj_loadXML("team.xml", &vfs, error, sizeof error);
  if (model == nullptr) {
    std::fprintf(stderr, "bench_mujoco_render: %s\n", error);
    return 1;
  }
  mjData* data = mj_makeData(model);
  mjvCamera camera;
  mjvOption option;
  mjvScene scene;
  mjrContext context;
  mjv_defaultCamera(&camera);
  mjv_defaultOption(&option);
  mjv_defaultScene(&scene);
  mjr_defaultContext(&context);
  mjv_makeScene(model, &scene, 1000);
  mjr_makeContext(model, &context, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &context);
  const mjrRect viewport = {0, 0, width, height};
  camera.lookat[0] = 1.0;
  camera.lookat[1] = 0.75;
  camera.lookat[2] = 0.3;
  camera.distance = 6.5;
  camera.azimuth = -125;
  camera.elevation = -25;

  cv::VideoWriter writer(out, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), 30, cv::Size(width, height));
  if (!writer.isOpened()) {
    std::fprintf(stderr, "bench_mujoco_render: cannot open an avc1 writer for %s\n", out.c_str());
    return 1;
  }
  cv::Mat rgb(height, width, CV_8UC3), bgr(height, width, CV_8UC3);
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < frames; ++k) {
    const double s = static_cast<double>(k) / (frames - 1);
    const double eased = 1.0 - (1.0 - s) * (1.0 - s);
    const double start_position[3] = {2.0, 1.5, 1.0}, end_position[3] = {0.05, 0.0, 0.0};
    for (int i = 0; i < 3; ++i) data->qpos[i] = start_position[i] + eased * (end_position[i] - start_position[i]);
    const double half_angle = 0.5 * eased * M_PI / 3.0;
    data->qpos[3] = std::cos(half_angle);
    data->qpos[4] = data->qpos[5] = 0.0;
    data->qpos[6] = std::sin(half_angle);
    mj_kinematics(model, data);
    mjv_updateScene(model, data, &option, nullptr, &camera, mjCAT_ALL, &scene);
    mjr_render(viewport, &scene, &context);
    mjr_readPixels(rgb.data, nullptr, viewport, &context);
    cv::flip(rgb, rgb, 0);  // OpenGL's rows are bottom-up
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    writer.write(bgr);
  }
  writer.release();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("mujoco %s: %d frames %dx%d in %.2f s, %.1f frames/s\n", mj_versionString(), frames, width, height,
              seconds, frames / seconds);
  mjr_freeContext(&context);
  mjv_freeScene(&scene);
  mj_deleteData(data);
  mj_deleteModel(model);
  mj_deleteVFS(&vfs);
  return 0;
}
